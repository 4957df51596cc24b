#!/usr/bin/env bash
# What a web page open in the user's browser can send a running ground station, end to end: a WebSocket upgrade
# from a foreign Origin or to a foreign Host (DNS rebinding), GET / with a foreign Host, and fetch()'s POST of
# "stop\n" to the command port. Each is refused (403, or the command port closes the connection and logs it),
# sent before the run starts; the lockstep run of paper.yaml then completes, not stopped by the operator, with
# no command recorded, and summary.json "live" counts the refusals. The page's own origin is still served.
source "$(dirname "$0")/../dds/lib.sh"
PORT=$((48000 + DOMAIN)); CPORT=$((PORT + 1))
spawn gs $(node_cmd tandem-ground-station --scenario "$PAPER" --out "$WORK/run" --no-stdin "${TOLERANT[@]}" \
  --live-port "$PORT" --command-port "$CPORT")
gs=$LAST_PID
wait_for_line "$WORK/gs.out" "live server on http://127.0.0.1:$PORT/" 20 || fail "no live server: $(tail -3 "$WORK/gs.out")"
wait_for_line "$WORK/gs.out" "command port listening on 127.0.0.1:$CPORT" 20 || fail "no command port"
ws=(-H "Connection: Upgrade" -H "Upgrade: websocket" -H "Sec-WebSocket-Version: 13"
    -H "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==" -H "Sec-WebSocket-Protocol: foxglove.websocket.v1")
code() { curl -s -o "$WORK/body" -w '%{http_code}' --max-time 10 "$@"; }
c=$(code "${ws[@]}" -H "Origin: http://evil.example" "http://127.0.0.1:$PORT/")
[ "$c" = 403 ] || fail "an upgrade from Origin http://evil.example got $c"
grep -q "Origin 'http://evil.example'" "$WORK/body" || fail "403 without its reason: $(cat "$WORK/body")"
c=$(code "${ws[@]}" -H "Host: evil.example:$PORT" "http://127.0.0.1:$PORT/")
[ "$c" = 403 ] || fail "an upgrade to Host evil.example got $c"
c=$(code -H "Host: evil.example:$PORT" "http://127.0.0.1:$PORT/")
[ "$c" = 403 ] || fail "GET / with Host evil.example got $c"
grep -q "DNS rebinding" "$WORK/body" || fail "403 without its reason: $(cat "$WORK/body")"
# What fetch("http://127.0.0.1:CPORT/", {method: "POST", mode: "no-cors", body: "stop\n"}) sends.
curl -s --max-time 10 -H "Origin: http://evil.example" -H "Content-Type: text/plain" --data-binary $'stop\n' \
  "http://127.0.0.1:$CPORT/" >"$WORK/cport.out" 2>&1
wait_for_line "$WORK/gs.out" "command port: connection from 127\.0\.0\.1:[0-9]+ closed, nothing in it run: it opened with an HTTP request 'POST / HTTP/1\.1'" 10 ||
  fail "the command port did not log the HTTP request it refused"
# The page's own origin is served (the page's WebSocket is checked by live.page).
c=$(code -H "Origin: http://127.0.0.1:$PORT" "http://127.0.0.1:$PORT/app.js")
[ "$c" = 200 ] || fail "the page's own origin got $c"
spawn cable $(node_cmd tandem-cable-sim --scenario "$PAPER" "${TOLERANT[@]}")
spawn base $(node_cmd tandem-base-uav --scenario "$PAPER" "${TOLERANT[@]}")
spawn tool $(node_cmd tandem-tool-uav --scenario "$PAPER" "${TOLERANT[@]}")
wait_pid "$gs" 120; status=$?
[ $status -eq 0 ] || fail "ground station exited $status: $(tail -5 "$WORK/gs.out")"
python3 - "$WORK/run/summary.json" <<'PY' || fail "summary.json: $(cat "$WORK/run/summary.json" | head -c 600)"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["completed"] and not s["stopped_by_operator"], "the run was stopped"
assert not s["commands"], s["commands"]
live = s["live"]
assert live["http_origin_refused"] == 1 and live["http_host_refused"] == 2, live
assert live["commands_received"] == 0, live
PY
pass "foreign Origin and Host refused (403), the command port closed an HTTP request, the run completed unstopped"
