#!/usr/bin/env bash
# (5) A missing participant: the ground station times out with a message naming it and exits non-zero,
# and the others stop too. A participant alone names the endpoints it waited for. A late starter (within the join
# timeout) still gets a complete run.
source "$(dirname "$0")/lib.sh"
mkdir -p "$WORK/logs"
# --- missing: no tool UAV
spawn cable $(node_cmd tandem-cable-sim --scenario "$PAPER"); cable=$LAST_PID
spawn base $(node_cmd tandem-base-uav --scenario "$PAPER"); base=$LAST_PID
spawn gs $(node_cmd tandem-ground-station --scenario "$PAPER" --out "$WORK/missing" --no-stdin --join-timeout-s 3); gs=$LAST_PID
wait_pid "$gs" 30; status=$?
[ $status -eq 1 ] || fail "ground station exited $status, want 1: $(tail "$WORK/gs.out")"
grep -q "timed out after 3 s waiting for: tandem-tool-uav (not seen)" "$WORK/gs.out" || fail "message does not name the missing tool: $(tail -3 "$WORK/gs.out")"
grep -o "waiting for: [^;]*" "$WORK/gs.out" | tail -1 | grep -q "tandem-base-uav" && fail "base reported missing although it was there"
wait_pid "$base" 15; s_base=$?
wait_pid "$cable" 15; s_cable=$?
[ $s_base -eq 1 ] && [ $s_cable -eq 1 ] || fail "base/cable exited $s_base/$s_cable after the ground station gave up, want 1"
grep -q "the ground station stopped the run before it started" "$WORK/base.out" || fail "base did not say why it stopped"
echo "missing: $(grep -o 'timed out after.*' "$WORK/gs.out")"

# --- alone: a cable simulator with no peer at all names every endpoint still unmatched when it gives up
SPAWNED=()
spawn alone $(node_cmd tandem-cable-sim --scenario "$PAPER" --join-timeout-s 2); alone=$LAST_PID
wait_pid "$alone" 30; status=$?
[ $status -eq 1 ] || fail "a lone cable simulator exited $status, want 1: $(tail -3 "$WORK/alone.out")"
for want in "tandem/cable_state: 0 of 3 readers" "tandem/vehicle_state/base_uav: 0 of 1 writers" \
            "tandem/vehicle_state/tool_uav: 0 of 1 writers"; do
  grep "peers not all matched within" "$WORK/alone.out" | grep -qF "$want" ||
    fail "the lone cable simulator's error does not name '$want': $(tail -3 "$WORK/alone.out")"
done
echo "alone: $(grep -o 'peers not all matched.*' "$WORK/alone.out")"

# --- late starter: the tool UAV starts only once the ground station is waiting for it
SPAWNED=()
spawn gs2 $(node_cmd tandem-ground-station --scenario "$PAPER" --out "$WORK/late" --no-stdin --join-timeout-s 30); gs=$LAST_PID
spawn cable2 $(node_cmd tandem-cable-sim --scenario "$PAPER")
spawn base2 $(node_cmd tandem-base-uav --scenario "$PAPER")
wait_for_line "$WORK/gs2.out" "waiting for: tandem-tool-uav \(not seen\)(;|$)" 30 || fail "ground station never waited for the tool alone"
spawn tool2 $(node_cmd tandem-tool-uav --scenario "$PAPER")
wait_pid "$gs" 120; status=$?
[ $status -eq 0 ] || fail "late-start run failed ($status): $(tail "$WORK/gs2.out")"
grep -q "10000 of 10000 steps" "$WORK/gs2.out" || fail "late-start run incomplete"
pass "missing participant named; a lone participant names its unmatched endpoints; late starter joined"
