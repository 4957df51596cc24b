#!/usr/bin/env bash
# No hang: the cable sim killed (SIGKILL) in the middle of a lockstep run is noticed within a bounded time;
# every other participant stops with an error naming it, non-zero exit status.
source "$(dirname "$0")/lib.sh"
mkdir -p "$WORK/logs"
spawn cable $(node_cmd tandem-cable-sim --scenario "$PAPER"); cable=$LAST_PID
spawn base $(node_cmd tandem-base-uav --scenario "$PAPER"); base=$LAST_PID
spawn tool $(node_cmd tandem-tool-uav --scenario "$PAPER"); tool=$LAST_PID
spawn gs $(node_cmd tandem-ground-station --scenario "$PAPER" --out "$WORK/run" --no-stdin); gs=$LAST_PID
wait_for_line "$WORK/gs.out" "^running paper" 30 || fail "run did not start"
# Kill once some steps are on disk (the recorder flushes every 1000 rows).
end=$((SECONDS + 30))
until [ "$(wc -l <"$WORK/run/tool.csv" 2>/dev/null || echo 0)" -gt 1000 ] || [ $SECONDS -ge $end ]; do sleep 0.01; done
kill -KILL "$cable"
killed_at=$SECONDS
for p in "$base" "$tool" "$gs"; do
  wait_pid "$p" 15; s=$?
  [ $s -ne 0 ] && [ $s -ne 124 ] || fail "a participant exited $s after the cable sim was killed (want an error, in time)"
done
elapsed=$((SECONDS - killed_at))
[ $elapsed -le 6 ] || fail "took ${elapsed}s to stop"
grep -q "RUN FAILED: .*tandem-cable-sim" "$WORK/gs.out" || fail "ground station does not name the cable sim: $(grep -E 'FAIL|error' "$WORK/gs.out")"
grep -q "tandem-cable-sim" "$WORK/base.out" && grep -q "tandem-cable-sim" "$WORK/tool.out" || fail "base/tool do not name the cable sim"
echo "ground station: $(grep -o 'RUN FAILED: [^(]*' "$WORK/gs.out")"
pass "lost cable sim noticed within ${elapsed}s; all stopped with errors"
