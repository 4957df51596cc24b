#!/usr/bin/env bash
# Tandem bootstrap: installs what is missing (Debian 12 packages), builds, then
#   run   runs the paper's scenario and prints where its results are;
#   test  runs the whole test suite (this is what CI runs);
#   test --sanitize  the whole suite again, built with AddressSanitizer + UndefinedBehaviorSanitizer (build-asan/);
#   test --tsan      the stepping shell's tests, built with ThreadSanitizer (build-tsan/).
#   (tests/sanitizers/run.sh; docs/ARCHITECTURE.md, "Tests")
# Usage: deploy/bootstrap.sh run|test [--sanitize|--tsan] [extra args for the runner]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"
what=${1:-}
usage="usage: deploy/bootstrap.sh run|test [--sanitize|--tsan] [extra args for the runner]"
case "$what" in
  run|test) shift ;;
  -h|--help|*) echo "$usage"; [ "$what" = "-h" ] || [ "$what" = "--help" ]; exit $? ;;
esac
sanitizer=""
case "${1:-}" in
  --sanitize) sanitizer=asan; shift ;;
  --tsan) sanitizer=tsan; shift ;;
esac
if [ -n "$sanitizer" ] && [ "$what" != test ]; then echo "bootstrap: --sanitize and --tsan go with test; $usage" >&2; exit 2; fi

# What a run needs (build, participants, figures, the launcher's tools); `test` adds what only the tests use
# (GoogleTest and Google Benchmark, nftables and iproute2 for the namespace tests, GNU parallel, Chromium for the
# page's test): a first result on a fresh machine does not wait for Chromium.
packages=(build-essential cmake pkg-config libeigen3-dev libyaml-cpp-dev nlohmann-json3-dev libspdlog-dev
          libboost-dev libfastrtps-dev fastddsgen fastdds-tools gnuplot-nox openssl procps)
[ "$what" = test ] && packages+=(libgtest-dev libgmock-dev libbenchmark-dev iproute2 nftables time parallel chromium)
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

if [ -n "$sanitizer" ]; then
  exec tests/sanitizers/run.sh "$sanitizer" "$@"
fi

jobs=$(nproc)
# `run` configures without the tests (GoogleTest need not be installed); `test` with them, in the same folder.
tests=ON; [ "$what" = run ] && tests=OFF
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DTANDEM_BUILD_TESTS=$tests -DTANDEM_BUILD_BENCHMARKS=$tests >/dev/null
if [ "$what" = run ]; then
  # Only what the run starts (target tandem_run_programs: tandem-sim, the four participants, the live page): the
  # tests are compiled by `test`, in this same build folder.
  cmake --build build -j"$jobs" --target tandem_run_programs
else
  cmake --build build -j"$jobs"
fi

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
