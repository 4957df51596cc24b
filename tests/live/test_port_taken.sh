#!/usr/bin/env bash
# A live port already taken (here by a plain listening socket) is reported by the ground station, and the run
# goes on without a live server: a lockstep launch of paper.yaml completes (exit 0) with every row recorded.
source "$(dirname "$0")/../dds/lib.sh"
PORT=$((48000 + DOMAIN))
spawn holder python3 -c 'import socket, sys, time
s = socket.socket(); s.bind(("127.0.0.1", int(sys.argv[1]))); s.listen()
print("listening", flush=True)
time.sleep(600)  # holds the port until the test ends (cleanup stops it)' "$PORT"
wait_for_line "$WORK/holder.out" "^listening" 10 || fail "cannot hold port $PORT: $(cat "$WORK/holder.out")"
TANDEM_BIN_DIR="$BIN" timeout 120 "$SRC/deploy/launch.sh" "$PAPER" --domain "$DOMAIN" "${TOLERANT[@]}" --out "$WORK/run" \
  --live-port "$PORT" </dev/null >"$WORK/launch.out" 2>&1
status=$?
[ $status -eq 0 ] || fail "launch.sh exited $status: $(tail -20 "$WORK/launch.out")"
grep -q "live server: cannot listen on 127.0.0.1:$PORT: Address already in use; the run goes on without it" \
  "$WORK/launch.out" || fail "the taken port is not reported: $(grep -i live "$WORK/launch.out")"
[ "$(wc -l <"$WORK/run/tool.csv")" -eq 10001 ] || fail "tool.csv incomplete"
python3 -c 'import json, sys; s = json.load(open(sys.argv[1])); assert "live" not in s and s["completed"], s.get("live")' \
  "$WORK/run/summary.json" || fail "summary.json"
pass "port $PORT taken: reported, and the run completed without the live server"
