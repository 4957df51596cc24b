#!/usr/bin/env bash
# What --overwrite removes: only what a sweep wrote (the files sweep.json lists, the run folders of its shard
# with the files a run writes), never a folder that holds no sweep, never a file a user put beside them. And a
# merge onto a folder that holds a sweep does not advise --resume, which merge does not take.
# Usage: test_sweep_folders.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
. "$(dirname "$0")/lib.sh"
short_paper 1 >/dev/null
cat >"$WORK/one.yaml" <<'YAML'
scenario: paper_1.yaml
grid: {tool.mass_kg: [1.4, 1.6]}
controllers: [sf]
YAML
mine() {  # mine DIR: files a user put there
  mkdir -p "$1/runs/mine" "$1/runs/0" "$1/runs/7"
  echo notes >"$1/notes.txt"; echo fig >"$1/heatmap.png"; echo mine >"$1/runs/mine/a.txt"
  echo mine >"$1/runs/0/my.txt"; echo mine >"$1/runs/7/tool.csv"
}
survived() {  # survived DIR WHAT: the user's files are all there
  for f in notes.txt heatmap.png runs/mine/a.txt runs/0/my.txt runs/7/tool.csv; do
    [ -f "$1/$f" ] || fail "$2 deleted $1/$f"
  done
}

# 1. A folder that holds no sweep: --overwrite refuses it, naming it, and deletes nothing.
mkdir -p "$WORK/plain"; mine "$WORK/plain"
"$SWEEP" "$WORK/one.yaml" --out "$WORK/plain" --overwrite >"$WORK/plain.txt" 2>&1; st=$?
[ $st -eq 2 ] || fail "--overwrite of a folder without a sweep: exit $st, want 2: $(cat "$WORK/plain.txt")"
grep -qF "tandem-sweep: --overwrite: '$WORK/plain' holds no sweep (no sweep.json)" "$WORK/plain.txt" ||
  fail "message: $(cat "$WORK/plain.txt")"
survived "$WORK/plain" "--overwrite of a folder without a sweep"
[ -e "$WORK/plain/results.csv" ] && fail "the refused sweep wrote results.csv"
# A folder with results.csv but no sweep.json is not a sweep's either.
mkdir -p "$WORK/orphan"; echo "run,x" >"$WORK/orphan/results.csv"
"$SWEEP" "$WORK/one.yaml" --out "$WORK/orphan" --overwrite >"$WORK/orphan.txt" 2>&1; st=$?
[ $st -eq 2 ] && grep -qF "'$WORK/orphan' holds no sweep (no sweep.json)" "$WORK/orphan.txt" ||
  fail "results.csv without sweep.json ($st): $(cat "$WORK/orphan.txt")"
[ "$(cat "$WORK/orphan/results.csv")" = "run,x" ] || fail "--overwrite replaced an orphan results.csv"
# A new folder, and an empty one: --overwrite has nothing to replace and the sweep runs.
"$SWEEP" "$WORK/one.yaml" --out "$WORK/new" --overwrite --jobs 1 >"$WORK/new.txt" 2>&1 || fail "new folder: $(cat "$WORK/new.txt")"
mkdir -p "$WORK/empty"
"$SWEEP" "$WORK/one.yaml" --out "$WORK/empty" --overwrite --jobs 1 >"$WORK/empty.txt" 2>&1 || fail "empty folder: $(cat "$WORK/empty.txt")"

# 2. A sweep's folder, with the user's files among the sweep's: --overwrite removes the sweep's only.
"$SWEEP" "$WORK/one.yaml" --out "$WORK/kept" --keep-runs --jobs 1 >"$WORK/kept.txt" 2>&1 || fail "keep-runs: $(cat "$WORK/kept.txt")"
[ -f "$WORK/kept/runs/1/tool.csv" ] || fail "--keep-runs wrote no runs/1/tool.csv"
mine "$WORK/kept"
cat >"$WORK/other.yaml" <<'YAML'
scenario: paper_1.yaml
grid: {tool.mass_kg: [1.4, 1.5, 1.6]}
controllers: [sf]
YAML
"$SWEEP" "$WORK/other.yaml" --out "$WORK/kept" --overwrite --jobs 1 >"$WORK/over.txt" 2>&1 || fail "overwrite: $(cat "$WORK/over.txt")"
survived "$WORK/kept" "--overwrite of a sweep"
[ -e "$WORK/kept/runs/1" ] && fail "--overwrite left the old sweep's run folder runs/1"
[ -e "$WORK/kept/runs/0/tool.csv" ] && fail "--overwrite left the old sweep's runs/0/tool.csv"
[ "$(wc -l <"$WORK/kept/results.csv")" -eq 4 ] || fail "results.csv of the new sweep: $(cat "$WORK/kept/results.csv")"
[ -f "$WORK/kept/metrics.png" ] || fail "the new sweep drew no metrics.png: $(cat "$WORK/over.txt")"
# The figures the old sweep drew and the new one does not are its files too: a 1-axis sweep over a 2-axis one.
cat >"$WORK/two.yaml" <<'YAML'
scenario: paper_1.yaml
grid: {tool.mass_kg: [1.4, 1.6], tool.ehgo.epsilon_s: [0.01, 0.02]}
controllers: [sf]
YAML
"$SWEEP" "$WORK/two.yaml" --out "$WORK/figs" --jobs 1 >"$WORK/figs.txt" 2>&1 || fail "two axes: $(cat "$WORK/figs.txt")"
[ -f "$WORK/figs/heatmap.png" ] || fail "two axes drew no heatmap.png: $(cat "$WORK/figs.txt")"
"$SWEEP" "$WORK/one.yaml" --out "$WORK/figs" --overwrite --jobs 1 >"$WORK/figs.txt" 2>&1 || fail "overwrite: $(cat "$WORK/figs.txt")"
[ -e "$WORK/figs/heatmap.png" ] && fail "--overwrite left the old sweep's heatmap.png"
[ -f "$WORK/figs/metrics.png" ] || fail "no metrics.png"

# 3. merge --overwrite: the same rules; merge onto a sweep without --overwrite advises what merge takes.
"$SWEEP" "$WORK/one.yaml" --out "$WORK/s1" --shard 1/2 --jobs 1 >/dev/null 2>&1 || fail "shard 1"
"$SWEEP" "$WORK/one.yaml" --out "$WORK/s2" --shard 2/2 --jobs 1 >/dev/null 2>&1 || fail "shard 2"
mkdir -p "$WORK/mplain"; mine "$WORK/mplain"
"$SWEEP" merge "$WORK/s1" "$WORK/s2" --out "$WORK/mplain" --overwrite >"$WORK/mplain.txt" 2>&1; st=$?
[ $st -eq 2 ] && grep -qF "tandem-sweep merge: --overwrite: '$WORK/mplain' holds no sweep (no sweep.json)" "$WORK/mplain.txt" ||
  fail "merge --overwrite of a folder without a sweep ($st): $(cat "$WORK/mplain.txt")"
survived "$WORK/mplain" "merge --overwrite of a folder without a sweep"
"$SWEEP" merge "$WORK/s1" "$WORK/s2" --out "$WORK/kept" >"$WORK/mkept.txt" 2>&1; st=$?
[ $st -eq 2 ] || fail "merge onto a sweep: exit $st: $(cat "$WORK/mkept.txt")"
grep -q -- "--resume" "$WORK/mkept.txt" && fail "merge advises --resume, which it refuses: $(cat "$WORK/mkept.txt")"
grep -qF "already holds a sweep (results.csv); use --overwrite or another --out" "$WORK/mkept.txt" ||
  fail "merge onto a sweep: $(cat "$WORK/mkept.txt")"
"$SWEEP" merge "$WORK/s1" "$WORK/s2" --out "$WORK/kept" --overwrite >"$WORK/mkept.txt" 2>&1 || fail "merge --overwrite: $(cat "$WORK/mkept.txt")"
survived "$WORK/kept" "merge --overwrite of a sweep"
cmp "$WORK/kept/results.csv" "$WORK/new/results.csv" || fail "merged results.csv differs from the single run"
echo "PASS: --overwrite removes only what a sweep wrote and refuses a folder without one; merge advises no --resume"
