#!/usr/bin/env bash
# tests/sanitizers/run.sh asan|tsan [ctest args...]: builds a sanitized tree beside build/ and runs its tests with
# the options and suppressions of tests/sanitizers/ (docs/ARCHITECTURE.md, "Tests"). deploy/bootstrap.sh test
# --sanitize / --tsan call it.
#   asan  build-asan/, TANDEM_SANITIZE=address,undefined: the whole suite. Every ASan/UBSan/LSan report of every
#         process (the participants the multiprocess tests start included) lands in build-asan/sanitizer-reports/
#         and fails the run, whatever the test made of the process's exit. The multiprocess tests' peer timeouts and
#         the kill tests' 2 s bound are scaled by TANDEM_TEST_TIME_FACTOR (3 here, 1 elsewhere: a sanitized
#         participant is several times slower); the tests labelled timing (real-time deadlines) are left out, named.
#   tsan  build-tsan/, TANDEM_SANITIZE=thread: the stepping shell's tests (label shell: three shells on an
#         in-memory transport, one delivery thread per subscription, no Fast DDS traffic) and the canary. A race
#         report makes its test exit 66 and fail.
set -euo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
cd "$repo"
mode=${1:-}
case "$mode" in
  asan) build=build-asan; sanitize=address,undefined ;;
  tsan) build=build-tsan; sanitize=thread ;;
  *) echo "usage: tests/sanitizers/run.sh asan|tsan [ctest args...] (got '$mode')" >&2; exit 2 ;;
esac
shift
jobs=$(nproc)
# The benchmarks are no tests and stay out of the sanitized trees.
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DTANDEM_SANITIZE="$sanitize" -DTANDEM_BUILD_BENCHMARKS=OFF >/dev/null
reports="$repo/$build/sanitizer-reports"
rm -rf "$reports"
# shellcheck source=tests/sanitizers/env.sh
. tests/sanitizers/env.sh
sanitizer_env "$reports"

start=$SECONDS
if [ "$mode" = tsan ]; then
  cmake --build "$build" -j"$jobs" --target tandem_tsan_tests
  echo "sanitizers: tsan build took $((SECONDS - start)) s"
  cd "$build"
  set +e
  ctest --output-on-failure -j"$jobs" --timeout 600 --no-tests=error -L '^(shell|sanitizers)$' "$@"
  rc=$?
  set -e
  echo "sanitizers: tsan build and tests took $((SECONDS - start)) s"
  exit $rc
fi

cmake --build "$build" -j"$jobs"
echo "sanitizers: asan build took $((SECONDS - start)) s"
export TANDEM_TEST_TIME_FACTOR=3
cd "$build"
# The tests labelled timing assert real-time behaviour (deadlines at 1 kHz), which a sanitized build cannot keep.
timing=$(ctest -N -L '^timing$' | sed -n 's/^ *Test *#[0-9]*: //p' | tr '\n' ' ')
skipped_msg="sanitizers: not run here, they measure real-time behaviour that a sanitized build cannot keep: ${timing:-none}"
# The tests labelled second_launch start a second launch on a running lockstep run's domain: under ASan the first
# run then slows to a crawl inside Fast DDS's heartbeats (tests/dds/CMakeLists.txt); the Release suite runs them.
second=$(ctest -N -L '^second_launch$' | sed -n 's/^ *Test *#[0-9]*: //p' | tr '\n' ' ')
skipped_msg+=$'\n'"sanitizers: not run here, a known Fast DDS slowdown under ASan after a second launch (run in Release): ${second:-none}"
echo "$skipped_msg"
set +e
ctest --output-on-failure -j"$jobs" --timeout 1800 --no-tests=error -LE '^(timing|second_launch)$' "$@"
rc=$?
set -e
echo "$skipped_msg"
echo "sanitizers: asan build and tests took $((SECONDS - start)) s"
shopt -s nullglob
found=("$reports"/*)
if [ ${#found[@]} -gt 0 ]; then
  echo "sanitizers: ${#found[@]} report(s) in $reports:" >&2
  for f in "${found[@]}"; do
    echo "---- $f" >&2
    head -n 60 "$f" >&2
  done
  exit 1
fi
echo "sanitizers: no ASan/UBSan/LSan report from any process"
exit $rc
