#!/usr/bin/env bash
# The live page of a dimension: 3 run in headless Chromium, the run started as a user would (deploy/launch.sh
# with --live-port; paper3d.yaml made 600 s long, lockstep, so that the run outlasts the browser's start on a
# loaded machine): the page says dimension 3 and draws the run in 3-D with three.js served by the ground station
# (tests/live/page_check3d.mjs: WebGL, the scene's objects, a drag turns the view, every plot fills, a 3-D
# waypoint goes out as "waypoint X Y Z DURATION" and its answer is shown, the disturbance toggle sends "disturb z
# off" and the base acknowledges it, the stop button ends the run); base.csv's z is the scenario's 0.1 sin t up
# to the step the base applied it and exactly the hover point's from 1 s (the blend) after it. Once
# the run is over, what the 3-D view held (the tool's and the base's positions and attitudes, the cable's nodes,
# the desired point, at the time stamp of the scene it drew) equals the tool.csv, base.csv and cable.csv rows of
# that step (the cable's nodes as the float32 the view's line holds). Screenshot: WORK/live-page3d.png.
source "$(dirname "$0")/../dds/lib.sh"
PORT=$((48000 + DOMAIN))
CHROMIUM=${CHROMIUM:-/usr/bin/chromium}
[ -x "$CHROMIUM" ] || fail "$CHROMIUM not found (Debian's chromium: apt-get install chromium; deploy/bootstrap.sh does)"
[ -d "$SRC/web/node_modules/puppeteer-core" ] || fail "web/node_modules missing: cd web && npm ci --ignore-scripts"
SPACE="$SRC/deploy/scenarios/paper3d.yaml"
sed "s/^duration_s: .*/duration_s: 600/" "$SPACE" >"$WORK/paper3d600.yaml"
[ "$(diff "$SPACE" "$WORK/paper3d600.yaml" | grep -c '^>')" = 1 ] || fail "$SPACE: no single top-level duration_s line"
spawn launch env TANDEM_BIN_DIR="$BIN" "$SRC/deploy/launch.sh" "$WORK/paper3d600.yaml" --domain "$DOMAIN" \
  "${TOLERANT[@]}" --out "$WORK/run" --live-port "$PORT"
launch=$LAST_PID
wait_for_line "$WORK/launch.out" "live server on http://127.0.0.1:$PORT/" 30 || fail "no live server: $(tail "$WORK/launch.out")"
CHROMIUM="$CHROMIUM" node "$SRC/tests/live/page_check3d.mjs" "$SRC/web" "http://127.0.0.1:$PORT/" "$WORK/live-page3d.png" \
  "$WORK/view3d.json" >"$WORK/page.out" 2>&1 || fail "page check failed: $(cat "$WORK/page.out")"
cat "$WORK/page.out"
# A hang guard, not a speed claim: after the stop the ground station closes the CSV files and run.mcap.
wait_pid "$launch" $((150 * ${TANDEM_TEST_TIME_FACTOR:-1})); status=$?
[ $status -eq 0 ] || fail "run failed ($status): $(tail -20 "$WORK/launch.out")"
[ -s "$WORK/live-page3d.png" ] || fail "no screenshot"
python3 - "$WORK" <<'PY' || fail "the 3-D view against the CSV files failed"
import csv, json, struct, sys
work = sys.argv[1]
s = json.load(open(f"{work}/run/summary.json"))
assert s["stopped_by_operator"] is True, "not stopped by the operator"
live = s["live"]
assert live["clients_connected"] >= 1 and live["commands_received"] >= 3, live  # the waypoint, disturb z off, the stop
import math
off = [c for c in s["commands"] if c["command"].startswith("disturb z off")]
assert len(off) == 1 and off[0]["ack"]["accepted"] and off[0]["ack"]["by"] == "tandem-base-uav", s["commands"]
k_off = off[0]["ack"]["step"]
after = 0
with open(f"{work}/run/base.csv") as f:
    for r in csv.DictReader(f):
        k, t, z = int(r["step"]), float(r["t_s"]), float(r["z_m"])
        if k <= k_off:
            assert abs(z - 0.1 * math.sin(t)) < 1e-12, ("z before the command", k, z)
        elif t >= k_off * 1e-3 + 1.0 + 1e-9:
            assert z == 0.0 and float(r["vz_mps"]) == 0.0, ("z after the blend", k, z, r["vz_mps"])
            after += 1
assert after >= 400, f"only {after} rows past the blend"  # the page waited 1.5 s of the run's time
print(f"disturb z off applied at step {k_off}: z the scenario's before, exactly 0 for the {after} rows past the blend")
v = json.load(open(f"{work}/view3d.json"))
t_ns = int(v["t_ns"])
def row(name):  # the row of the step the view drew, by its time stamp round(t_s * 1e9)
    with open(f"{work}/run/{name}") as f:
        for r in csv.DictReader(f):
            if round(float(r["t_s"]) * 1e9) == t_ns:
                return r
    raise AssertionError(f"no {name} row at {t_ns} ns")
tool, base, cable = row("tool.csv"), row("base.csv"), row("cable.csv")
xyz = lambda r, k=("x_m", "y_m", "z_m"): [float(r[c]) for c in k]
assert v["tool"]["position"] == xyz(tool), (v["tool"], tool)
assert v["tool"]["attitude"] == [float(tool[c]) for c in ("qw", "qx", "qy", "qz")], (v["tool"], tool)
assert v["base"]["position"] == xyz(base), (v["base"], base)
att = [float(base[c]) for c in ("qw", "qx", "qy", "qz")] if "qw" in base else [1.0, 0.0, 0.0, 0.0]
assert v["base"]["attitude"] == att, (v["base"], att)
assert v["desired"] == xyz(tool, ("xd_m", "yd_m", "zd_m")), (v["desired"], tool)
f32 = lambda x: struct.unpack("f", struct.pack("f", x))[0]
nodes = sum(1 for h in cable if h.startswith("node") and h.endswith("_z_m"))
assert len(v["cable"]) == nodes, (len(v["cable"]), nodes)
for i, p in enumerate(v["cable"]):
    assert p == [f32(float(cable[f"node{i}_{a}_m"])) for a in "xyz"], (i, p)
print(f"the 3-D view at t = {tool['t_s']} s equals the CSV rows: tool at {v['tool']['position']}, attitude "
      f"{v['tool']['attitude']}, base at {v['base']['position']}, {nodes} cable nodes")
PY
rm -f "$WORK/run/run.mcap"  # several GB: the test has read what it needs
pass "the 3-D live page drew the run (WebGL, three.js from the ground station), turned, plotted, sent a 3-D waypoint; its view equals the CSV rows; screenshot $WORK/live-page3d.png"
