#!/usr/bin/env bash
# The live page in headless Chromium during a run started as a user would (deploy/launch.sh with --live-port;
# paper.yaml made 600 s long, lockstep, so that the run outlasts the browser's start on a loaded machine and no
# real-time deadline depends on Chromium's load): the page and uPlot come from the ground station, the plots
# update, a waypoint sent from the page's form is acknowledged, the screenshot is kept as WORK/live-page.png
# (docs/figures/live-page.png is a copy of one), and the page's stop button ends the run. summary.json then has
# the waypoint, accepted, and the operator's stop.
source "$(dirname "$0")/../dds/lib.sh"
PORT=$((48000 + DOMAIN))
CHROMIUM=${CHROMIUM:-/usr/bin/chromium}
[ -x "$CHROMIUM" ] || fail "$CHROMIUM not found (Debian's chromium: apt-get install chromium; deploy/bootstrap.sh does)"
[ -d "$SRC/web/node_modules/puppeteer-core" ] || fail "web/node_modules missing: cd web && npm ci --ignore-scripts"
scenario_with_duration 600 "$WORK/paper600.yaml"
spawn launch env TANDEM_BIN_DIR="$BIN" "$SRC/deploy/launch.sh" "$WORK/paper600.yaml" --domain "$DOMAIN" \
  "${TOLERANT[@]}" --out "$WORK/run" --live-port "$PORT"
launch=$LAST_PID
wait_for_line "$WORK/launch.out" "live server on http://127.0.0.1:$PORT/" 30 || fail "no live server: $(tail "$WORK/launch.out")"
CHROMIUM="$CHROMIUM" node "$SRC/tests/live/page_check.mjs" "$SRC/web" "http://127.0.0.1:$PORT/" "$WORK/live-page.png" \
  >"$WORK/page.out" 2>&1 || fail "page check failed: $(cat "$WORK/page.out")"
cat "$WORK/page.out"
# A hang guard, not a speed claim: after the stop the ground station closes some 10^5 steps of CSV and run.mcap
# (several hundred MB) and draws tracking.png, which takes tens of seconds on a loaded machine.
wait_pid "$launch" $((150 * ${TANDEM_TEST_TIME_FACTOR:-1})); status=$?
[ $status -eq 0 ] || fail "run failed ($status): $(tail -20 "$WORK/launch.out")"
[ -s "$WORK/live-page.png" ] || fail "no screenshot"
python3 - "$WORK/run/summary.json" <<'PY' || fail "summary.json check failed"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["stopped_by_operator"] is True, "not stopped by the operator"
cmds = [c for c in s["commands"] if "waypoint (6, 1) in 2 s" in c["command"]]
assert cmds and cmds[0]["ack"]["accepted"], s["commands"]
assert s["live"]["clients_connected"] >= 1 and s["live"]["http_requests"] >= 5, s["live"]
print("steps recorded before the stop:", s.get("steps_recorded"), "; live:", {k: s["live"][k] for k in
      ("clients_connected", "http_requests", "messages_sent", "commands_received")})
PY
pass "the live page plotted the run, its waypoint was acknowledged, its stop button ended the run; screenshot $WORK/live-page.png"
