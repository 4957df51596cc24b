#!/usr/bin/env bash
# Bad sweep files and command lines are refused with exit status 2 and a message naming the entry, before
# anything runs: no output folder is created.
# Usage: test_sweep_refusals.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
. "$(dirname "$0")/lib.sh"
short_paper 1 >/dev/null
n=0
refused() {  # refused BODY MESSAGE...: the sweep file "scenario: paper_1.yaml" + BODY is refused with MESSAGE
  local body=$1 want=$2 f="$WORK/bad$n.yaml" out="$WORK/out$n"
  printf 'scenario: paper_1.yaml\n%s\n' "$body" >"$f"
  "$SWEEP" "$f" --out "$out" >"$WORK/bad$n.txt" 2>&1; local st=$?
  [ $st -eq 2 ] || fail "exit $st, want 2, for:
$body
$(cat "$WORK/bad$n.txt")"
  grep -qF -- "tandem-sweep: $f: $want" "$WORK/bad$n.txt" || fail "message for:
$body
got:  $(cat "$WORK/bad$n.txt")
want: tandem-sweep: $f: $want"
  [ -e "$out" ] && fail "refused sweep created its folder: $body"
  n=$((n + 1))
}
refused 'grid: {tool.mas_kg: [1.5, 1.6]}' "grid axis 'tool.mas_kg': scenario.tool.mas_kg: unknown key"
refused 'grid: {cable.length_m: []}' "grid axis 'cable.length_m': empty axis: the list has no values"
refused 'monte_carlo: {runs: 5, seed: 1, vary: {tool.mass_kg: {uniform: [1.8, 1.2]}}}' \
  "monte_carlo.vary 'tool.mass_kg': inverted range: uniform [1.8, 1.2] (lo > hi)"
refused 'monte_carlo: {runs: 5, seed: 1, vary: {tool.mass_kg: {normal: {mean: 1.5, std: 0.5}}}}' \
  "monte_carlo.vary 'tool.mass_kg': normal without bounds: min and max are required (an unbounded normal can draw any value, such as a negative mass)"
refused 'monte_carlo: {runs: 5, seed: 1, vary: {tool.mass_kg: {normal: {mean: 1.5, std: 0.5, min: -0.5, max: 3.5}}}}' \
  "monte_carlo.vary 'tool.mass_kg': min '-0.5': scenario.tool.mass_kg = -0.5: must be > 0 and finite"
refused 'grid: {tool.mass_kg: [1.5, 0]}' "grid axis 'tool.mass_kg': value '0': scenario.tool.mass_kg = 0: must be > 0 and finite"
refused 'controllers: [sf, lqr]' "controllers: value 'lqr': scenario.tool.controller = 'lqr': must be sf or ehgo"
refused 'grid: {cable.length_m: {from: 12, to: 14, steps: 0}}' "grid axis 'cable.length_m': steps = '0': must be an integer in 2..1000000"
refused 'grid: {cable.length_m: [10]}
grid: {cable.length_m: [11]}' "grid: duplicate key (line 3)"
# A sweep is over one dimension, its base scenario's: a key that makes a planar base 3-D is refused, whatever else
# makes it valid, and so is one that makes a 3-D base planar.
d3='  tool.inertia_kgm2: [0.03, 0.03, 0.05]
  tool.initial_position_m: [5.0, 0.0, 0.0]
  tool.waypoints: [{position_m: [7.0, 1.5, 2.0], duration_s: 5.0}]
  base.hover_position_m: [0.0, 0.0, 0.0]'
no3d="the key 'dimension' cannot be set or swept: a sweep is over one dimension, its base scenario's (write a sweep per dimension, each on a scenario of that dimension)"
refused "controllers: [sf]
set:
  dimension: 3
$d3" "set 'dimension': $no3d"
refused "set:
$d3
grid: {dimension: [2, 3]}" "grid axis 'dimension': $no3d"
refused "set:
$d3
monte_carlo: {runs: 2, seed: 1, vary: {dimension: {choice: [3]}}}" "monte_carlo.vary 'dimension': $no3d"
# On a 3-D base: the key 'dimension' refused alike; a scale factor that can be <= 0; a scaled believed inertia
# whose bounds break the plant's rule, in the scenario loader's words.
paper3d=$(short_scenario paper3d 1)
refused3d() {  # as refused, on the 3-D base
  local body=$1 want=$2 f="$WORK/bad$n.yaml"
  printf 'scenario: %s\n%s\n' "$(basename "$paper3d")" "$body" >"$f"
  "$SWEEP" "$f" --out "$WORK/out$n" >"$WORK/bad$n.txt" 2>&1; local st=$?
  [ $st -eq 2 ] && grep -qF -- "tandem-sweep: $f: $want" "$WORK/bad$n.txt" || fail "3-D ($st): $body
got:  $(cat "$WORK/bad$n.txt")
want: tandem-sweep: $f: $want"
  [ -e "$WORK/out$n" ] && fail "refused sweep created its folder: $body"
  n=$((n + 1))
}
refused3d "grid: {dimension: [2]}" "grid axis 'dimension': $no3d"
refused3d "monte_carlo: {runs: 2, seed: 1, vary: {tool.controller_model.inertia_kgm2: {scale: {uniform: [0, 1.2]}, of: [0.03, 0.03, 0.05]}}}" \
  "monte_carlo.vary 'tool.controller_model.inertia_kgm2': scale factor's lower bound 0: must be > 0"
refused3d "monte_carlo: {runs: 2, seed: 1, vary: {tool.controller_model.inertia_kgm2: {scale: {choice: [1, 2]}, of: [0.03, 0.03, 0.05]}}}" \
  "monte_carlo.vary 'tool.controller_model.inertia_kgm2': scale must be a uniform or a normal factor"
refused3d "monte_carlo: {runs: 2, seed: 1, vary: {tool.controller_model.inertia_kgm2: {scale: {uniform: [0.8, 1.2]}}}}" \
  "monte_carlo.vary 'tool.controller_model.inertia_kgm2': scale needs of: the list of numbers it scales"
refused3d "monte_carlo: {runs: 2, seed: 1, vary: {tool.controller_model.inertia_kgm2: {scale: {uniform: [0.8, 1.2]}, of: [0.03, 0.03, 0.07]}}}" \
  "monte_carlo.vary 'tool.controller_model.inertia_kgm2': lower bound '[0.024, 0.024, 0.05600000000000001]': scenario.tool.controller_model.inertia_kgm2[2] = 0.056: must not exceed the sum of the other two principal moments"

# The command line.
sweep=$(small_sweep)
for args in "--jobs 0" "--jobs x" "--shard 3/2" "--shard 1" "--resume --overwrite" "--frobnicate"; do
  # shellcheck disable=SC2086
  "$SWEEP" "$sweep" --out "$WORK/cli" $args >"$WORK/cli.txt" 2>&1; st=$?
  [ $st -eq 2 ] || fail "'$args' exited $st: $(cat "$WORK/cli.txt")"
  grep -q "^tandem-sweep: " "$WORK/cli.txt" || fail "'$args': $(cat "$WORK/cli.txt")"
  [ -e "$WORK/cli" ] && fail "'$args' created the folder"
done
"$SWEEP" "$sweep" >"$WORK/cli.txt" 2>&1; [ $? -eq 2 ] && grep -q "tandem-sweep: --out DIR is required" "$WORK/cli.txt" || fail "no --out"
"$SWEEP" --help | grep -q "^usage: tandem-sweep SWEEP.yaml --out DIR" || fail "--help"
# A folder another process is writing into is refused.
mkdir -p "$WORK/busy"
flock -n "$WORK/busy/.tandem.lock" "$SWEEP" "$sweep" --out "$WORK/busy" >"$WORK/busy.txt" 2>&1; st=$?
[ $st -eq 2 ] && grep -q "is in use by another run" "$WORK/busy.txt" || fail "locked folder ($st): $(cat "$WORK/busy.txt")"
echo "PASS: $n bad sweep files and the bad command lines refused, naming the entry; nothing created"
