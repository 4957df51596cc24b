#!/usr/bin/env bash
# (1) The distributed lockstep run of paper.yaml (deploy/launch.sh, four processes) writes a tool.csv
# byte-identical to tandem-sim's in-process run; base.csv and cable.csv too. An optional fifth argument names
# another scenario (deploy/scenarios/dynamic_base.yaml: the base is a planar UAV that reads the tool's state;
# paper_model_error.yaml: the tool's controller believes a mass, inertia and cable density 20 % off the plant's;
# paper3d.yaml, dynamic_base3d.yaml: the 3-D run on the 3-D topics). An optional sixth names the controller (ehgo).
source "$(dirname "$0")/lib.sh"
[ -z "${5:-}" ] || PAPER="$SRC/deploy/scenarios/$5"
CONTROLLER=${6:-ehgo}
"$BIN/tandem-sim" "$PAPER" --controller "$CONTROLLER" --out "$WORK/sim" >"$WORK/sim.out" 2>&1 || fail "tandem-sim failed: $(cat "$WORK/sim.out")"
TANDEM_BIN_DIR="$BIN" timeout 120 "$SRC/deploy/launch.sh" "$PAPER" --domain "$DOMAIN" "${TOLERANT[@]}" --out "$WORK/dist" --controller "$CONTROLLER" \
  </dev/null >"$WORK/launch.out" 2>&1
status=$?
[ $status -eq 0 ] || fail "launch.sh exited $status: $(tail -20 "$WORK/launch.out")"
for f in tool.csv base.csv cable.csv; do
  cmp "$WORK/sim/$f" "$WORK/dist/$f" || fail "$f differs between tandem-sim and the distributed run"
done
for f in summary.json tracking.png logs/tandem-ground-station.log logs/tandem-base-uav.log logs/tandem-tool-uav.log logs/tandem-cable-sim.log; do
  [ -s "$WORK/dist/$f" ] || fail "missing $f in the run folder"
done
grep -q "run complete" "$WORK/launch.out" || fail "no summary printed"
pass "$(basename "$PAPER") ($CONTROLLER): tool.csv, base.csv, cable.csv identical to tandem-sim ($(wc -l <"$WORK/dist/tool.csv") lines)"
