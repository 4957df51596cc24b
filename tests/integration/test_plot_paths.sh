#!/usr/bin/env bash
# The output path never reaches a shell, and gnuplot's script quotes it: an --out that would inject a command
# into `sh -c "gnuplot '<path>'"` creates no file, and a folder named with spaces and quotes gets its figure.
# Usage: test_plot_paths.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
BIN=${1:?bin dir}; SRC=${2:?source dir}; WORK=${3:?work dir}
fail() { echo "FAIL: $*" >&2; exit 1; }
command -v gnuplot >/dev/null || fail "gnuplot is not installed (deploy/bootstrap.sh installs gnuplot-nox)"
rm -rf "$WORK"; mkdir -p "$WORK"
scenario="$WORK/short.yaml"
sed 's/^duration_s: .*/duration_s: 1/' "$SRC/deploy/scenarios/paper.yaml" >"$scenario"
grep -qx "duration_s: 1" "$scenario" || fail "paper.yaml has no top-level duration_s line"

# The injection of the report, with the marker inside this test's folder.
pwned="$WORK/PWNED"
inject="$WORK/x'; touch $pwned; echo '"
"$BIN/tandem-sim" "$scenario" --out "$inject" >"$WORK/inject.out" 2>&1; status=$?
[ -e "$pwned" ] && fail "the output path ran a shell command ($pwned exists)"
[ $status -eq 0 ] || fail "tandem-sim exited $status: $(cat "$WORK/inject.out")"
[ -s "$inject/tracking.png" ] || fail "no tracking.png in the injection folder: $(cat "$WORK/inject.out")"
# A gnuplot command in the path: gnuplot's system() must not run either.
inject2="$WORK/y'; system('touch $pwned'); print '"
"$BIN/tandem-sim" "$scenario" --out "$inject2" >"$WORK/inject2.out" 2>&1; status=$?
[ -e "$pwned" ] && fail "the output path ran a gnuplot command ($pwned exists)"
[ $status -eq 0 ] && [ -s "$inject2/tracking.png" ] || fail "no figure for a path with a gnuplot command: $(cat "$WORK/inject2.out")"

odd="$WORK/run with spaces, \"double\" and 'single' quotes \`echo x\` \$HOME @x"
"$BIN/tandem-sim" "$scenario" --controller both --out "$odd" >"$WORK/odd.out" 2>&1 || fail "tandem-sim failed: $(cat "$WORK/odd.out")"
grep -q "no figure" "$WORK/odd.out" && fail "no figure: $(cat "$WORK/odd.out")"
[ -s "$odd/tracking.png" ] || fail "no tracking.png in '$odd'"
file "$odd/tracking.png" 2>/dev/null | grep -q PNG || head -c 8 "$odd/tracking.png" | grep -q PNG || fail "tracking.png is not a PNG"

# A line break cannot be quoted for gnuplot: the figure is refused with a reason, the run itself succeeds.
nl="$WORK/line
break"
"$BIN/tandem-sim" "$scenario" --out "$nl" >"$WORK/nl.out" 2>&1; status=$?
[ -e "$pwned" ] && fail "marker appeared"
[ $status -eq 0 ] || fail "tandem-sim exited $status for a path with a line break: $(cat "$WORK/nl.out")"
grep -q "holds a line break, which a gnuplot script cannot quote" "$WORK/nl.out" || fail "line break not reported: $(cat "$WORK/nl.out")"
[ -s "$nl/tool.csv" ] || fail "no tool.csv for the path with a line break"
echo "PASS: no injection through --out; quoted paths get their figure"
