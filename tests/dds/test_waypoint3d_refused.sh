#!/usr/bin/env bash
# 3-D commands refused, each with its reason, during a distributed 3-D lockstep run (paper3d.yaml, 2 s; a commands
# file): a waypoint beyond L* of the base is sent and refused by the tool's 3-D domain guard in its CommandAck; a
# yaw beyond the angle bound and a disturbance on z beyond the cable's length are refused by the ground station (the
# limits of a planar command), not sent.
# The run goes on and its records are tandem-sim's, byte for byte: the refused commands left the plan untouched.
source "$(dirname "$0")/lib.sh"
P3="$SRC/deploy/scenarios/paper3d.yaml"
sed "s/^duration_s: .*/duration_s: 2.0/" "$P3" >"$WORK/paper3d.yaml"
grep -qx "duration_s: 2.0" "$WORK/paper3d.yaml" || fail "$P3: no top-level duration_s line to change"
printf '%s\n' "waypoint 9 0 4 1" "waypoint 6 1 1 1 1e4" "disturb z step 20" >"$WORK/commands.txt"
"$BIN/tandem-sim" "$WORK/paper3d.yaml" --out "$WORK/sim" >"$WORK/sim.out" 2>&1 || fail "tandem-sim failed: $(cat "$WORK/sim.out")"
TANDEM_BIN_DIR="$BIN" timeout 120 "$SRC/deploy/launch.sh" "$WORK/paper3d.yaml" --domain "$DOMAIN" "${TOLERANT[@]}" \
  --out "$WORK/run" --commands "$WORK/commands.txt" </dev/null >"$WORK/launch.out" 2>&1
status=$?
[ $status -eq 0 ] || fail "launch.sh exited $status (the run must go on): $(tail -20 "$WORK/launch.out")"
grep -Eq "ack 1: refused by tandem-tool-uav at step [0-9]+: waypoint 0 \(9, 0, 4\): distance to the base 9\.[0-9]+ m reaches L\* = 9\.5 m" \
  "$WORK/launch.out" || fail "no guard refusal of command 1: $(grep -E 'ack|error|command' "$WORK/launch.out")"
grep -qF "error: waypoint: waypoints[0].yaw_rad = 10000: |yaw| must be <= 1000 rad" "$WORK/launch.out" ||
  fail "the yaw beyond the bound was not refused: $(grep -E 'ack|error' "$WORK/launch.out")"
grep -qF "error: disturb: disturbance.z.amplitude_m = 20: |A| must be < cable.length_m = 10 m (peak displacement)" \
  "$WORK/launch.out" || fail "the disturbance beyond the cable's length was not refused: $(grep -E 'ack|error' "$WORK/launch.out")"
! grep -q "ack 2:\|command 2 sent" "$WORK/launch.out" || fail "a command refused by the station was sent: $(grep 'ack' "$WORK/launch.out")"
grep -qF "2000 of 2000 steps" "$WORK/launch.out" || fail "the run did not complete: $(tail -5 "$WORK/launch.out")"
for f in tool.csv base.csv cable.csv; do
  cmp "$WORK/sim/$f" "$WORK/run/$f" || fail "$f differs from tandem-sim's: a refused command changed the run"
done
echo "refusal: $(grep 'ack 1:' "$WORK/launch.out")"
pass "3-D waypoint beyond L* refused by the tool's guard with its reason, bad yaw and a z disturbance beyond L refused; run = tandem-sim"
