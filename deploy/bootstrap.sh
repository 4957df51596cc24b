#!/usr/bin/env bash
# Tandem bootstrap: installs what is missing (Debian 12 packages), builds, then
#   run   runs the paper's scenario and prints where its results are;
#   test  runs the whole test suite (this is what CI runs).
# Usage: deploy/bootstrap.sh run|test [extra args for the runner]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"
what=${1:-}
case "$what" in
  run|test) shift ;;
  -h|--help|*) echo "usage: deploy/bootstrap.sh run|test"; [ "$what" = "-h" ] || [ "$what" = "--help" ]; exit $? ;;
esac

packages=(build-essential cmake pkg-config libeigen3-dev libyaml-cpp-dev nlohmann-json3-dev libspdlog-dev
          libboost-dev libgtest-dev libgmock-dev libbenchmark-dev libfastrtps-dev fastddsgen fastdds-tools
          gnuplot-nox iproute2 nftables openssl procps time parallel chromium)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# Node.js and npm by command, not by package: a machine may have them from another source (NodeSource's nodejs
# carries npm itself and conflicts with Debian's npm package).
command -v node >/dev/null || missing+=(nodejs)
command -v npm >/dev/null || missing+=(npm)
if [ ${#missing[@]} -gt 0 ]; then
  echo "bootstrap: installing ${missing[*]}"
  sudo_cmd=""; [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  $sudo_cmd env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# The live page's libraries and the third-party test clients (Foxglove protocol, MCAP reader, headless
# Chromium driver), from the committed lock file; nothing is fetched once this has run.
if [ ! -f web/node_modules/.package-lock.json ] || [ web/package-lock.json -nt web/node_modules/.package-lock.json ]; then
  (cd web && npm ci --ignore-scripts --no-audit --no-fund --loglevel=error)
fi

jobs=$(nproc)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$jobs"

if [ "$what" = test ]; then
  cd build
  # The multiprocess tests share one resource lock and run one at a time (docs/ARCHITECTURE.md, "Tests").
  exec ctest --output-on-failure -j"$jobs" --timeout 600 "$@"
fi

# Without --out, each run gets a new folder under runs/ (unique even for two runs started in the same second).
if [ -x deploy/launch.sh ] && [ -x build/bin/tandem-ground-station ]; then
  exec deploy/launch.sh deploy/scenarios/paper.yaml "$@"
fi
exec build/bin/tandem-sim deploy/scenarios/paper.yaml --controller both "$@"
