#!/usr/bin/env bash
# Runs every benchmark and prints the machine it ran on. Usage: tests/benchmarks/run.sh [BUILD_DIR]
# Numbers go into docs/PERFORMANCE.md by hand, with the machine details printed here.
set -euo pipefail
build=${1:-build}
bin="$build/bin"
echo "== machine"
echo "date: $(date -u +%Y-%m-%dT%H:%MZ)"
echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //') x $(nproc)"
echo "kernel: $(uname -r)"
echo "compiler: $(c++ --version | head -1)"
echo "build type: $(grep -m1 CMAKE_BUILD_TYPE "$build/CMakeCache.txt" | cut -d= -f2)"
for b in "$bin"/tandem-bench-*; do
  [ -x "$b" ] || continue
  echo "== $(basename "$b")"
  "$b" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true --benchmark_min_time=0.2
done
echo "== tandem-sim paper.yaml --controller ehgo (whole command, with file output and figure)"
out=$(mktemp -d)
/usr/bin/time -f "wall %e s, user %U s, max rss %M kB" "$bin/tandem-sim" deploy/scenarios/paper.yaml --controller ehgo --out "$out" >/dev/null
rm -rf "$out"
if [ -x tests/benchmarks/run_distributed.sh ]; then
  echo "== distributed"
  tests/benchmarks/run_distributed.sh "$build"
fi
