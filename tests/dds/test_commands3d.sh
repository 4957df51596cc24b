#!/usr/bin/env bash
# Operator commands during a distributed 3-D lockstep run (paper3d.yaml, 2 s): the 3-D participants take no
# trajectory or disturbance command, so the ground station answers each waypoint, hold and disturb line with an
# error that says so, publishes nothing, and the run goes on to its last step; `status` is answered as in a
# planar run. The commands come from the ground station's standard input (a file: read at once, then its end).
source "$(dirname "$0")/lib.sh"
PAPER="$SRC/deploy/scenarios/paper3d.yaml"
scenario_with_duration 2.0 "$WORK/paper3d.yaml"
printf '%s\n' "waypoint 6 1 1" "hold" "disturb x step 0.1 0.5" "status" >"$WORK/commands.txt"
spawn cable $(node_cmd tandem-cable-sim --scenario "$WORK/paper3d.yaml")
spawn base $(node_cmd tandem-base-uav --scenario "$WORK/paper3d.yaml")
spawn tool $(node_cmd tandem-tool-uav --scenario "$WORK/paper3d.yaml")
# shellcheck disable=SC2046  # node_cmd's words are the command line
$(node_cmd tandem-ground-station --scenario "$WORK/paper3d.yaml" --out "$WORK/run") <"$WORK/commands.txt" \
  >"$WORK/gs.out" 2>&1 &
gs_pid=$!
SPAWNED+=("$gs_pid")
wait_pid "$gs_pid" 90; status=$?
[ $status -eq 0 ] || fail "ground station exited $status (the run must go on): $(tail -20 "$WORK/gs.out")"
refusal="error: operator commands (waypoint, hold, disturbance) are not available in a dimension: 3 run; the run continues"
n=$(grep -cF -- "$refusal" "$WORK/gs.out")
[ "$n" = 3 ] || fail "want the refusal 3 times (waypoint, hold, disturb), got $n: $(grep -E 'error|ack' "$WORK/gs.out")"
! grep -q "ack [0-9]*:" "$WORK/gs.out" || fail "a refused command was sent: $(grep 'ack' "$WORK/gs.out")"
grep -qE "(waiting for the participants|running|over): [0-9]+ of 2000 steps recorded" "$WORK/gs.out" ||
  fail "no answer to status: $(cat "$WORK/gs.out")"
grep -qF "2000 of 2000 steps" "$WORK/gs.out" || fail "the run did not complete: $(tail -5 "$WORK/gs.out")"
rows=$(($(wc -l <"$WORK/run/tool.csv") - 1))
[ "$rows" = 2000 ] || fail "tool.csv has $rows rows, want 2000"
pass "waypoint, hold and disturb refused in a 3-D run, status answered; the run completed (2000 steps)"
