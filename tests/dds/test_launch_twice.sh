#!/usr/bin/env bash
# Two whole deploy/launch.sh on one domain (args: BIN SRC DOMAIN WORK). The second one starts while the first's
# lockstep run goes on: it must exit non-zero naming the run in progress, and the first run's tool.csv, base.csv
# and cable.csv must equal tandem-sim's byte for byte (the second launch's participants left it alone).
source "$(dirname "$0")/lib.sh"
SCENARIO="$WORK/paper.yaml"
# Long enough that the first run is still going when the second launch has been refused, however fast the host.
scenario_with_duration 120.0 "$SCENARIO"
"$BIN/tandem-sim" "$SCENARIO" --out "$WORK/ref" >"$WORK/sim.out" 2>&1 || fail "tandem-sim failed: $(tail -3 "$WORK/sim.out")"
export TANDEM_BIN_DIR="$BIN"
spawn launch1 "$SRC/deploy/launch.sh" "$SCENARIO" --domain "$DOMAIN" --out "$WORK/run1" --join-timeout-s 20 "${TOLERANT[@]}"
l1=$LAST_PID
wait_for_line "$WORK/run1/logs/tandem-tool-uav.log" "run [0-9-]+ started" 30 || fail "the first launch's run did not start: $(tail -3 "$WORK/launch1.out")"
run_id=$(grep -oE "run [0-9-]+ started" "$WORK/run1/logs/tandem-tool-uav.log" | head -1 | cut -d' ' -f2)

"$SRC/deploy/launch.sh" "$SCENARIO" --domain "$DOMAIN" --out "$WORK/run2" --join-timeout-s 10 "${TOLERANT[@]}" </dev/null >"$WORK/launch2.out" 2>&1 &
l2=$!
wait_pid "$l2" 40; s2=$?
kill -0 "$l1" 2>/dev/null || fail "the first launch ended while the second was there (stopped by it, or too short): $(tail -2 "$WORK/launch1.out")"
! grep -q "done: " "$WORK/run1/logs/tandem-tool-uav.log" || fail "the first run was over before the second launch was done"
[ "$s2" != 0 ] && [ "$s2" != 124 ] || fail "second launch.sh exited $s2 (want a refusal, in time): $(tail -5 "$WORK/launch2.out")"
grep -q "run $run_id" "$WORK/launch2.out" || fail "second launch.sh did not name run $run_id in progress: $(tail -5 "$WORK/launch2.out")"
! grep -q "timed out" "$WORK/launch2.out" || fail "second launch timed out instead of seeing the run: $(tail -5 "$WORK/launch2.out")"

wait_pid "$l1" 150; s1=$?
[ "$s1" = 0 ] || fail "first launch.sh exited $s1: $(tail -5 "$WORK/launch1.out")"
for f in tool.csv base.csv cable.csv; do
  cmp "$WORK/ref/$f" "$WORK/run1/$f" || fail "$f of the first launch differs from tandem-sim's ($(wc -l <"$WORK/run1/$f") lines, want $(wc -l <"$WORK/ref/$f"))"
done
pass "second launch exited $s2 naming run $run_id; the first launch's rows equal tandem-sim's"
