#!/usr/bin/env bash
# Two launches and one run folder (domains DOMAIN and DOMAIN+1): while a run is in progress a second
# deploy/launch.sh into its folder is refused (exit 2) before it starts anything, the first run's tool.csv holds
# its own steps only, a later launch into the finished folder is refused and leaves its logs alone, and
# --overwrite runs into it.
source "$(dirname "$0")/lib.sh"
OTHER=$((DOMAIN + 1))
PORT=$((47000 + DOMAIN))
LONG="$WORK/long.yaml"
SHORT="$WORK/short.yaml"
scenario_with_duration 60 "$LONG"
scenario_with_duration 1 "$SHORT"
out="$WORK/run"
launch() { TANDEM_BIN_DIR="$BIN" timeout 120 "$SRC/deploy/launch.sh" "$@" </dev/null; }

spawn first env TANDEM_BIN_DIR="$BIN" "$SRC/deploy/launch.sh" "$LONG" --domain "$DOMAIN" "${TOLERANT[@]}" \
  --out "$out" --command-port "$PORT"
first=$LAST_PID
wait_for_line "$WORK/first.out" "^running paper" 30 || fail "first run did not start: $(tail "$WORK/first.out")"

launch "$PAPER" --domain "$OTHER" --out "$out" >"$WORK/second.out" 2>&1; status=$?
[ $status -eq 2 ] || fail "second launch into a folder in use exited $status, want 2: $(tail "$WORK/second.out")"
grep -q "launch.sh: run folder '$out' is in use by another run; use another --out" "$WORK/second.out" ||
  fail "second launch did not say the folder is in use: $(cat "$WORK/second.out")"
[ -e "$out/logs/tandem-base-uav.out" ] || fail "first run has no logs"

exec 3<>"/dev/tcp/127.0.0.1/$PORT" || fail "cannot connect to the command port $PORT"
printf 'stop\n' >&3
exec 3>&-
wait_pid "$first" 60; status=$?
[ $status -eq 0 ] || fail "first run exited $status: $(tail -5 "$WORK/first.out")"
python3 - "$out" <<'PY' || fail "tool.csv is not the first run's alone"
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1] + "/tool.csv")))
steps = [int(r["step"]) for r in rows]
s = json.load(open(sys.argv[1] + "/summary.json"))
assert steps == list(range(len(steps))), "steps not 0..n-1 in order"
assert len(steps) == s["steps_recorded"], (len(steps), s["steps_recorded"])
print(f"first run: {len(steps)} rows, steps 0..{len(steps) - 1}")
PY

logs_before=$(cat "$out/logs/"* | md5sum)
launch "$SHORT" --domain "$OTHER" --out "$out" >"$WORK/third.out" 2>&1; status=$?
[ $status -eq 2 ] || fail "launch into a finished run's folder exited $status, want 2: $(tail "$WORK/third.out")"
grep -q "launch.sh: run folder '$out' already holds a run (tool.csv); use --overwrite or another --out" "$WORK/third.out" ||
  fail "refusal does not name the folder and the file: $(cat "$WORK/third.out")"
[ "$(cat "$out/logs/"* | md5sum)" = "$logs_before" ] || fail "the refused launch changed the first run's logs"

# The ground station on its own refuses the folder too, before it announces itself (no peers needed).
timeout 30 "$BIN/tandem-ground-station" --scenario "$SHORT" --domain "$OTHER" --out "$out" --no-stdin --join-timeout-s 5 \
  </dev/null >"$WORK/gs_direct.out" 2>&1; status=$?
[ $status -eq 2 ] || fail "ground station into a used folder exited $status, want 2: $(tail -3 "$WORK/gs_direct.out")"
grep -q "run folder '$out' already holds a run (tool.csv); use --overwrite or another --out" "$WORK/gs_direct.out" ||
  fail "ground station refusal: $(tail -3 "$WORK/gs_direct.out")"
grep -q "waiting for" "$WORK/gs_direct.out" && fail "the ground station waited for peers before refusing the folder"

launch "$SHORT" --domain "$OTHER" --out "$out" --overwrite >"$WORK/fourth.out" 2>&1; status=$?
[ $status -eq 0 ] || fail "--overwrite launch exited $status: $(tail -5 "$WORK/fourth.out")"
[ "$(wc -l <"$out/tool.csv")" = 1001 ] || fail "--overwrite run left $(wc -l <"$out/tool.csv") lines in tool.csv, want 1001"
pass "folder in use refused, finished folder refused (launch.sh and ground station) without touching its logs, --overwrite honoured"
