#!/usr/bin/env bash
# The live page in headless Chromium during a real-time run started as a user would (deploy/launch.sh with
# --live-port; paper.yaml run for 30 s): the page and uPlot come from the ground station, the plots update, a
# waypoint sent from the page's form is acknowledged, and the screenshot is kept as WORK/live-page.png (the
# copy in docs/figures/ is taken from it). The waypoint is in summary.json's commands, accepted.
source "$(dirname "$0")/../dds/lib.sh"
PORT=$((48000 + DOMAIN))
CHROMIUM=${CHROMIUM:-/usr/bin/chromium}
[ -x "$CHROMIUM" ] || fail "$CHROMIUM not found (Debian's chromium: apt-get install chromium; deploy/bootstrap.sh does)"
[ -d "$SRC/web/node_modules/puppeteer-core" ] || fail "web/node_modules missing: cd web && npm ci --ignore-scripts"
scenario_with_duration 30 "$WORK/paper30.yaml"
spawn launch env TANDEM_BIN_DIR="$BIN" "$SRC/deploy/launch.sh" "$WORK/paper30.yaml" --mode realtime --domain "$DOMAIN" \
  --out "$WORK/run" --live-port "$PORT"
launch=$LAST_PID
wait_for_line "$WORK/launch.out" "live server on http://127.0.0.1:$PORT/" 30 || fail "no live server: $(tail "$WORK/launch.out")"
CHROMIUM="$CHROMIUM" node "$SRC/tests/live/page_check.mjs" "$SRC/web" "http://127.0.0.1:$PORT/" "$WORK/live-page.png" \
  >"$WORK/page.out" 2>&1 || fail "page check failed: $(cat "$WORK/page.out")"
cat "$WORK/page.out"
wait_pid "$launch" 60; status=$?
[ $status -eq 0 ] || fail "run failed ($status): $(tail -20 "$WORK/launch.out")"
[ -s "$WORK/live-page.png" ] || fail "no screenshot"
python3 - "$WORK/run/summary.json" <<'PY' || fail "summary.json check failed"
import json, sys
s = json.load(open(sys.argv[1]))
cmds = [c for c in s["commands"] if "waypoint (6, 1) in 2 s" in c["command"]]
assert cmds and cmds[0]["ack"]["accepted"], s["commands"]
assert s["live"]["clients_connected"] >= 1 and s["live"]["http_requests"] >= 5, s["live"]
PY
pass "the live page plotted the run and its waypoint was acknowledged; screenshot $WORK/live-page.png"
