#!/usr/bin/env bash
# Scenario ranges (issue #20, item 10): values the scenario check used to let through, or refused under another
# name, are refused by the shared scenario check (core::validate(Scenario)), by every program that loads the
# scenario: tandem-sim, the four participants (before joining DDS) and tandem-sweep (a grid value; it runs planar scenarios only), each exiting 2
# and naming the scenario's key as the file writes it:
#  - a tool inertia that breaks the triangle inequality (it ran): scenario.tool.inertia_kgm2[2];
#  - a dynamic base's such inertia (only tandem-base-uav refused it, naming base.body.inertia_kgm2[2]):
#    scenario.base.inertia_kgm2[2];
#  - g_mps2: 1e300 (refused as "no static equilibrium"): scenario.g_mps2;
#  - tool.mass_kg: 1e-300 (started, failed at step 8 914): scenario.tool.mass_kg;
#  - a yaw of 1e300, initial or a waypoint's (ran): scenario.tool.initial_yaw_rad, scenario.tool.waypoints[0].yaw_rad.
# One rule per inertia (core::require_inertia, issue #21): every inertia key, planar and 3-D, the plant's and the
# believed one, is refused by all five programs with the same whole message (the key, the value, the rule):
#  - 3-D principal moments beyond the triangle inequality: tool.inertia_kgm2, base.inertia_kgm2 and the believed
#    tool.controller_model.inertia_kgm2; a zero moment of the tool;
#  - planar: tool.inertia_kgm2, the dynamic base's base.inertia_kgm2, tool.controller_model.inertia_kgm2.
source "$(dirname "$0")/lib.sh"
S="$WORK/scenarios"; mkdir -p "$S"
P3="$SRC/deploy/scenarios/paper3d.yaml"
DB3="$SRC/deploy/scenarios/dynamic_base3d.yaml"

# bad NAME FROM KEY SED-EXPRESSION: FROM edited by the expression (which must change it); KEY is the key expected.
declare -A WANT
bad() {
  sed -e "$4" "$2" >"$S/$1.yaml" || fail "cannot write $S/$1.yaml"
  cmp -s "$2" "$S/$1.yaml" && fail "$1: the edit '$4' changed nothing"
  WANT[$1]=$3
}
TRIANGLE="must not exceed the sum of the other two principal moments"
bad tool_inertia_triangle "$P3" "scenario.tool.inertia_kgm2[2] = 0.07: $TRIANGLE" 's/inertia_kgm2: \[0.03, 0.03, 0.05\]/inertia_kgm2: [0.03, 0.03, 0.07]/'
bad base_inertia_triangle "$DB3" "scenario.base.inertia_kgm2[2] = 0.35: $TRIANGLE" 's/inertia_kgm2: \[0.15, 0.15, 0.25\]/inertia_kgm2: [0.15, 0.15, 0.35]/'
bad believed_inertia_triangle "$P3" "scenario.tool.controller_model.inertia_kgm2[2] = 0.07: $TRIANGLE" \
  's/^  controller: ehgo$/  controller: ehgo\n  controller_model: {inertia_kgm2: [0.03, 0.03, 0.07]}/'
bad tool_inertia3_zero "$P3" "scenario.tool.inertia_kgm2[1] = 0: must be > 0 and finite" 's/inertia_kgm2: \[0.03, 0.03, 0.05\]/inertia_kgm2: [0.03, 0, 0.05]/'
bad tool_inertia_planar "$PAPER" "scenario.tool.inertia_kgm2 = -0.03: must be > 0 and finite" 's/^  inertia_kgm2: 0.03$/  inertia_kgm2: -0.03/'
bad base_inertia_planar "$SRC/deploy/scenarios/dynamic_base.yaml" "scenario.base.inertia_kgm2 = 0: must be > 0 and finite" \
  's/^  inertia_kgm2: 0.15$/  inertia_kgm2: 0/'
bad believed_inertia_planar "$PAPER" "scenario.tool.controller_model.inertia_kgm2 = -0.03: must be > 0 and finite" \
  's/^  controller: ehgo$/  controller: ehgo\n  controller_model: {inertia_kgm2: -0.03}/'
bad gravity_1e300 "$PAPER" "scenario.g_mps2 =" 's/^g_mps2: 9.81$/g_mps2: 1e300/'
bad tool_mass_1e-300 "$PAPER" "scenario.tool.mass_kg =" '/^tool:$/,/^base:$/ s/^  mass_kg: 1.5$/  mass_kg: 1e-300/'
bad initial_yaw_1e300 "$P3" "scenario.tool.initial_yaw_rad =" 's/initial_yaw_rad: 0.0/initial_yaw_rad: 1e300/'
bad waypoint_yaw_1e300 "$P3" "scenario.tool.waypoints[0].yaw_rad =" 's/duration_s: 5.0, yaw_rad: 0.0}/duration_s: 5.0, yaw_rad: 1e300}/'

n=0
for f in "$S"/*.yaml; do
  name=$(basename "$f" .yaml)
  want=${WANT[$name]}
  timeout 60 "$BIN/tandem-sim" "$f" --out "$WORK/sim-$name" >"$WORK/$name.sim.out" 2>&1
  rc=$?
  [ $rc -eq 2 ] || fail "$name: tandem-sim exited $rc, expected 2: $(tail -3 "$WORK/$name.sim.out")"
  grep -qF ": $want" "$WORK/$name.sim.out" ||
    fail "$name: tandem-sim does not name '$want': $(tail -3 "$WORK/$name.sim.out")"
  for p in tandem-cable-sim tandem-base-uav tandem-tool-uav tandem-ground-station; do
    extra=(); [ $p = tandem-ground-station ] && extra=(--no-stdin --out "$WORK/gs-$name")
    timeout 60 "$BIN/$p" --scenario "$f" --domain "$DOMAIN" --join-timeout-s 2 --log-dir "$WORK/logs-$name" "${extra[@]}" \
      </dev/null >"$WORK/$name.$p.out" 2>&1
    rc=$?
    [ $rc -eq 2 ] || fail "$name: $p exited $rc, expected 2 ($want): $(tail -3 "$WORK/$name.$p.out")"
    grep -qF "$want" "$WORK/$name.$p.out" || fail "$name: $p does not name '$want': $(tail -2 "$WORK/$name.$p.out")"
  done
  echo "$name: tandem-sim and the four participants refuse it, exit 2, naming '$want'"
  n=$((n + 1))
done
[ $n -eq 11 ] || fail "$n scenarios tried, expected 11"

# The sweep refuses such a value in a grid, naming the key, before anything runs.
sweep_refuses() {  # sweep_refuses NAME SCENARIO AXIS VALUE KEY
  printf 'scenario: %s\ngrid: {%s: [%s]}\n' "$2" "$3" "$4" >"$WORK/$1.sweep.yaml"
  "$BIN/tandem-sweep" "$WORK/$1.sweep.yaml" --out "$WORK/sweep-$1" >"$WORK/$1.sweep.out" 2>&1; local st=$?
  [ $st -eq 2 ] || fail "sweep $1: exit $st, want 2: $(tail -3 "$WORK/$1.sweep.out")"
  grep -qF "$5" "$WORK/$1.sweep.out" || fail "sweep $1: does not name '$5': $(tail -3 "$WORK/$1.sweep.out")"
  [ -e "$WORK/sweep-$1" ] && fail "sweep $1: the refused sweep created its folder"
  echo "sweep $1: refused, naming '$5'"
}
sweep_refuses gravity "$PAPER" g_mps2 1e300 "scenario.g_mps2 = 1e+300"
sweep_refuses tool_mass "$PAPER" tool.mass_kg 1e-300 "scenario.tool.mass_kg = 1e-300"
pass "11 scenarios refused alike by tandem-sim and the four participants, 2 grid values by tandem-sweep (planar only)"
