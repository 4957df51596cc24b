#!/usr/bin/env bash
# (4) A real-time run of paper.yaml holds its tracking error bound (max error < 0.05 m; in lockstep it is
# 0.021 m) and reports deadline misses and sample ages; live commands on the command port are
# acknowledged: an unreachable waypoint refused with a reason, a disturbance accepted.
source "$(dirname "$0")/lib.sh"
PORT=$((47000 + DOMAIN))
spawn launch env TANDEM_BIN_DIR="$BIN" "$SRC/deploy/launch.sh" "$PAPER" --mode realtime --domain "$DOMAIN" \
  --out "$WORK/run" --command-port "$PORT"
launch=$LAST_PID
wait_for_line "$WORK/launch.out" "^running paper" 30 || fail "run did not start: $(tail "$WORK/launch.out")"
exec 3<>"/dev/tcp/127.0.0.1/$PORT" || fail "cannot connect to the command port $PORT"
printf 'waypoint 50 0 2\ndisturb x sin 0.1 1.0 0.0 0.0\nfly away\n' >&3
answers="$WORK/port.txt"
: >"$answers"
end=$((SECONDS + 20))
while [ $SECONDS -lt $end ]; do
  IFS= read -r -t 1 line <&3 && echo "$line" >>"$answers"
  grep -q "^ack 1:" "$answers" && grep -q "^ack 2:" "$answers" && break
done
exec 3>&-
grep -Eq "^ack 1: refused by tandem-tool-uav at step [0-9]+: .+" "$answers" || fail "no refusal on the port: $(cat "$answers")"
grep -q "^ack 2: accepted by tandem-base-uav" "$answers" || fail "disturbance not acknowledged: $(cat "$answers")"
grep -q "^error: fly: unknown command" "$answers" || fail "bad command not reported: $(cat "$answers")"
wait_pid "$launch" 60; status=$?
[ $status -eq 0 ] || fail "real-time run failed ($status): $(tail -20 "$WORK/launch.out")"
python3 - "$WORK/run/summary.json" <<'PY' || fail "summary.json check failed"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["mode"] == "realtime" and s["completed"], s["error"]
m = s["controllers"]["ehgo"]
assert m["max_error_m"] < 0.05, m
for name, p in s["participants"].items():
    assert p["reported"] and p["ticks"] == 10000, (name, p)
    print(f'{name}: deadline misses {p["deadline_misses"]}/{p["ticks"]}, max sample age {p["max_sample_age_s"]} s, mean {p["mean_sample_age_s"]:.6f} s')
print("max error", m["max_error_m"], "rms", m["rms_error_m"])
PY
pass "real-time run within its error bound; live commands acknowledged"
