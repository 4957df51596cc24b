#!/usr/bin/env bash
# (args: BIN SRC DOMAIN WORK CLIENTS) A lockstep run of paper.yaml with CLIENTS (0, 1 or 3) Foxglove clients
# attached to the ground station's live server before the start, subscribed to every channel: tool.csv,
# base.csv and cable.csv are byte-identical to tandem-sim's in-process run, so watching a run does not change
# it. With 3 clients, one of them is stuck (subscribes, then never reads): the run is not held up by it, and
# the other two get valid messages on every channel. summary.json "live" counts the clients.
source "$(dirname "$0")/../dds/lib.sh"
CLIENTS=${5:?number of clients: 0, 1 or 3}
PORT=$((48000 + DOMAIN))
[ "$CLIENTS" = 0 ] || [ -d "$SRC/web/node_modules/@foxglove/ws-protocol" ] ||
  fail "web/node_modules missing: cd web && npm ci --ignore-scripts"
"$BIN/tandem-sim" "$PAPER" --controller ehgo --out "$WORK/sim" >"$WORK/sim.out" 2>&1 || fail "tandem-sim failed: $(cat "$WORK/sim.out")"
mkdir -p "$WORK/logs"
spawn gs $(node_cmd tandem-ground-station --scenario "$PAPER" --out "$WORK/run" --no-stdin "${TOLERANT[@]}" --live-port "$PORT")
gs=$LAST_PID
wait_for_line "$WORK/gs.out" "live server on http://127.0.0.1:$PORT/" 20 || fail "no live server: $(tail -3 "$WORK/gs.out")"
modes=()
case "$CLIENTS" in
  0) ;;
  1) modes=(watch) ;;
  3) modes=(watch watch stuck) ;;
  *) fail "CLIENTS must be 0, 1 or 3" ;;
esac
clients=()
for i in "${!modes[@]}"; do
  spawn "client$i" node "$SRC/tests/live/foxglove_check.mjs" "$SRC/web" "ws://127.0.0.1:$PORT" "$WORK/client$i.json" \
    "${modes[$i]}" 90
  clients+=("$LAST_PID")
  wait_for_line "$WORK/client$i.out" "^subscribed [0-9]+ channels" 20 || fail "client $i did not subscribe: $(cat "$WORK/client$i.out")"
done
spawn cable $(node_cmd tandem-cable-sim --scenario "$PAPER" "${TOLERANT[@]}")
spawn base $(node_cmd tandem-base-uav --scenario "$PAPER" "${TOLERANT[@]}")
spawn tool $(node_cmd tandem-tool-uav --scenario "$PAPER" "${TOLERANT[@]}" --controller ehgo)
wait_pid "$gs" 120; status=$?
[ $status -eq 0 ] || fail "ground station exited $status: $(tail -5 "$WORK/gs.out")"
for f in tool.csv base.csv cable.csv; do
  cmp "$WORK/sim/$f" "$WORK/run/$f" || fail "$f differs from tandem-sim's with $CLIENTS live clients attached"
done
for i in "${!modes[@]}"; do
  [ "${modes[$i]}" = watch ] || continue
  wait_pid "${clients[$i]}" 20 || fail "client $i failed: $(cat "$WORK/client$i.out")"
done
python3 - "$WORK" "$CLIENTS" "${modes[@]}" <<'PY' || fail "live clients check failed"
import json, sys
work, n, modes = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
live = json.load(open(f"{work}/run/summary.json"))["live"]
assert live["clients_connected"] == n, live
assert live["steps_offered"] == 500, live  # every 20th of 10000 steps (50 Hz at 1 kHz)
for i, mode in enumerate(modes):
    if mode != "watch":
        continue
    c = json.load(open(f"{work}/client{i}.json"))
    assert not c["errors"] and c["closed"], c["errors"]
    for topic, ch in c["channels"].items():
        assert ch["invalid"] == 0, (i, topic, ch["invalidExamples"])
        if topic != "/events":
            assert ch["count"] > 0, (i, topic, ch)
    print(f"client {i}: " + ", ".join(f"{t} {ch['count']}" for t, ch in sorted(c["channels"].items())))
print("live:", {k: live[k] for k in ("steps_offered", "steps_dropped_handoff", "steps_streamed", "messages_sent",
                                      "frames_dropped_slow_clients")})
PY
pass "tool.csv, base.csv, cable.csv identical to tandem-sim with $CLIENTS live clients attached"
