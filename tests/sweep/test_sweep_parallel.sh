#!/usr/bin/env bash
# docs/DEPLOY.md's GNU parallel command line on localhost: three shards as parallel jobs, merged, equal to a
# single run. Skipped (77) when GNU parallel is not installed (deploy/bootstrap.sh installs it).
# Usage: test_sweep_parallel.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
. "$(dirname "$0")/lib.sh"
command -v parallel >/dev/null || { echo "SKIP: GNU parallel not installed (apt-get install parallel)"; exit 77; }
parallel --version 2>/dev/null | head -1 | grep -q "GNU parallel" || { echo "SKIP: 'parallel' is not GNU parallel"; exit 77; }
sweep=$(small_sweep)
"$SWEEP" "$sweep" --out "$WORK/single" --jobs 2 >"$WORK/single.out" 2>&1 || fail "single: $(cat "$WORK/single.out")"
N=3
parallel --will-cite --halt now,fail=1 -j 2 "$SWEEP" "$sweep" --out "$WORK/shards/{}" --shard {}/$N --jobs 1 ::: $(seq 1 $N) \
  >"$WORK/parallel.out" 2>&1 || fail "parallel: $(cat "$WORK/parallel.out")"
"$SWEEP" merge "$WORK"/shards/* --out "$WORK/merged" >"$WORK/merge.out" 2>&1 || fail "merge: $(cat "$WORK/merge.out")"
cmp "$WORK/single/results.csv" "$WORK/merged/results.csv" || fail "GNU parallel shards merged differ from the single run"
echo "PASS: $N shards under GNU parallel, merged, equal the single run"
