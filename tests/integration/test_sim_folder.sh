#!/usr/bin/env bash
# tandem-sim's run folder: a folder holding a run is refused (exit 2, files unchanged) unless --overwrite; a
# folder another process is writing into is refused even with --overwrite; the default folder is new each time.
# --controller's run is the one its summary.json's parameters name. Its console report labels the window RMS with the scenario's metrics.window_s, and says n/a for a window without a
# step.
# Usage: test_sim_folder.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
BIN=${1:?bin dir}; SRC=${2:?source dir}; WORK=${3:?work dir}
fail() { echo "FAIL: $*" >&2; exit 1; }
rm -rf "$WORK"; mkdir -p "$WORK/cwd"
scenario="$WORK/short.yaml"
sed 's/^duration_s: .*/duration_s: 1/' "$SRC/deploy/scenarios/paper.yaml" >"$scenario"
grep -qx "duration_s: 1" "$scenario" || fail "paper.yaml has no top-level duration_s line"
sim() { "$BIN/tandem-sim" "$scenario" "$@"; }

out="$WORK/run"
sim --out "$out" >"$WORK/1.out" 2>&1 || fail "first run failed: $(cat "$WORK/1.out")"
before=$(cat "$out/tool.csv" "$out/summary.json" | md5sum)
# --controller overrides the scenario's (paper.yaml: ehgo): the summary's parameters name the controller that ran.
sim --controller sf --out "$WORK/sf" >"$WORK/sf.out" 2>&1 || fail "--controller sf run failed: $(cat "$WORK/sf.out")"
python3 -c 'import json, sys; c = json.load(open(sys.argv[1]))["parameters"]["tool"]["controller"]; sys.exit(c != "sf")' \
  "$WORK/sf/summary.json" || fail "summary.json of --controller sf names another controller: $(grep -o '"controller"[^,]*' "$WORK/sf/summary.json")"
# The console names the RMS window the scenario measures: the paper's 5-10 s, or the one metrics.window_s gives.
# This 1 s run ends before the paper's window: its RMS is n/a on the console and null in summary.json, not 0.
grep -Eq "^  [a-z]+ +rms [0-9.]+ m  max [0-9.]+ m  rms\(5-10 s\) n/a  final [0-9.]+ m$" "$WORK/1.out" ||
  fail "paper window label, or a number for a window without a step: $(cat "$WORK/1.out")"
python3 -c 'import json, sys; c = json.load(open(sys.argv[1]))["controllers"]["ehgo"]; sys.exit(not (c["rms_error_5_10_m"] is None and c["rms_error_m"] > 0))' \
  "$out/summary.json" || fail "summary.json: the empty window's RMS is not null: $(cat "$out/summary.json")"
sed 's/^  window_s: .*/  window_s: [0.25, 0.75]/' "$scenario" >"$WORK/window.yaml"
grep -q "^  window_s: \[0.25, 0.75\]" "$WORK/window.yaml" || fail "paper.yaml has no metrics.window_s line"
"$BIN/tandem-sim" "$WORK/window.yaml" --out "$WORK/window" >"$WORK/w.out" 2>&1 || fail "window run failed: $(cat "$WORK/w.out")"
grep -Eq "^  [a-z]+ +rms .*  rms\(0.25-0.75 s\) [0-9.]+ m  final " "$WORK/w.out" && ! grep -q "5-10" "$WORK/w.out" ||
  fail "window label: $(cat "$WORK/w.out")"
sim --out "$out" >"$WORK/2.out" 2>&1; status=$?
[ $status -eq 2 ] || fail "second run into '$out' exited $status, want 2: $(cat "$WORK/2.out")"
grep -qx "tandem-sim: run folder '$out' already holds a run (tool.csv); use --overwrite or another --out" "$WORK/2.out" ||
  fail "refusal message: $(cat "$WORK/2.out")"
[ "$(cat "$out/tool.csv" "$out/summary.json" | md5sum)" = "$before" ] || fail "the refused run changed the first run's files"
sim --out "$out" --overwrite >"$WORK/3.out" 2>&1 || fail "--overwrite run failed: $(cat "$WORK/3.out")"
[ "$(wc -l <"$out/tool.csv")" = 1001 ] || fail "--overwrite run left $(wc -l <"$out/tool.csv") lines in tool.csv, want 1001"

# --controller both writes into sf/ and ehgo/: such a folder holds a run too.
sim --controller both --out "$WORK/both" >"$WORK/4.out" 2>&1 || fail "--controller both failed: $(cat "$WORK/4.out")"
rm "$WORK/both/summary.json"
sim --controller both --out "$WORK/both" >"$WORK/5.out" 2>&1; status=$?
[ $status -eq 2 ] && grep -q "already holds a run (sf/tool.csv)" "$WORK/5.out" || fail "sf/ehgo folder not refused ($status): $(cat "$WORK/5.out")"

# Another process holds the folder's lock (a run in progress): refused, --overwrite or not.
mkdir -p "$WORK/busy"
flock -n "$WORK/busy/.tandem.lock" "$BIN/tandem-sim" "$scenario" --out "$WORK/busy" --overwrite >"$WORK/6.out" 2>&1; status=$?
[ $status -eq 2 ] || fail "a locked folder exited $status, want 2: $(cat "$WORK/6.out")"
grep -q "tandem-sim: run folder '$WORK/busy' is in use by another run" "$WORK/6.out" || fail "lock refusal: $(cat "$WORK/6.out")"
[ -e "$WORK/busy/tool.csv" ] && fail "tool.csv written into a folder in use"

# The default folder: a new one for each run, so that running again is never refused.
(cd "$WORK/cwd" && "$BIN/tandem-sim" "$scenario" >"$WORK/7.out" 2>&1) || fail "default folder run 1: $(cat "$WORK/7.out")"
(cd "$WORK/cwd" && "$BIN/tandem-sim" "$scenario" >"$WORK/8.out" 2>&1) || fail "default folder run 2: $(cat "$WORK/8.out")"
[ "$(find "$WORK/cwd/runs" -mindepth 1 -maxdepth 1 -type d -name 'sim-paper-*' | wc -l)" = 2 ] ||
  fail "two default runs did not get two folders: $(ls "$WORK/cwd/runs")"
echo "PASS: window labelled, used folder refused, --overwrite honoured, folder in use refused, default folders unique"
