#!/usr/bin/env bash
# A distributed run (deploy/launch.sh) whose run folder is on a full disk (a 3 MB tmpfs, private mount namespace):
# the ground station stops the run on the failed write, names the file and the OS error, the others stop, and
# launch.sh exits 1 without "run complete"; every CSV line left is complete. Needs root (mount); else skipped (77).
source "$(dirname "$0")/lib.sh"
[ "$(id -u)" = 0 ] || { echo "SKIP: mounting a small tmpfs needs root"; exit 77; }
command -v unshare >/dev/null || { echo "FAIL: no unshare (util-linux)" >&2; exit 1; }
mkdir -p "$WORK/disk"
unshare -m --propagation private bash -s "$BIN" "$SRC" "$DOMAIN" "$WORK" "$PAPER" <<'INNER'
set -u
BIN=$1; SRC=$2; DOMAIN=$3; WORK=$4; PAPER=$5
fail() { echo "FAIL: $*" >&2; exit 1; }
mount -t tmpfs -o size=3m tmpfs "$WORK/disk" || fail "cannot mount a 3 MB tmpfs on $WORK/disk"
out="$WORK/disk/run"
TANDEM_BIN_DIR="$BIN" timeout 120 "$SRC/deploy/launch.sh" "$PAPER" --domain "$DOMAIN" "${TOLERANT[@]}" --out "$out" \
  </dev/null >"$WORK/launch.out" 2>&1; status=$?
cat "$WORK/launch.out"
[ $status -eq 1 ] || fail "launch.sh exited $status on a full disk, want 1"
grep -Eq "cannot write '$out/((tool|base|cable)\.csv|run\.mcap)': No space left on device" "$WORK/launch.out" ||
  fail "the ground station did not name the file and 'No space left on device'"
grep -q "^RUN FAILED: cannot write" "$WORK/launch.out" || fail "no RUN FAILED line"
grep -q "run complete" "$WORK/launch.out" && fail "'run complete' printed for a failed run"
python3 "$SRC/tests/integration/check_csv_lines.py" "$out/tool.csv" "$out/base.csv" "$out/cable.csv" ||
  fail "a CSV file holds an incomplete line"
# summary.json is written whole or not at all.
if [ -e "$out/summary.json" ]; then
  python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); assert s["ok"] is False, s["ok"]' "$out/summary.json" ||
    fail "summary.json is not a complete summary of a failed run"
fi
echo "PASS: failed write stops the distributed run, status 1, CSV lines complete"
INNER
