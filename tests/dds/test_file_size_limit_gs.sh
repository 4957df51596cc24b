#!/usr/bin/env bash
# A distributed lockstep run under a file-size limit (ulimit -f, every participant), as test_full_disk_gs.sh with a
# full disk: the ground station's write beyond the limit fails (EFBIG; SIGXFSZ is ignored, which used to kill it
# silently, exit 153, no summary.json), it stops the run naming the file and the OS error, the others stop, every
# CSV line left is complete, and summary.json, small enough to be written, says the run failed and why.
source "$(dirname "$0")/lib.sh"
mkdir -p "$WORK/logs"
out="$WORK/run"
# 8 MiB per file (1024-byte blocks): run.mcap reaches it, the logs and summary.json do not, nor Fast DDS's 4 MiB
# shared-memory segments (files in /dev/shm, under the same limit).
ulimit -f 8192
spawn cable $(node_cmd tandem-cable-sim --scenario "$PAPER"); cable=$LAST_PID
spawn base $(node_cmd tandem-base-uav --scenario "$PAPER"); base=$LAST_PID
spawn tool $(node_cmd tandem-tool-uav --scenario "$PAPER"); tool=$LAST_PID
spawn gs $(node_cmd tandem-ground-station --scenario "$PAPER" --out "$out" --no-stdin --live-port 0); gs=$LAST_PID
wait_pid "$gs" 120; status=$?
cat "$WORK/gs.out"
[ $status -eq 1 ] || fail "the ground station exited $status under a file-size limit, want 1 (153: killed by SIGXFSZ)"
grep -Eq "cannot write '$out/((tool|base|cable)\.csv|run\.mcap)': File too large" "$WORK/gs.out" ||
  fail "the ground station did not name the file and 'File too large'"
grep -q "^RUN FAILED: cannot write" "$WORK/gs.out" || fail "no RUN FAILED line"
grep -q "run complete" "$WORK/gs.out" && fail "'run complete' printed for a failed run"
for p in "$cable" "$base" "$tool"; do
  wait_pid "$p" 30; s=$?
  [ $s -eq 1 ] || fail "a participant exited $s after the ground station stopped the run, want 1"
done
python3 "$SRC/tests/integration/check_csv_lines.py" "$out/tool.csv" "$out/base.csv" "$out/cable.csv" ||
  fail "a CSV file holds an incomplete line"
python3 - "$out/summary.json" <<'PY' || fail "summary.json does not say why the run failed"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["ok"] is False, s.get("ok")
assert "File too large" in s["error"], s["error"]
PY
pass "a file-size limit stops the distributed run, status 1, CSV lines complete, summary.json says why"
