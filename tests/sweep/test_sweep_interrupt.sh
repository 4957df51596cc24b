#!/usr/bin/env bash
# SIGINT (Ctrl-C) mid-sweep: the sweep stops (exit 130), results.csv holds only finished runs, each row as the
# uninterrupted sweep writes it, in run order; --resume completes it to the same bytes.
# Usage: test_sweep_interrupt.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
. "$(dirname "$0")/lib.sh"
# 300 paper runs of 10 s: seconds of work, so the signal lands mid-sweep. A sanitized build
# (TANDEM_TEST_TIME_FACTOR, tests/sanitizers/run.sh) is that many times slower and gets that many times fewer runs.
runs=$((300 / ${TANDEM_TEST_TIME_FACTOR:-1}))
cat >"$WORK/long.yaml" <<YAML
scenario: $SRC/deploy/scenarios/paper.yaml
monte_carlo:
  runs: $runs
  seed: 5
  vary:
    tool.mass_kg: {uniform: [1.4, 1.6]}
YAML
"$SWEEP" "$WORK/long.yaml" --out "$WORK/ref" --jobs 2 >"$WORK/ref.out" 2>&1 || fail "reference: $(cat "$WORK/ref.out")"

"$SWEEP" "$WORK/long.yaml" --out "$WORK/cut" --jobs 2 >"$WORK/cut.out" 2>&1 &
pid=$!
# Wait (bounded, 60 s) until 20 runs are on disk, then interrupt.
for _ in $(seq 1 3000); do
  [ -f "$WORK/cut/results.csv" ] && [ "$(wc -l <"$WORK/cut/results.csv")" -ge 21 ] && break
  kill -0 $pid 2>/dev/null || break
  sleep 0.02
done
kill -INT $pid 2>/dev/null || fail "the sweep ended before it could be interrupted: $(cat "$WORK/cut.out")"
wait $pid; st=$?
[ $st -eq 130 ] || fail "interrupted sweep exited $st, want 130: $(cat "$WORK/cut.out")"
grep -q "interrupted: [0-9]* of $runs runs in .*; continue with --resume" "$WORK/cut.out" || fail "message: $(cat "$WORK/cut.out")"
rows=$(($(wc -l <"$WORK/cut/results.csv") - 1))
[ $rows -ge 20 ] && [ $rows -lt $runs ] || fail "$rows rows after the interrupt"
head -1 "$WORK/cut/results.csv" | cmp - <(head -1 "$WORK/ref/results.csv") || fail "header differs"
tail -n +2 "$WORK/cut/results.csv" | cut -d, -f1 | sort -n -c || fail "rows not in run order"
# Every row is complete and exactly the uninterrupted sweep's row for that run.
tail -n +2 "$WORK/cut/results.csv" | grep -vxF -f "$WORK/ref/results.csv" >"$WORK/stray" && fail "rows not in the reference: $(head -3 "$WORK/stray")"
python3 -c "import json,sys; j=json.load(open(sys.argv[1])); assert not j['complete'] and j['runs_recorded']==int(sys.argv[2]), j" \
  "$WORK/cut/sweep.json" $rows || fail "sweep.json of the interrupted sweep"

# A plain rerun is refused: the folder holds a sweep.
"$SWEEP" "$WORK/long.yaml" --out "$WORK/cut" >"$WORK/again.out" 2>&1; st=$?
[ $st -eq 2 ] && grep -q "already holds a sweep (results.csv); use --resume" "$WORK/again.out" || fail "rerun ($st): $(cat "$WORK/again.out")"
# --resume of another sweep is refused.
sed 's/seed: 5/seed: 6/' "$WORK/long.yaml" >"$WORK/other.yaml"
"$SWEEP" "$WORK/other.yaml" --out "$WORK/cut" --resume >"$WORK/other.out" 2>&1; st=$?
[ $st -eq 2 ] && grep -q "holds another sweep" "$WORK/other.out" || fail "resume of another sweep ($st): $(cat "$WORK/other.out")"
"$SWEEP" "$WORK/long.yaml" --out "$WORK/cut" --resume --jobs 1 >"$WORK/resume.out" 2>&1 || fail "resume: $(cat "$WORK/resume.out")"
cmp "$WORK/ref/results.csv" "$WORK/cut/results.csv" || fail "resumed results.csv differs from the uninterrupted one"
echo "PASS: interrupted after $rows of $runs runs; a valid results.csv; --resume completes it to the same bytes"
