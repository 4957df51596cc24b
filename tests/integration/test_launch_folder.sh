#!/usr/bin/env bash
# deploy/launch.sh and its run folder, with stand-in participants (no DDS): the default folder is new for each
# launch, even two in the same second; a folder holding a run is refused before any participant starts and its
# logs stay as they were; two launches on one folder cannot both start; --overwrite reaches the ground station.
# Usage: test_launch_folder.sh SOURCE_DIR WORK_DIR
set -u
SRC=${1:?source dir}; WORK=${2:?work dir}
fail() { echo "FAIL: $*" >&2; exit 1; }
rm -rf "$WORK"; mkdir -p "$WORK/bin" "$WORK/fakepath" "$WORK/cwd"
launch="$SRC/deploy/launch.sh"
scenario="$SRC/deploy/scenarios/paper.yaml"

# Stand-ins: each notes its start in started.txt. The ground station writes tool.csv into its --out, and, when
# GS_HOLD names a file, waits (bounded) for that file before it exits: a launch in progress. Asked to check the
# configuration first (--check-config), it names the dimension of the scenario (tests/dds/test_launch_config.sh
# checks launch.sh with the real check).
for n in tandem-base-uav tandem-tool-uav tandem-cable-sim; do
  printf '#!/usr/bin/env bash\necho "%s $*" >>"%s/started.txt"\n' "$n" "$WORK" >"$WORK/bin/$n"
done
cat >"$WORK/bin/tandem-ground-station" <<GS
#!/usr/bin/env bash
case " \$* " in *" --check-config "*)
  case " \$* " in *paper3d.yaml*) echo "dimension: 3" ;; *) echo "dimension: 2" ;; esac; exit 0 ;;
esac
echo "tandem-ground-station \$*" >>"$WORK/started.txt"
out=""; while [ \$# -gt 0 ]; do [ "\$1" = --out ] && out=\$2; shift; done
echo "step" >"\$out/tool.csv"
echo "recording into \$out"
if [ -n "\${GS_HOLD:-}" ]; then
  end=\$((SECONDS + 30))
  while [ ! -e "\$GS_HOLD" ] && [ \$SECONDS -lt \$end ]; do sleep 0.05; done  # poll period of the file check
fi
exit 0
GS
chmod +x "$WORK/bin/"*
# Every launch in this test sees the same second: the default folder must still differ.
printf '#!/bin/sh\necho 20260101-000000\n' >"$WORK/fakepath/date"; chmod +x "$WORK/fakepath/date"
run_launch() { (cd "$WORK/cwd" && PATH="$WORK/fakepath:$PATH" TANDEM_BIN_DIR="$WORK/bin" "$launch" "$scenario" --no-pin "$@" </dev/null); }

# --- default folders: two launches "in the same second" get two folders
run_launch >"$WORK/d1.out" 2>&1 || fail "first default launch failed: $(cat "$WORK/d1.out")"
run_launch >"$WORK/d2.out" 2>&1 || fail "second default launch failed (same default folder?): $(cat "$WORK/d2.out")"
d1=$(sed -n 's/^recording into //p' "$WORK/d1.out"); d2=$(sed -n 's/^recording into //p' "$WORK/d2.out")
[ -n "$d1" ] && [ -n "$d2" ] || fail "no folder reported: $(cat "$WORK/d1.out" "$WORK/d2.out")"
[ "$d1" != "$d2" ] || fail "two launches in the same second share the folder $d1"
case "$d1" in runs/20260101-000000-*) ;; *) fail "default folder '$d1' is not runs/<date>-<time>-<suffix>" ;; esac

# --- a folder that holds a run: refused (2) before any participant starts; its logs are untouched
out="$WORK/run"
run_launch --out "$out" >"$WORK/a.out" 2>&1 || fail "launch into a new folder failed: $(cat "$WORK/a.out")"
logs_before=$(cat "$out/logs/"* | md5sum)
: >"$WORK/started.txt"
run_launch --out "$out" >"$WORK/b.out" 2>&1; status=$?
[ $status -eq 2 ] || fail "second launch into '$out' exited $status, want 2: $(cat "$WORK/b.out")"
grep -q "launch.sh: run folder '$out' already holds a run (tool.csv); use --overwrite or another --out" "$WORK/b.out" ||
  fail "refusal does not name the folder and the file: $(cat "$WORK/b.out")"
[ -s "$WORK/started.txt" ] && fail "participants started although the folder was refused: $(cat "$WORK/started.txt")"
[ "$(cat "$out/logs/"* | md5sum)" = "$logs_before" ] || fail "the first run's logs were changed"

# --- --overwrite: accepted, and passed on to the ground station
run_launch --out "$out" --overwrite >"$WORK/c.out" 2>&1 || fail "--overwrite launch failed: $(cat "$WORK/c.out")"
grep -q "^tandem-ground-station .*--overwrite" "$WORK/started.txt" || fail "--overwrite not passed to the ground station"

# --- two launches on one folder: the second is refused while the first runs
out2="$WORK/run2"
GS_HOLD="$WORK/release" run_launch --out "$out2" >"$WORK/e1.out" 2>&1 &
first=$!
end=$((SECONDS + 30))
until grep -q "^recording into" "$WORK/e1.out" 2>/dev/null || [ $SECONDS -ge $end ]; do sleep 0.05; done  # poll period
grep -q "^recording into" "$WORK/e1.out" || { touch "$WORK/release"; fail "first launch did not start"; }
rm -f "$out2/tool.csv"  # so that only the lock can refuse the second launch
run_launch --out "$out2" --overwrite >"$WORK/e2.out" 2>&1; status=$?
touch "$WORK/release"
wait $first || fail "first launch failed: $(cat "$WORK/e1.out")"
[ $status -eq 2 ] || fail "a second launch on a folder in use exited $status, want 2: $(cat "$WORK/e2.out")"
grep -q "launch.sh: run folder '$out2' is in use by another run; use another --out" "$WORK/e2.out" ||
  fail "refusal does not say the folder is in use: $(cat "$WORK/e2.out")"

# --- the live server's port: 8765 by default in either dimension, the given one if given
: >"$WORK/started.txt"
run_launch --out "$WORK/run3" >"$WORK/f1.out" 2>&1 || fail "planar launch failed: $(cat "$WORK/f1.out")"
grep -q "^tandem-ground-station .*--live-port 8765" "$WORK/started.txt" || fail "planar: no --live-port 8765"
: >"$WORK/started.txt"
(cd "$WORK/cwd" && PATH="$WORK/fakepath:$PATH" TANDEM_BIN_DIR="$WORK/bin" "$launch" "$SRC/deploy/scenarios/paper3d.yaml" \
  --no-pin --out "$WORK/run4" </dev/null) >"$WORK/f2.out" 2>&1 || fail "3-D launch failed: $(cat "$WORK/f2.out")"
grep -q "^tandem-ground-station .*--live-port 8765" "$WORK/started.txt" || fail "3-D: no --live-port 8765 by default"
: >"$WORK/started.txt"
(cd "$WORK/cwd" && PATH="$WORK/fakepath:$PATH" TANDEM_BIN_DIR="$WORK/bin" "$launch" "$SRC/deploy/scenarios/paper3d.yaml" \
  --no-pin --out "$WORK/run5" --live-port 9000 </dev/null) >"$WORK/f3.out" 2>&1 || fail "3-D launch failed: $(cat "$WORK/f3.out")"
grep -q "^tandem-ground-station .*--live-port 9000" "$WORK/started.txt" || fail "3-D: the given --live-port not passed"
echo "PASS: default folders unique; used folder refused before start; --overwrite passed; concurrent launch refused; live port defaults"
