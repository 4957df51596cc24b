#!/usr/bin/env bash
# (args: BIN SRC DOMAIN WORK) A lockstep run of paper3d.yaml (dimension: 3, EHGO) with a Foxglove client
# (@foxglove/ws-protocol over ws) attached to the ground station's live server before the start, subscribed to
# every channel: the server says dimension 3 and advertises the 3-D schemas (tandem.ToolState3, ...); every
# message validates against its channel's schema; every step channel streams; each /scene the client kept draws
# the tool at tool.csv's position and attitude (qw..qz) of its step, the base at base.csv's and the cable through
# cable.csv's nodes, exactly; and tool.csv, base.csv, cable.csv are byte-identical to tandem-sim's in-process run,
# so watching a 3-D run does not change it.
source "$(dirname "$0")/../dds/lib.sh"
PORT=$((48000 + DOMAIN))
SPACE="$SRC/deploy/scenarios/paper3d.yaml"
[ -d "$SRC/web/node_modules/@foxglove/ws-protocol" ] || fail "web/node_modules missing: cd web && npm ci --ignore-scripts"
"$BIN/tandem-sim" "$SPACE" --controller ehgo --out "$WORK/sim" >"$WORK/sim.out" 2>&1 || fail "tandem-sim failed: $(cat "$WORK/sim.out")"
mkdir -p "$WORK/logs"
spawn gs $(node_cmd tandem-ground-station --scenario "$SPACE" --controller ehgo --out "$WORK/run" --no-stdin "${TOLERANT[@]}" \
  --live-port "$PORT")
gs=$LAST_PID
wait_for_line "$WORK/gs.out" "live server on http://127.0.0.1:$PORT/" 20 || fail "no live server: $(tail -3 "$WORK/gs.out")"
spawn client node "$SRC/tests/live/foxglove_check.mjs" "$SRC/web" "ws://127.0.0.1:$PORT" "$WORK/client.json" watch 90
client=$LAST_PID
wait_for_line "$WORK/client.out" "^subscribed [0-9]+ channels" 20 || fail "the client did not subscribe: $(cat "$WORK/client.out")"
spawn cable $(node_cmd tandem-cable-sim --scenario "$SPACE" "${TOLERANT[@]}" --controller ehgo)
spawn base $(node_cmd tandem-base-uav --scenario "$SPACE" "${TOLERANT[@]}" --controller ehgo)
spawn tool $(node_cmd tandem-tool-uav --scenario "$SPACE" "${TOLERANT[@]}" --controller ehgo)
wait_pid "$gs" 120; status=$?
[ $status -eq 0 ] || fail "ground station exited $status: $(tail -5 "$WORK/gs.out")"
for f in tool.csv base.csv cable.csv; do
  cmp "$WORK/sim/$f" "$WORK/run/$f" || fail "$f differs from tandem-sim's with a live client attached"
done
wait_pid "$client" 20 || fail "the client failed: $(cat "$WORK/client.out")"
python3 - "$WORK" <<'PY' || fail "Foxglove client check failed"
import csv, json, sys
work = sys.argv[1]
c = json.load(open(f"{work}/client.json"))
assert not c["errors"] and c["closed"], c["errors"]
assert c["serverInfo"]["metadata"]["dimension"] == "3", c["serverInfo"]["metadata"]
want = {"/tool/state": "tandem.ToolState3", "/tool/telemetry": "tandem.ToolTelemetry3", "/base/state": "tandem.BaseState3",
        "/cable": "tandem.CableState3", "/scene": "foxglove.SceneUpdate", "/tf/base": "foxglove.FrameTransform",
        "/tf/tool": "foxglove.FrameTransform", "/events": "tandem.Event"}
assert {t: ch["schemaName"] for t, ch in c["channels"].items()} == want, c["channels"]
for topic, ch in c["channels"].items():
    assert ch["invalid"] == 0, (topic, ch["invalidExamples"])
    assert ch["outOfOrder"] == 0, (topic, ch)
    if topic != "/events":
        assert ch["count"] > 0, (topic, ch)
def rows(name):  # by the step's time stamp, round(t_s * 1e9), as the server stamps a message
    return {round(float(r["t_s"]) * 1e9): r for r in csv.DictReader(open(f"{work}/run/{name}"))}
tool, base, cable = rows("tool.csv"), rows("base.csv"), rows("cable.csv")
scenes = c["scenes"]
assert len(scenes) >= 2, scenes
nodes = sum(1 for h in next(iter(cable.values())) if h.startswith("node") and h.endswith("_z_m"))
for t_ns, drawn in scenes:
    t_ns = int(t_ns)
    assert t_ns in tool, f"no tool.csv row at {t_ns} ns"
    for body, row in (("tool", tool[t_ns]), ("base", base[t_ns])):
        p, q = drawn[body]["position"], drawn[body]["orientation"]
        assert [p["x"], p["y"], p["z"]] == [float(row[k]) for k in ("x_m", "y_m", "z_m")], (body, t_ns, p, row)
        att = [float(row[k]) for k in ("qw", "qx", "qy", "qz")] if "qw" in row else [1.0, 0.0, 0.0, 0.0]
        assert [q["w"], q["x"], q["y"], q["z"]] == att, (body, t_ns, q, att)
    pts = drawn["cable"]
    assert len(pts) == nodes, (len(pts), nodes)
    for i, p in enumerate(pts):
        assert [p["x"], p["y"], p["z"]] == [float(cable[t_ns][f"node{i}_{a}_m"]) for a in "xyz"], (t_ns, i, p)
r = tool[int(scenes[-1][0])]
print(f"{len(scenes)} scenes equal to the CSV rows of their steps; the last at t = {r['t_s']} s: tool at "
      f"({r['x_m']}, {r['y_m']}, {r['z_m']}), attitude ({r['qw']}, {r['qx']}, {r['qy']}, {r['qz']})")
print("client: " + ", ".join(f"{t} {ch['count']}" for t, ch in sorted(c["channels"].items())))
PY
pass "a Foxglove client got the 3-D channels; its scenes equal the CSV rows; tool.csv, base.csv, cable.csv identical to tandem-sim"
