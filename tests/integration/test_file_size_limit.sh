#!/usr/bin/env bash
# A file-size limit (ulimit -f) on tandem-sim's run folder, as test_full_disk.sh with a full disk: the write beyond the
# limit fails (EFBIG; SIGXFSZ is ignored, which used to kill tandem-sim silently, exit 153), tandem-sim stops with the
# file and the OS error named, exits 1, does not say the run completed, every CSV line it left is complete, and
# summary.json, small enough to be written, says the run failed and why.
# Usage: test_file_size_limit.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
BIN=${1:?bin dir}; SRC=${2:?source dir}; WORK=${3:?work dir}
fail() { echo "FAIL: $*" >&2; exit 1; }
rm -rf "$WORK"; mkdir -p "$WORK"
out="$WORK/run"
# 1 MiB per file (ulimit -f counts 1024-byte blocks): run.mcap reaches it first, summary.json (3 KB) fits.
(ulimit -f 1024 && exec "$BIN/tandem-sim" "$SRC/deploy/scenarios/paper.yaml" --out "$out") >"$WORK/sim.out" 2>&1; status=$?
cat "$WORK/sim.out"
[ $status -eq 1 ] || fail "tandem-sim exited $status under a file-size limit, want 1 (153: killed by SIGXFSZ)"
grep -Eq "^tandem-sim: cannot write '$out/((tool|base|cable)\.csv|run\.mcap)': File too large$" "$WORK/sim.out" ||
  fail "the message does not name the file and 'File too large'"
grep -q "results in" "$WORK/sim.out" && fail "tandem-sim reported results although the run failed"
python3 "$SRC/tests/integration/check_csv_lines.py" "$out/tool.csv" "$out/base.csv" "$out/cable.csv" ||
  fail "a CSV file holds an incomplete line"
python3 - "$out/summary.json" <<'PY' || fail "summary.json does not say why the run failed"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["ok"] is False, s.get("ok")
assert "File too large" in s["error"] and "cannot write" in s["error"], s["error"]
PY
echo "PASS: file-size limit reported, CSV lines complete, summary.json says why"
