#!/usr/bin/env bash
# A waypoint with a yaw in a commands file (--commands) during a distributed 3-D lockstep run (paper3d.yaml, 9 s):
# the tool acknowledges it as accepted and flies it. paper3d flies its own waypoint (7, 1.5, 2) in 5 s; the
# command is appended after it (5 s to 6.5 s), so that from 6.5 s on tool.csv's desired point is the command's
# (6, 1, 1) and its yaw reference 0.4 rad, exactly, and by the last step (2.5 s later) the recorded position and
# yaw have reached them (within 5 cm and 0.01 rad: the base's 0.1 m sinusoid leaves the tool a forced error of a few
# cm there). Appended at 5 s, whenever before 5 s it arrives, the plan is the one the scenario gets with that
# waypoint in its file: the run's records are tandem-sim's of that scenario, byte for byte.
source "$(dirname "$0")/lib.sh"
P3="$SRC/deploy/scenarios/paper3d.yaml"
sed "s/^duration_s: .*/duration_s: 9.0/" "$P3" >"$WORK/paper3d.yaml"
grep -qx "duration_s: 9.0" "$WORK/paper3d.yaml" || fail "$P3: no top-level duration_s line to change"
printf '%s\n' "waypoint 6 1 1 1.5 0.4" >"$WORK/commands.txt"
wp='    - {position_m: [7.0, 1.5, 2.0], duration_s: 5.0, yaw_rad: 0.0}'
grep -qxF -- "$wp" "$WORK/paper3d.yaml" || fail "$P3: no waypoint line '$wp'"
awk -v wp="$wp" '{print} $0 == wp {print "    - {position_m: [6, 1, 1], duration_s: 1.5, yaw_rad: 0.4}"}' \
  "$WORK/paper3d.yaml" >"$WORK/with_waypoint.yaml"
"$BIN/tandem-sim" "$WORK/with_waypoint.yaml" --out "$WORK/sim" >"$WORK/sim.out" 2>&1 ||
  fail "tandem-sim failed: $(cat "$WORK/sim.out")"
TANDEM_BIN_DIR="$BIN" timeout 150 "$SRC/deploy/launch.sh" "$WORK/paper3d.yaml" --domain "$DOMAIN" "${TOLERANT[@]}" \
  --out "$WORK/run" --commands "$WORK/commands.txt" </dev/null >"$WORK/launch.out" 2>&1
status=$?
[ $status -eq 0 ] || fail "launch.sh exited $status: $(tail -20 "$WORK/launch.out")"
grep -Eq "ack 1: accepted by tandem-tool-uav at step [0-9]+" "$WORK/launch.out" ||
  fail "no acceptance of command 1: $(grep -E 'ack|error|command' "$WORK/launch.out")"
grep -qF "9000 of 9000 steps" "$WORK/launch.out" || fail "the run did not complete: $(tail -5 "$WORK/launch.out")"
python3 - "$WORK/run/tool.csv" <<'PY' || fail "tool.csv does not show the waypoint flown (above)"
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 9000, f"{len(rows)} rows, want 9000"
goal, yaw = (6.0, 1.0, 1.0), 0.4
for r in rows:
    t = float(r["t_s"])
    desired = tuple(float(r[k]) for k in ("xd_m", "yd_m", "zd_m"))
    if t < 4.9:  # the scenario's own segment: not yet the command's
        assert desired != goal, f"t = {t}: desired {desired} already the command's"
    if t >= 6.5 + 1e-9:
        assert desired == goal, f"t = {t}: desired {desired}, want {goal}"
        assert float(r["yaw_ref_rad"]) == yaw, f"t = {t}: yaw_ref {r['yaw_ref_rad']}, want {yaw}"
last = rows[-1]
p = tuple(float(last[k]) for k in ("x_m", "y_m", "z_m"))
err = math.dist(p, goal)
print(f"last step: position {p}, {err:.4f} m from {goal}; yaw {float(last['yaw_rad']):.4f} rad")
assert err < 0.05, f"position {p} is {err} m from {goal}"
assert abs(float(last["yaw_rad"]) - yaw) < 0.01, f"yaw {last['yaw_rad']}, want {yaw}"
PY
for f in tool.csv base.csv cable.csv; do
  cmp "$WORK/sim/$f" "$WORK/run/$f" || fail "$f differs from tandem-sim's with the waypoint in the scenario file"
done
pass "3-D waypoint (6, 1, 1) yaw 0.4 from --commands: acknowledged, appended after the scenario's, flown to; the records are tandem-sim's with that waypoint in the file"
