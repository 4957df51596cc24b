#!/usr/bin/env bash
# The same sweep gives a byte-identical results.csv with --jobs 1 and --jobs 2, and split into shards and merged;
# its rows are complete and its diverged runs carry no metrics.
# Usage: test_sweep_determinism.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
. "$(dirname "$0")/lib.sh"
sweep=$(small_sweep)
"$SWEEP" "$sweep" --out "$WORK/j1" --jobs 1 >"$WORK/j1.out" 2>&1 || fail "--jobs 1: $(cat "$WORK/j1.out")"
"$SWEEP" "$sweep" --out "$WORK/j2" --jobs 2 >"$WORK/j2.out" 2>&1 || fail "--jobs 2: $(cat "$WORK/j2.out")"
cmp "$WORK/j1/results.csv" "$WORK/j2/results.csv" || fail "--jobs 1 and --jobs 2 differ"
[ "$(wc -l <"$WORK/j1/results.csv")" = 19 ] || fail "want 18 rows: $(wc -l <"$WORK/j1/results.csv") lines"
# Run ids 0..17 in order, and the unstable epsilon (1.2 ms at 1 kHz) diverged with EHGO, with a step and no metrics.
[ "$(tail -n +2 "$WORK/j1/results.csv" | cut -d, -f1 | tr '\n' ' ')" = "$(seq -s ' ' 0 17) " ] || fail "rows not in run order"
div=$(awk -F, 'NR > 1 && $2 == "0.0012" && $3 == "ehgo"' "$WORK/j1/results.csv")
[ "$(echo "$div" | grep -c ',diverged,[0-9][0-9]*,[0-9][0-9]*,,,,,,,,')" = 3 ] || fail "epsilon 1.2 ms, EHGO: not 3 diverged rows without metrics: $div"
[ "$(awk -F, 'NR > 1 && $3 == "sf" && $6 == "ok"' "$WORK/j1/results.csv" | wc -l)" = 9 ] || fail "SF runs not all ok"
python3 -c "import json,sys; j=json.load(open(sys.argv[1])); assert j['complete'] and j['runs_recorded']==18 and j['seed']==11, j" \
  "$WORK/j1/sweep.json" || fail "sweep.json"

# Progress: plain lines when stderr is not a terminal, ending with every run and the failures counted ...
grep -q "^tandem-sweep: 18/18 runs, [0-9.]* runs/s, ETA -, 3 failed$" "$WORK/j2.out" || fail "progress lines: $(cat "$WORK/j2.out")"
grep -v "^tandem-sweep: [0-9]*/18 runs, [0-9.]* runs/s, ETA .*, [0-9]* failed$" "$WORK/j2.out" | grep -v "^sweep \|^results in " &&
  fail "unexpected lines on the console"
# ... and a bar redrawn in place on a terminal (script(1) gives the sweep a pseudo-terminal).
if command -v script >/dev/null; then
  script -qec "'$SWEEP' '$sweep' --out '$WORK/tty' --jobs 2" /dev/null >"$WORK/tty.out" 2>&1 || fail "on a terminal: $(cat "$WORK/tty.out")"
  grep -aq $'\r.*\[##############################\] 18/18 runs, .* 3 failed' "$WORK/tty.out" || fail "no progress bar: $(cat -v "$WORK/tty.out")"
  cmp "$WORK/j1/results.csv" "$WORK/tty/results.csv" || fail "on a terminal: results.csv differs"
fi

for i in 1 2; do
  "$SWEEP" "$sweep" --out "$WORK/shard$i" --shard $i/2 >"$WORK/s$i.out" 2>&1 || fail "--shard $i/2: $(cat "$WORK/s$i.out")"
done
[ "$(wc -l <"$WORK/shard1/results.csv")" = 10 ] && [ "$(wc -l <"$WORK/shard2/results.csv")" = 10 ] || fail "shards not 9 + 9 rows"
# A merge with a shard missing is refused, naming the missing runs; nothing is written.
"$SWEEP" merge "$WORK/shard1" --out "$WORK/half" >"$WORK/half.out" 2>&1; st=$?
[ $st -eq 2 ] && grep -q "9 of 18 runs missing (runs 1, 3, 5, 7, 9, ...)" "$WORK/half.out" || fail "half merge ($st): $(cat "$WORK/half.out")"
[ -e "$WORK/half/results.csv" ] && fail "a refused merge wrote results.csv"
"$SWEEP" merge "$WORK/shard2" "$WORK/shard1" --out "$WORK/merged" >"$WORK/m.out" 2>&1 || fail "merge: $(cat "$WORK/m.out")"
cmp "$WORK/j1/results.csv" "$WORK/merged/results.csv" || fail "shards merged differ from the single run"
# Shards of another sweep do not merge.
sed 's/seed: 11/seed: 12/' "$sweep" >"$WORK/other.yaml"
"$SWEEP" "$WORK/other.yaml" --out "$WORK/other" --shard 2/2 >/dev/null 2>&1 || fail "other sweep"
"$SWEEP" merge "$WORK/shard1" "$WORK/other" --out "$WORK/mixed" >"$WORK/mixed.out" 2>&1; st=$?
[ $st -eq 2 ] && grep -q "holds another sweep" "$WORK/mixed.out" || fail "mixed merge ($st): $(cat "$WORK/mixed.out")"
echo "PASS: --jobs 1 = --jobs 2 = shards merged, byte for byte; diverged rows carry a step and no metrics"
