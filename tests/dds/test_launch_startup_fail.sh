#!/usr/bin/env bash
# A participant that fails at start-up (args: BIN SRC DOMAIN WORK): TANDEM_BIN_DIR is a folder whose
# tandem-tool-uav prints a line and exits 3 (the others are the real ones). launch.sh must report it at once,
# naming the participant, its status and its last line, stop the others and exit non-zero: the ground station
# must have been stopped while waiting, not have waited out its 30 s join timeout.
source "$(dirname "$0")/lib.sh"
mkdir -p "$WORK/bin"
BIN=$(cd "$BIN" && pwd)
for n in tandem-ground-station tandem-base-uav tandem-cable-sim; do ln -s "$BIN/$n" "$WORK/bin/$n"; done
cat >"$WORK/bin/tandem-tool-uav" <<'WRAP'
#!/bin/sh
echo "tandem-tool-uav: starting (test wrapper)"
echo "tandem-tool-uav: refusing to start: broken on purpose"
exit 3
WRAP
chmod +x "$WORK/bin/tandem-tool-uav"
TANDEM_BIN_DIR="$WORK/bin" timeout 100 "$SRC/deploy/launch.sh" "$PAPER" --domain "$DOMAIN" "${TOLERANT[@]}" --out "$WORK/run" \
  --join-timeout-s 30 </dev/null >"$WORK/launch.out" 2>&1
s=$?
[ "$s" != 124 ] || fail "launch.sh did not return within 100 s"
[ "$s" != 0 ] || fail "launch.sh exited 0 although tandem-tool-uav failed"
grep -q "tandem-tool-uav exited with status 3: tandem-tool-uav: refusing to start: broken on purpose" "$WORK/launch.out" ||
  fail "launch.sh did not name the participant, its status and its last line: $(tail -5 "$WORK/launch.out")"
gs_log="$WORK/run/logs/tandem-ground-station.log"
! grep -q "timed out" "$gs_log" "$WORK/launch.out" || fail "the ground station waited out its join timeout: $(grep "timed out" "$gs_log" "$WORK/launch.out")"
# Stopped while it waited: by launch.sh's SIGTERM (logged, or — when it came before the ground station had set
# up its logger and signal handling, on a loaded machine — by the signal itself: status 143), or by a peer's
# report of the same stop.
grep -Eq "interrupted while waiting for the participants|gave up: interrupted before the run started" "$gs_log" 2>/dev/null ||
  grep -q "ground station exited with status 143" "$WORK/launch.out" ||
  fail "the ground station was not stopped while waiting: $(tail -3 "$gs_log" 2>&1; tail -3 "$WORK/launch.out")"
# The same for the others: stopped as they waited (logged), or by the signal itself before they had set up logging
# and signal handling (a slow start-up: then they wrote nothing at all, and launch.sh did not have to kill them).
! grep -q "ignored SIGTERM" "$WORK/launch.out" || fail "a participant had to be killed: $(grep "ignored SIGTERM" "$WORK/launch.out")"
for n in tandem-base-uav tandem-cable-sim; do
  grep -Eq "interrupted|stopped the run before it started" "$WORK/run/logs/$n.log" 2>/dev/null ||
    { [ ! -e "$WORK/run/logs/$n.log" ] && [ ! -s "$WORK/run/logs/$n.out" ]; } ||
    fail "$n was not stopped: $(tail -2 "$WORK/run/logs/$n.log" 2>&1)"
done
pass "launch.sh exited $s at once: $(grep "tandem-tool-uav exited" "$WORK/launch.out")"
