#!/usr/bin/env bash
# tandem-sweep throughput: a 1000-run Monte Carlo of the paper scenario with --jobs 1 and --jobs 2 (alternating,
# REPEAT times each), the whole command's wall time and the run phase's (sweep.json), and the parallel
# efficiency T(1 job) / (2 T(2 jobs)); the CPU time (user + sys) beside it, which a shared machine does not
# inflate: equal CPU time for 1 and 2 jobs means the threads cost nothing extra. Checks that both give the same
# results.csv.
# Usage: tests/benchmarks/run_sweep.sh [BUILD_DIR] [REPEAT]        (numbers go into docs/PERFORMANCE.md by hand)
set -euo pipefail
build=${1:-build}
repeat=${2:-2}
sweep_bin="$build/bin/tandem-sweep"
[ -x "$sweep_bin" ] || { echo "no $sweep_bin: build first" >&2; exit 2; }
src=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat >"$work/mc1000.yaml" <<YAML
scenario: $src/deploy/scenarios/paper.yaml
name: benchmark, 1000 paper runs
monte_carlo:
  runs: 1000
  seed: 1
  vary:
    tool.mass_kg: {uniform: [1.2, 1.8]}
    cable.lambda_kgpm: {normal: {mean: 0.5, std: 0.05, min: 0.35, max: 0.65}}
    base.disturbance.x.amplitude_m: {uniform: [0.0, 0.2]}
YAML
echo "== machine"
echo "date: $(date -u +%Y-%m-%dT%H:%MZ)"
echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //') x $(nproc) (nproc)"
echo "kernel: $(uname -r)"
echo "build type: $(grep -m1 CMAKE_BUILD_TYPE "$build/CMakeCache.txt" | cut -d= -f2)"
echo "load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
calc() { python3 -c "print($1)"; }
run_phase() { python3 -c "import json,sys; print('%.2f' % json.load(open(sys.argv[1]))['timings']['run_wall_s'])" "$1"; }
declare -A wall run
for r in $(seq 1 "$repeat"); do
  for j in 1 2; do
    out="$work/j$j-$r"
    /usr/bin/time -f "%e %U %S" -o "$work/time" "$sweep_bin" "$work/mc1000.yaml" --out "$out" --jobs $j >"$work/log" 2>&1 ||
      { cat "$work/log"; exit 1; }
    read -r w u s <"$work/time"
    wall[$j,$r]=$w
    run[$j,$r]=$(run_phase "$out/sweep.json")
    printf 'set %d, --jobs %d: %6.2f s wall (runs %s s), CPU %.2f s, %s; load %s\n' "$r" "$j" "$w" "${run[$j,$r]}" \
      "$(calc "$u + $s")" "$(tail -2 "$work/log" | head -1 | sed 's/.*: //')" "$(cut -d' ' -f1 /proc/loadavg)"
  done
  cmp -s "$work/j1-$r/results.csv" "$work/j2-$r/results.csv" || { echo "results.csv differs between --jobs 1 and 2" >&2; exit 1; }
  e_wall=$(calc "100 * ${wall[1,$r]} / (2 * ${wall[2,$r]})")
  e_run=$(calc "100 * ${run[1,$r]} / (2 * ${run[2,$r]})")
  printf 'set %d: parallel efficiency %.0f %% (whole command), %.0f %% (run phase); results.csv identical\n' "$r" "$e_wall" "$e_run"
done
echo "load average at end: $(cut -d' ' -f1-3 /proc/loadavg)"
