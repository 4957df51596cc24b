#!/usr/bin/env bash
# A 3-D real-time run through deploy/launch.sh completes (paper3d.yaml, shortened to 9 s): every participant
# reports its ticks, deadline misses and sample ages in the station's summary; typed commands on the command port
# (--command-port) are answered: a waypoint with a yaw acknowledged by the tool and flown, a disturbance acknowledged
# by the base (the scenario's own 0.1 sin t on x, so that the flight is unchanged), an unknown command reported. paper3d flies its own waypoint
# (7, 1.5, 2) in 5 s; the command, sent at the start, is appended after it (5 s to 6.5 s), so that from 6.5 s on
# tool.csv's desired point is the command's (6, 1, 1) and its yaw reference 0.4 rad, exactly, and by the last
# step (2.5 s later) the recorded position and yaw have reached them (within 5 cm and 0.01 rad, as in lockstep:
# dds.waypoint3d).
source "$(dirname "$0")/lib.sh"
P3="$SRC/deploy/scenarios/paper3d.yaml"
sed "s/^duration_s: .*/duration_s: 9.0/" "$P3" >"$WORK/paper3d.yaml"
grep -qx "duration_s: 9.0" "$WORK/paper3d.yaml" || fail "$P3: no top-level duration_s line to change"
PORT=$((47000 + DOMAIN))
spawn launch env TANDEM_BIN_DIR="$BIN" "$SRC/deploy/launch.sh" "$WORK/paper3d.yaml" --mode realtime --domain "$DOMAIN" \
  "${TOLERANT[@]}" --out "$WORK/run" --command-port "$PORT"
launch=$LAST_PID
wait_for_line "$WORK/launch.out" "^running paper3d" 30 || fail "run did not start: $(tail "$WORK/launch.out")"
exec 3<>"/dev/tcp/127.0.0.1/$PORT" || fail "cannot connect to the command port $PORT"
printf 'waypoint 6 1 1 1.5 0.4\ndisturb x sin 0.1 1.0 0.0 0.0\nfly away\n' >&3
answers="$WORK/port.txt"
: >"$answers"
end=$((SECONDS + 20))
while [ $SECONDS -lt $end ]; do
  IFS= read -r -t 1 line <&3 && echo "$line" >>"$answers"
  grep -q "^ack 1:" "$answers" && grep -q "^ack 2:" "$answers" && grep -q "^error: fly" "$answers" && break
done
exec 3>&-
grep -Eq "^ack 1: accepted by tandem-tool-uav at step [0-9]+" "$answers" || fail "waypoint not accepted: $(cat "$answers")"
grep -Eq "^ack 2: accepted by tandem-base-uav at step [0-9]+" "$answers" || fail "disturbance not accepted: $(cat "$answers")"
grep -q "^error: fly: unknown command" "$answers" || fail "bad command not reported: $(cat "$answers")"
wait_pid "$launch" 60; status=$?
[ $status -eq 0 ] || fail "3-D real-time run failed ($status): $(tail -20 "$WORK/launch.out")"
python3 - "$WORK/run" <<'PY' || fail "run folder check failed (above)"
import csv, json, math, sys
d = sys.argv[1]
s = json.load(open(f"{d}/summary.json"))
assert s["mode"] == "realtime" and s["completed"] and s["ok"], s["error"]
assert s["alarms"] == [], s["alarms"]
for name, p in s["participants"].items():
    assert p["reported"] and p["ticks"] == 9000, (name, p)
    assert 0 <= p["deadline_misses"] <= p["ticks"], (name, p)
    print(f'{name}: deadline misses {p["deadline_misses"]}/{p["ticks"]}, max sample age {p["max_sample_age_s"]} s')
rows = list(csv.DictReader(open(f"{d}/tool.csv")))
assert [int(r["step"]) for r in rows] == list(range(9000)), f"tool.csv: {len(rows)} rows, not steps 0..8999"
goal, yaw = (6.0, 1.0, 1.0), 0.4
for r in rows:
    t = float(r["t_s"])
    desired = tuple(float(r[k]) for k in ("xd_m", "yd_m", "zd_m"))
    if t < 4.9:
        assert desired != goal, f"t = {t}: desired {desired} already the command's"
    if t >= 6.5 + 1e-9:
        assert desired == goal, f"t = {t}: desired {desired}, want {goal}"
        assert float(r["yaw_ref_rad"]) == yaw, f"t = {t}: yaw_ref {r['yaw_ref_rad']}, want {yaw}"
last = rows[-1]
p = tuple(float(last[k]) for k in ("x_m", "y_m", "z_m"))
err = math.dist(p, goal)
print(f"last step: position {p}, {err:.4f} m from {goal}; yaw {float(last['yaw_rad']):.4f} rad; max error {s['controllers']['ehgo']['max_error_m']:.4f} m")
assert err < 0.05, f"position {p} is {err} m from {goal}"
assert abs(float(last["yaw_rad"]) - yaw) < 0.01, f"yaw {last['yaw_rad']}, want {yaw}"
PY
pass "3-D real-time run completed with deadline statistics per participant; a typed waypoint acknowledged and flown"
