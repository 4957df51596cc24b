#!/usr/bin/env bash
# One rule decides which states are valid (issue #20, item 7): a run whose state leaves the states' ranges
# (core::check_state, the rule the network validator applies) stops at the same step with the same refusal in
# process (tandem-sim) and distributed (the four participants as deploy/launch.sh starts them, lockstep), and the distributed run names the refusal,
# not a time-out. Both exit 1, with the same rows recorded. The scenario checks accept both examples:
#  - paper.yaml with a 1 m base disturbance at 3000 rad/s: the kinematic base's velocity A w = 3000 m/s;
#  - paper3d.yaml at control_period_s: 0.05: the sampled closed loop diverges.
source "$(dirname "$0")/lib.sh"
S="$WORK/scenarios"; mkdir -p "$S"
sed -e 's/x: {kind: sinusoid, amplitude_m: 0.1, angular_frequency_radps: 1.0,/x: {kind: sinusoid, amplitude_m: 1.0, angular_frequency_radps: 3000.0,/' \
  "$PAPER" >"$S/fast_base.yaml"
cmp -s "$PAPER" "$S/fast_base.yaml" && fail "fast_base: the edit changed nothing"
sed -e 's/^control_period_s: 0.001$/control_period_s: 0.05/' "$SRC/deploy/scenarios/paper3d.yaml" >"$S/paper3d_slow.yaml"
cmp -s "$SRC/deploy/scenarios/paper3d.yaml" "$S/paper3d_slow.yaml" && fail "paper3d_slow: the edit changed nothing"

# rows FILE: data rows of a CSV file (its lines but the header), 0 when it does not exist.
rows() { [ -f "$1" ] && echo $(($(wc -l <"$1") - 1)) || echo 0; }
# refusal FILE: the first "refused <stream> at step K: <field> = <value>: <rule>" named in FILE.
refusal() { grep -oE "refused [A-Za-z0-9]+ from tandem-[a-z-]+ at step [0-9]+: [A-Za-z0-9_.]+(\[[0-9]+\])?(\.[a-z]+)? = [^:]+: [^;)]*" "$1" | head -1; }

n=0
for f in "$S"/fast_base.yaml "$S"/paper3d_slow.yaml; do
  name=$(basename "$f" .yaml)
  timeout 120 "$BIN/tandem-sim" "$f" --out "$WORK/sim-$name" >"$WORK/$name.sim.out" 2>&1; rc=$?
  [ $rc -eq 1 ] || fail "$name: tandem-sim exited $rc, expected 1 (a refused state): $(tail -3 "$WORK/$name.sim.out")"
  want=$(refusal "$WORK/$name.sim.out")
  [ -n "$want" ] || fail "$name: tandem-sim names no refusal: $(tail -3 "$WORK/$name.sim.out")"
  sim_rows=$(rows "$WORK/sim-$name/tool.csv")

  # The four participants, as deploy/launch.sh starts them (lockstep, placed as it places them).
  SPAWNED=()
  spawn "$name.cable" $(node_cmd tandem-cable-sim --scenario "$f"); cable=$LAST_PID
  spawn "$name.base" $(node_cmd tandem-base-uav --scenario "$f"); base=$LAST_PID
  spawn "$name.tool" $(node_cmd tandem-tool-uav --scenario "$f"); tool=$LAST_PID
  spawn "$name.gs" $(node_cmd tandem-ground-station --scenario "$f" --out "$WORK/dist-$name" --no-stdin --live-port 0); gs=$LAST_PID
  wait_pid "$gs" 120; rc=$?
  [ $rc -eq 1 ] || fail "$name: the ground station exited $rc, expected 1: $(tail -5 "$WORK/$name.gs.out")"
  for p in "$cable" "$base" "$tool"; do wait_pid "$p" 30 >/dev/null; done
  cat "$WORK/$name".{cable,base,tool,gs}.out >"$WORK/$name.launch.out"
  grep -q "^RUN FAILED: .*refused " "$WORK/$name.gs.out" ||
    fail "$name: the ground station's RUN FAILED does not name the refusal: $(grep -m1 'RUN FAILED' "$WORK/$name.gs.out")"
  grep -E "run failed: .* within [0-9.]+ s" "$WORK/$name.launch.out" &&
    fail "$name: a participant blames a time-out for a refused sample"
  got=$(refusal "$WORK/$name.launch.out")
  [ "$got" = "$want" ] || fail "$name: distributed '$got', in process '$want'"
  dist_rows=$(rows "$WORK/dist-$name/tool.csv")
  [ "$dist_rows" = "$sim_rows" ] || fail "$name: $dist_rows rows recorded distributed, $sim_rows in process"
  echo "$name: both exit 1 with '$want', $sim_rows rows each"
  n=$((n + 1))
done
pass "$n runs that leave the states' ranges stop alike in process and distributed"
