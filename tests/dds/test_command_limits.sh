#!/usr/bin/env bash
# Commands beyond the shared limits are refused at the ground station with the key, the value and the limit,
# and the run goes on to completion (a 50 m step on the 10 m cable used to stall the lockstep run, which then
# failed with a misleading "no VehicleState from tandem-base-uav within 2 s"). A good command after them works.
source "$(dirname "$0")/lib.sh"
scenario_with_duration 2.0 "$WORK/short.yaml"
cat >"$WORK/commands.txt" <<'CMDS'
disturb x step 50 0.5
disturb y sin 0.1 1e12 0 0.5
waypoint 6 1 1e300
waypoint 6 1e300 1
disturb x step 0.5 1.0
CMDS
TANDEM_BIN_DIR="$BIN" timeout 120 "$SRC/deploy/launch.sh" "$WORK/short.yaml" --domain "$DOMAIN" "${TOLERANT[@]}" \
  --out "$WORK/run" --commands "$WORK/commands.txt" </dev/null >"$WORK/launch.out" 2>&1
status=$?
[ $status -eq 0 ] || fail "launch.sh exited $status (the run must go on): $(tail -20 "$WORK/launch.out")"
expect() { grep -qF -- "$1" "$WORK/launch.out" || fail "missing: '$1' in: $(grep -E 'error|ack' "$WORK/launch.out")"; }
expect "commands.txt:1: error: disturb: disturbance.x.amplitude_m = 50: |A| must be < cable.length_m = 10 m (peak displacement)"
expect "commands.txt:2: error: disturb: disturbance.y.angular_frequency_radps = 1e+12: must be <= pi / control_period_s = 3141.59 rad/s (Nyquist)"
expect "commands.txt:3: error: waypoint: waypoints[0].duration_s = 1e+300: must be <= 1e+06 s"
expect "commands.txt:4: error: waypoint: waypoints[0].position_m[1] = 1e+300: |x| must be <= 10000 m"
expect "ack 1: accepted by tandem-base-uav"
grep -q "ack 2:" "$WORK/launch.out" && fail "a refused line was sent: $(grep ack "$WORK/launch.out")"
expect "2000 of 2000 steps"
pass "commands beyond the limits refused with key, value and limit; the run completed"
