#!/usr/bin/env bash
# (3) A waypoint beyond the cable's reach is refused with a reason; the run goes on to completion, and a
# reachable one sent with it is accepted. Also: a malformed command gets a clear error.
source "$(dirname "$0")/lib.sh"
cat >"$WORK/commands.txt" <<'CMDS'
waypoint 50 0 2
waypoint 6 1 1
waypoint 1 two 3
CMDS
TANDEM_BIN_DIR="$BIN" timeout 120 "$SRC/deploy/launch.sh" "$PAPER" --domain "$DOMAIN" "${TOLERANT[@]}" --out "$WORK/run" \
  --commands "$WORK/commands.txt" </dev/null >"$WORK/launch.out" 2>&1
status=$?
[ $status -eq 0 ] || fail "launch.sh exited $status (the run must go on): $(tail -20 "$WORK/launch.out")"
grep -Eq "ack 1: refused by tandem-tool-uav at step [0-9]+: .+" "$WORK/launch.out" ||
  fail "no refusal with a reason for command 1: $(grep -E 'ack|error' "$WORK/launch.out")"
grep -q "ack 2: accepted by tandem-tool-uav" "$WORK/launch.out" || fail "reachable waypoint not accepted"
grep -q "error: waypoint: Y = 'two' is not a finite number" "$WORK/launch.out" || fail "malformed command not reported"
grep -q "10000 of 10000 steps" "$WORK/launch.out" || fail "run did not complete"
echo "refusal: $(grep 'ack 1:' "$WORK/launch.out")"
pass "unreachable waypoint refused with a reason, run completed"
