#!/usr/bin/env bash
# Operator commands during a distributed 3-D lockstep run (paper3d.yaml, 5 s: at 5-10k steps/s in lockstep, long enough for the commands written at its start), from the ground station's standard
# input (a pipe, written once the run has started: a command typed before the tool is connected is answered "not
# delivered", as it should be), then its end: a 3-D waypoint and hold go to the tool as TrajectoryCommand3 and are
# acknowledged; the planar form of waypoint is refused, naming the 3-D one; disturb goes to the base and is
# acknowledged; `status` is answered as in a planar run; the run goes on to its last step.
source "$(dirname "$0")/lib.sh"
PAPER="$SRC/deploy/scenarios/paper3d.yaml"
scenario_with_duration 5.0 "$WORK/paper3d.yaml"
printf '%s\n' "waypoint 6 1" "waypoint 6 1 1 1.5" "hold" "disturb x step 0.1 0.5" "status" >"$WORK/commands.txt"
spawn cable $(node_cmd tandem-cable-sim --scenario "$WORK/paper3d.yaml")
spawn base $(node_cmd tandem-base-uav --scenario "$WORK/paper3d.yaml")
spawn tool $(node_cmd tandem-tool-uav --scenario "$WORK/paper3d.yaml")
mkfifo "$WORK/stdin"
# shellcheck disable=SC2046  # node_cmd's words are the command line
$(node_cmd tandem-ground-station --scenario "$WORK/paper3d.yaml" --out "$WORK/run") <"$WORK/stdin" \
  >"$WORK/gs.out" 2>&1 &
gs_pid=$!
SPAWNED+=("$gs_pid")
exec 3>"$WORK/stdin"  # the station's standard input stays open until the commands are written
wait_for_line "$WORK/gs.out" "starting run" 60 || fail "the run did not start: $(tail -5 "$WORK/gs.out")"
cat "$WORK/commands.txt" >&3
exec 3>&-
wait_pid "$gs_pid" 90; status=$?
[ $status -eq 0 ] || fail "ground station exited $status (the run must go on): $(tail -20 "$WORK/gs.out")"
grep -qF "error: waypoint: expected X Y Z DURATION [YAW]" "$WORK/gs.out" ||
  fail "the planar waypoint form was not refused: $(grep -E 'error|ack' "$WORK/gs.out")"
grep -q "ack 1: accepted by tandem-tool-uav" "$WORK/gs.out" || fail "waypoint not accepted: $(grep -E 'error|ack' "$WORK/gs.out")"
grep -q "ack 2: accepted by tandem-tool-uav" "$WORK/gs.out" || fail "hold not accepted: $(grep -E 'error|ack' "$WORK/gs.out")"
grep -q "ack 3: accepted by tandem-base-uav" "$WORK/gs.out" || fail "disturb not accepted: $(grep -E 'error|ack' "$WORK/gs.out")"
grep -qE "(waiting for the participants|running|over): [0-9]+ of 5000 steps recorded" "$WORK/gs.out" ||
  fail "no answer to status: $(cat "$WORK/gs.out")"
grep -qF "5000 of 5000 steps" "$WORK/gs.out" || fail "the run did not complete: $(tail -5 "$WORK/gs.out")"
rows=$(($(wc -l <"$WORK/run/tool.csv") - 1))
[ "$rows" = 5000 ] || fail "tool.csv has $rows rows, want 5000"
pass "3-D waypoint and hold acknowledged by the tool, disturb by the base, the planar form refused, status answered; the run completed (5000 steps)"
