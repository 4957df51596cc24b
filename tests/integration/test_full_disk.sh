#!/usr/bin/env bash
# A run folder on a full disk (a 3 MB tmpfs): tandem-sim stops with the file (a CSV file or run.mcap) and the OS
# error named, exits 1, does not say the run completed, and every CSV line it left is complete. Needs root (mount);
# else skipped (77).
# Usage: test_full_disk.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
BIN=${1:?bin dir}; SRC=${2:?source dir}; WORK=${3:?work dir}
[ "$(id -u)" = 0 ] || { echo "SKIP: mounting a small tmpfs needs root"; exit 77; }
command -v unshare >/dev/null || { echo "FAIL: no unshare (util-linux)" >&2; exit 1; }
rm -rf "$WORK"; mkdir -p "$WORK/disk"
# A private mount namespace: the tmpfs disappears with this test, whatever happens to it.
exec unshare -m --propagation private bash -s "$BIN" "$SRC" "$WORK" <<'INNER'
set -u
BIN=$1; SRC=$2; WORK=$3
fail() { echo "FAIL: $*" >&2; exit 1; }
mount -t tmpfs -o size=3m tmpfs "$WORK/disk" || fail "cannot mount a 3 MB tmpfs on $WORK/disk"
out="$WORK/disk/run"
"$BIN/tandem-sim" "$SRC/deploy/scenarios/paper.yaml" --out "$out" >"$WORK/sim.out" 2>&1; status=$?
cat "$WORK/sim.out"
[ $status -eq 1 ] || fail "tandem-sim exited $status on a full disk, want 1"
grep -Eq "^tandem-sim: cannot write '$out/((tool|base|cable)\.csv|run\.mcap)': No space left on device$" "$WORK/sim.out" ||
  fail "the message does not name the file and 'No space left on device'"
grep -q "results in" "$WORK/sim.out" && fail "tandem-sim reported results although the run failed"
python3 "$SRC/tests/integration/check_csv_lines.py" "$out/tool.csv" "$out/base.csv" "$out/cable.csv" ||
  fail "a CSV file holds an incomplete line"
echo "PASS: full disk reported, CSV lines complete"
INNER
