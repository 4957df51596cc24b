#!/usr/bin/env bash
# A disturbance command on the dynamic 3-D base in a distributed lockstep run (dynamic_base3d.yaml, its z disturbance
# switched off, 10 s), from a commands file: 'disturb z step 5 3' (a 5 N push up from 3 s). The base acknowledges
# it; its force switches at once (no blend: a force moves the base through its acceleration only), so, arriving
# before 3 s, the command is the scenario key 'z: {kind: step, amplitude_n: 5.0, start_s: 3.0}': the run's records
# are tandem-sim's of the scenario with that key in its file, byte for byte, and differ from the scenario's without it.
# A push beyond the base's weight (M g = 39.24 N) is refused by the station, naming the key and the limit.
source "$(dirname "$0")/lib.sh"
D3="$SRC/deploy/scenarios/dynamic_base3d.yaml"
zline='    z: {kind: sinusoid, amplitude_n: 2.0, angular_frequency_radps: 1.0, phase_rad: 0.0, start_s: 0.0}'
grep -qxF -- "$zline" "$D3" || fail "$D3: no z disturbance line '$zline'"
awk -v z="$zline" '$0 == z {print "    z: {kind: off}"; next} {print}' "$D3" >"$WORK/dynamic.yaml"
awk -v z="$zline" '$0 == z {print "    z: {kind: step, amplitude_n: 5.0, start_s: 3.0}"; next} {print}' "$D3" \
  >"$WORK/with_step.yaml"
printf '%s\n' "disturb z step 5 3" "disturb z step 40" >"$WORK/commands.txt"
for s in dynamic with_step; do
  "$BIN/tandem-sim" "$WORK/$s.yaml" --out "$WORK/sim_$s" >"$WORK/sim_$s.out" 2>&1 ||
    fail "tandem-sim $s failed: $(cat "$WORK/sim_$s.out")"
done
TANDEM_BIN_DIR="$BIN" timeout 150 "$SRC/deploy/launch.sh" "$WORK/dynamic.yaml" --domain "$DOMAIN" "${TOLERANT[@]}" \
  --out "$WORK/run" --commands "$WORK/commands.txt" </dev/null >"$WORK/launch.out" 2>&1
status=$?
[ $status -eq 0 ] || fail "launch.sh exited $status: $(tail -20 "$WORK/launch.out")"
line=$(grep -Eo "ack 1: accepted by tandem-base-uav at step [0-9]+" "$WORK/launch.out" | head -1)
[ -n "$line" ] || fail "no acceptance of command 1: $(grep -E 'ack|error|command' "$WORK/launch.out")"
step=${line##* }
[ "$step" -lt 3000 ] || fail "the command reached the base at step $step, after its start (3 s): not the scenario key"
grep -qF "error: disturb: disturbance.z.amplitude_n = 40: |A| must be < the base's weight M g = 39.24 N" "$WORK/launch.out" ||
  fail "the push beyond the base's weight was not refused: $(grep -E 'ack|error' "$WORK/launch.out")"
! grep -q "ack 2:\|command 2 sent" "$WORK/launch.out" || fail "a command refused by the station was sent"
grep -qF "10000 of 10000 steps" "$WORK/launch.out" || fail "the run did not complete: $(tail -5 "$WORK/launch.out")"
for f in tool.csv base.csv cable.csv; do
  cmp "$WORK/sim_with_step/$f" "$WORK/run/$f" || fail "$f differs from tandem-sim's with the step in the scenario file"
done
! cmp -s "$WORK/sim_dynamic/base.csv" "$WORK/run/base.csv" || fail "base.csv is the run without the push"
pass "dynamic 3-D base: 'disturb z step 5 3' acknowledged at step $step and flown as the scenario key (records = tandem-sim's with it, byte for byte); a push beyond M g refused"
