#!/usr/bin/env bash
# A real Foxglove client on a real-time run of paper.yaml (10 s at 1 kHz; the four participants on this test's
# domain, the ground station's live server on port 48000 + domain at --live-rate-hz 25):
# - serverInfo with clientPublish and time; every advertised channel subscribed; every message valid against
#   its channel's advertised JSON schema; time stamps in order;
# - the rate, counted: attached before the start, the client gets every 40th step of each step channel (a
#   message per 1/25 s of simulation time, 250 in 10 s), no two closer than 1/25 s, and no fewer than 90 % of
#   them (a message dropped to a slow moment is counted, not an error);
# - commands on /command: a reachable waypoint is sent, acknowledged (status and /events) and steers the run
#   (tool.csv's desired position reaches it, the scene's desired path ends at it from the step the tool took
#   it on, in the live scene and in run.mcap); a payload that is not JSON, a waypoint out of the cable's reach
#   and an unknown command each get an error status saying why. summary.json's "live" counts it all.
source "$(dirname "$0")/../dds/lib.sh"
PORT=$((48000 + DOMAIN))
RATE=25
command -v node >/dev/null || fail "node not found (deploy/bootstrap.sh installs nodejs)"
[ -d "$SRC/web/node_modules/@foxglove/ws-protocol" ] || fail "web/node_modules missing: cd web && npm ci --ignore-scripts"
mkdir -p "$WORK/logs"
rt() { node_cmd "$@" --mode realtime --scenario "$PAPER"; }
spawn gs $(rt tandem-ground-station --out "$WORK/run" --no-stdin --live-port "$PORT" --live-rate-hz "$RATE")
gs=$LAST_PID
wait_for_line "$WORK/gs.out" "live server on http://127.0.0.1:$PORT/" 20 || fail "no live server: $(tail -3 "$WORK/gs.out")"
spawn client node "$SRC/tests/live/foxglove_check.mjs" "$SRC/web" "ws://127.0.0.1:$PORT" "$WORK/client.json" commands 90
client=$LAST_PID
wait_for_line "$WORK/client.out" "^subscribed [0-9]+ channels" 20 || fail "client did not subscribe: $(cat "$WORK/client.out")"
# The run starts only now, so the client sees every step from the first.
spawn cable $(rt tandem-cable-sim)
spawn base $(rt tandem-base-uav)
spawn tool $(rt tandem-tool-uav)
wait_pid "$gs" 90; status=$?
# A run that completed with real-time alarms (a stream that stopped for longer than --stale-after-s while the machine
# stalled: exit 1, "completed with N alarm(s)") is still a whole run for what this test checks, the Foxglove client's
# view of it; which alarms a loaded machine raises is the timing tests' subject (tests/dds/test_realtime*.sh).
if [ $status -eq 1 ] && grep -q "^tandem-ground-station: completed with [0-9]* alarm(s)" "$WORK/gs.out"; then
  echo "note: the run completed with real-time alarms: $(grep -m1 '^tandem-ground-station: completed' "$WORK/gs.out")"
elif [ $status -ne 0 ]; then
  fail "ground station exited $status: $(tail -5 "$WORK/gs.out")"
fi
wait_pid "$client" 20; cstatus=$?
[ $cstatus -eq 0 ] || fail "client exited $cstatus: $(cat "$WORK/client.out"; head -c 2000 "$WORK/client.json")"
node "$SRC/tests/live/scene_paths.mjs" "$SRC/web" "$WORK/run/run.mcap" >"$WORK/mcap_paths.json" ||
  fail "cannot read the scene of $WORK/run/run.mcap"
python3 - "$WORK/client.json" "$WORK/run" "$RATE" "$WORK/mcap_paths.json" <<'PY' || fail "live client check failed (see $WORK/client.json)"
import csv, json, sys
c = json.load(open(sys.argv[1]))
run, rate = sys.argv[2], float(sys.argv[3])
summary = json.load(open(f"{run}/summary.json"))
assert not c["errors"], c["errors"]
info = c["serverInfo"]
assert set(info["capabilities"]) >= {"clientPublish", "time"} and info["supportedEncodings"] == ["json"], info
assert info["metadata"]["scenario"] == "paper", info["metadata"]
steps = int(info["metadata"]["steps"])
stride = round(1 / (rate * 0.001))  # paper.yaml: control_period_s 0.001
want = len(range(0, steps, stride))
step_topics = ["/tool/state", "/tool/telemetry", "/base/state", "/cable", "/scene", "/tf/base", "/tf/tool"]
assert set(c["channels"]) == set(step_topics + ["/events"]), sorted(c["channels"])
for topic in step_topics:
    ch = c["channels"][topic]
    assert ch["encoding"] == "json", (topic, ch)
    assert ch["invalid"] == 0, (topic, ch["invalid"], ch["invalidExamples"])
    assert ch["outOfOrder"] == 0, (topic, ch)
    # At most the rate (no two messages closer than 1/rate in simulation time), and nearly all of them.
    assert int(ch["minGapNs"]) >= stride * 1_000_000, (topic, ch["minGapNs"])
    assert 0.9 * want <= ch["count"] <= want, (topic, ch["count"], want)
    print(f"{topic}: {ch['count']} of {want} messages, {ch['schemaName']}, all valid")
assert c["channels"]["/events"]["invalid"] == 0, c["channels"]["/events"]
assert c["timeFrames"] > 0.9 * want and int(c["lastTimeNs"]) == (steps - 1) * 1_000_000, (c["timeFrames"], c["lastTimeNs"])
st = [s["message"] for s in c["statuses"]]
lvl = {s["message"]: s["level"] for s in c["statuses"]}
def one(pred, what):
    hits = [m for m in st if pred(m)]
    assert hits, f"no status {what}: {st}"
    return hits[0]
sent = one(lambda m: m.startswith("command ") and "waypoint (6, 1) in 2 s" in m, "for the waypoint sent")
wid = int(sent.split()[1])
acked = one(lambda m: m.startswith(f"ack {wid}: accepted by tandem-tool-uav at step "), "acknowledging the waypoint")
assert lvl[sent] == 0 and lvl[acked] == 0
bad = one(lambda m: "not JSON" in m, "for the payload that is not JSON")
far = one(lambda m: m.startswith("ack ") and ": refused by tandem-tool-uav" in m, "refusing the far waypoint")
unk = one(lambda m: m.startswith("error: fly: unknown command"), "for the unknown command")
assert lvl[bad] == lvl[far] == lvl[unk] == 2, (bad, far, unk)
print("statuses:", sent, "|", acked, "|", bad, "|", far, "|", unk)
kinds = [(e["kind"], e["command_id"]) for e in c["events"]]
assert ("command", wid) in kinds and ("ack", wid) in kinds and any(k == "refused" for k, _ in kinds), kinds
# The waypoint steered the run: from 7 s (5 s of paper.yaml's own waypoint, then 2 s to (6, 1)) the desired
# position in tool.csv is (6, 1).
rows = list(csv.DictReader(open(f"{run}/tool.csv")))
assert [int(r["step"]) for r in rows] == list(range(steps)), "tool.csv incomplete"
late = [r for r in rows if float(r["t_s"]) >= 7.01]
assert late and all(abs(float(r["xd_m"]) - 6.0) < 1e-12 and abs(float(r["yd_m"]) - 1.0) < 1e-12 for r in late), late[:1]
# The scene's desired path: the scenario's plan, then, from the step the tool took the waypoint, that plan
# with (6, 1) appended (the far waypoint was refused: no change).
ack_step = next(e["step"] for e in c["events"] if e["kind"] == "ack" and e["command_id"] == wid)
paths = [(int(t), p) for t, p in c["desiredPaths"]]
assert [p for _, p in paths] == [[[5, 0], [7, 2]], [[5, 0], [7, 2], [6, 1]]], paths
assert paths[1][0] >= ack_step * 1_000_000, (paths, ack_step)  # never drawn before the tool took it
print("scene's desired path:", paths)
# run.mcap draws the same two paths, the new one from the acknowledgement's step on (or, when the row of that
# step was written before the acknowledgement came in, from the next row written).
recorded = [(int(t), p) for t, p in json.load(open(sys.argv[4]))]
assert [p for _, p in recorded] == [p for _, p in paths] and recorded[1][0] >= ack_step * 1_000_000, (recorded, ack_step)
print("run.mcap's desired path:", recorded)
cmds = {x["id"]: x for x in summary["commands"]}
assert cmds[wid]["ack"]["accepted"] and "waypoint (6, 1)" in cmds[wid]["command"], cmds[wid]
live = summary["live"]
assert live["clients_connected"] == 1 and live["commands_received"] == 3 and live["malformed_messages"] == 1, live
assert live["steps_offered"] == want and live["port"] == int(c["url"].rsplit(":", 1)[1]), live
print("summary.json live:", {k: live[k] for k in ("steps_offered", "steps_dropped_handoff", "messages_sent",
      "messages_decimated", "frames_dropped_slow_clients", "commands_received", "malformed_messages")})
PY
pass "Foxglove client: every channel valid at $RATE Hz; waypoint acknowledged and in tool.csv; bad commands answered"
