#!/usr/bin/env bash
# A second ground station on a domain where a lockstep run is going (args: BIN SRC DOMAIN WORK). It must say that a
# run that is not its own is in progress and exit 2 without publishing anything into it (no RUN_STOP, no command);
# the first run must complete with every row, its tool.csv, base.csv and cable.csv equal to tandem-sim's.
# The scenario is the paper's lengthened to 60 s, so that the run is still going when the second station is done.
source "$(dirname "$0")/lib.sh"
SCENARIO="$WORK/paper.yaml"
scenario_with_duration 60.0 "$SCENARIO"
"$BIN/tandem-sim" "$SCENARIO" --out "$WORK/ref" >"$WORK/sim.out" 2>&1 || fail "tandem-sim failed: $(tail -3 "$WORK/sim.out")"

spawn cable $(node_cmd tandem-cable-sim --scenario "$SCENARIO")
spawn base $(node_cmd tandem-base-uav --scenario "$SCENARIO")
spawn tool $(node_cmd tandem-tool-uav --scenario "$SCENARIO")
spawn gs $(node_cmd tandem-ground-station --scenario "$SCENARIO" --out "$WORK/run" --no-stdin); gs=$LAST_PID
wait_for_line "$WORK/tool.out" "run [0-9-]+ started" 30 || fail "the first run did not start: $(tail -3 "$WORK/gs.out")"
run_id=$(grep -oE "run [0-9-]+ started" "$WORK/tool.out" | head -1 | cut -d' ' -f2)

# The second station: its own log folder (the first one's log files stay the first one's).
# The same run parameters as the first run's participants (TOLERANT's lease and peer timeout are part of the run
# hash): this ground station could have run this run, and must still leave it alone.
"$BIN/tandem-ground-station" --domain "$DOMAIN" --log-dir "$WORK/logs2" "${TOLERANT[@]}" --scenario "$SCENARIO" \
  --out "$WORK/run2" --no-stdin --join-timeout-s 10 >"$WORK/gs2.out" 2>&1 &
gs2=$!
wait_pid "$gs2" 20; s2=$?
# The check is only meaningful while the first run still goes on.
kill -0 "$gs" 2>/dev/null || fail "the first run ended while the second ground station was there (stopped by it, or too short): $(tail -2 "$WORK/gs.out")"
! grep -q "done: " "$WORK/tool.out" || fail "the first run was over before the second ground station was done"
[ "$s2" = 2 ] || fail "second ground station exited $s2 (want 2): $(tail -3 "$WORK/gs2.out")"
grep -Eq "is already stepping lockstep run $run_id|already holds this role in run $run_id" "$WORK/gs2.out" ||
  fail "second ground station did not name run $run_id in progress: $(tail -3 "$WORK/gs2.out")"
! grep -q "timed out" "$WORK/gs2.out" || fail "second ground station timed out instead of seeing the run: $(tail -3 "$WORK/gs2.out")"
[ ! -e "$WORK/run2/tool.csv" ] || fail "second ground station recorded into $WORK/run2"

wait_pid "$gs" 90; s=$?
[ "$s" = 0 ] || fail "first ground station exited $s after the second came and went: $(tail -5 "$WORK/gs.out")"
for f in tool.csv base.csv cable.csv; do
  cmp "$WORK/ref/$f" "$WORK/run/$f" || fail "$f of the first run differs from tandem-sim's ($(wc -l <"$WORK/run/$f") lines, want $(wc -l <"$WORK/ref/$f"))"
done
grep -q '"steps_recorded": 60000' "$WORK/run/summary.json" || fail "summary.json: not every step recorded: $(grep steps_recorded "$WORK/run/summary.json")"
pass "second ground station exited 2 naming run $run_id; the first run has every row, equal to tandem-sim's"
