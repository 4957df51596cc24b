#!/usr/bin/env bash
# Two deploy/launch.sh of one scenario on one domain that differ only in --controller (args: BIN SRC DOMAIN WORK):
# started together, then the second while the first's run goes on. Each launch either runs its own run cleanly
# (exit 0, and its tool.csv, base.csv and cable.csv equal tandem-sim's for its controller byte for byte: no row of
# the other run in them) or refuses with a message naming the other run or the mismatch; never a run with the
# other's rows, never a failure that names neither.
source "$(dirname "$0")/lib.sh"
SCENARIO="$WORK/paper.yaml"
scenario_with_duration 30.0 "$SCENARIO"
for c in ehgo sf; do
  "$BIN/tandem-sim" "$SCENARIO" --controller "$c" --out "$WORK/ref_$c" >"$WORK/sim_$c.out" 2>&1 ||
    fail "tandem-sim --controller $c failed: $(tail -3 "$WORK/sim_$c.out")"
done
export TANDEM_BIN_DIR="$BIN"
# What a refusal's errors must name: the run in progress whose role is held, a participant of another run seen
# instead of its own, or the mismatch.
NAMED="already holds this role in run|only one of another run seen|runs controller|other run parameters|is in progress"

# check_launch NAME CONTROLLER STATUS: the outcome of one launch (folder $WORK/NAME, output $WORK/NAME.out).
check_launch() {
  local name=$1 c=$2 s=$3 f
  if [ "$s" = 0 ]; then
    for f in tool.csv base.csv cable.csv; do
      cmp -s "$WORK/ref_$c/$f" "$WORK/$name/$f" ||
        fail "$name (--controller $c) exited 0 but its $f is not its own run's ($(wc -l <"$WORK/$name/$f") lines, tandem-sim's $(wc -l <"$WORK/ref_$c/$f"))"
    done
    echo "$name (--controller $c): ran its own run cleanly"
    return
  fi
  [ "$s" != 124 ] || fail "$name (--controller $c) did not end in time: $(tail -3 "$WORK/$name.out")"
  local said
  said=$(grep -hE '\[error\]|^launch\.sh: ' "$WORK/$name.out" "$WORK/$name"/logs/*.out 2>/dev/null)
  grep -qE "$NAMED" <<<"$said" ||
    fail "$name (--controller $c) failed ($s) without naming the other run or the mismatch: $(tail -5 "$WORK/$name.out")"
  [ ! -e "$WORK/$name/summary.json" ] || ! grep -q '"steps_recorded": [1-9]' "$WORK/$name/summary.json" ||
    fail "$name (--controller $c) refused but recorded steps: $(grep steps_recorded "$WORK/$name/summary.json")"
  echo "$name (--controller $c): refused ($s): $(grep -m1 -oE "($NAMED).{0,80}" <<<"$said")"
}
launch() {  # launch NAME CONTROLLER: in the background, sets LAST_PID
  spawn "$1" "$SRC/deploy/launch.sh" "$SCENARIO" --domain "$DOMAIN" --controller "$2" --out "$WORK/$1" \
    --join-timeout-s 20 "${TOLERANT[@]}" --live-port 0
}

# --- started together
launch together_ehgo ehgo; a=$LAST_PID
launch together_sf sf; b=$LAST_PID
wait_pid "$a" 150; sa=$?
wait_pid "$b" 150; sb=$?
check_launch together_ehgo ehgo "$sa"
check_launch together_sf sf "$sb"
[ "$sa" = 0 ] || [ "$sb" = 0 ] || echo "note: neither of the launches started together ran (each refused the other)"

# --- the second while the first's run goes on
launch first_ehgo ehgo; a=$LAST_PID
wait_for_line "$WORK/first_ehgo/logs/tandem-tool-uav.log" "run [0-9-]+ started" 30 ||
  fail "the first launch's run did not start: $(tail -3 "$WORK/first_ehgo.out")"
launch second_sf sf; b=$LAST_PID
wait_pid "$b" 150; sb=$?
wait_pid "$a" 150; sa=$?
check_launch first_ehgo ehgo "$sa"
check_launch second_sf sf "$sb"
[ "$sa" = 0 ] || fail "the first launch did not run its run although it was alone when it started: $(tail -5 "$WORK/first_ehgo.out")"
pass "two launches differing only in --controller: each ran its own run cleanly or refused naming the other"
