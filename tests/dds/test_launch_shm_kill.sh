#!/usr/bin/env bash
# Shared memory after a SIGKILL (args: BIN SRC DOMAIN WORK; DOMAIN + 1 is this test's second domain). While a
# deploy/launch.sh lockstep run goes on, one of its participants (tandem-cable-sim) is SIGKILLed by someone else.
# After launch.sh returns, none of the /dev/shm files its participants held (segments, lock files, the domain's
# port files) may remain, and the files of an unrelated participant running on another domain (started by this
# test, still running) must all be there.
DETECTION_TIMING=1  # times failure detection: the default lease and peer timeout (lib.sh, TOLERANT)
source "$(dirname "$0")/lib.sh"
OTHER_DOMAIN=$((DOMAIN + 1))
SCENARIO="$WORK/paper.yaml"
scenario_with_duration 60.0 "$SCENARIO"
mkdir -p "$WORK/logs"

spawn other "$BIN/tandem-cable-sim" --scenario "$SCENARIO" --domain "$OTHER_DOMAIN" --join-timeout-s 100 --rt-priority 0
other=$LAST_PID
wait_for_line "$WORK/other.out" "DDS participant" 20 || fail "the unrelated participant did not start: $(tail -3 "$WORK/other.out")"
# Its segments exist once its transport is up: poll its own files, bounded.
end=$((SECONDS + 10))
until shm_files_of "$other" | grep -q '_el$' || [ $SECONDS -ge $end ]; do sleep 0.05; done
shm_files_of "$other" >"$WORK/other.files"
grep -q '_el$' "$WORK/other.files" || fail "the unrelated participant holds no shared-memory segment (transport not SHM?)"

export TANDEM_BIN_DIR="$BIN"
clear_stale_domain_files "$DOMAIN"
spawn launch "$SRC/deploy/launch.sh" "$SCENARIO" --domain "$DOMAIN" --out "$WORK/run"
launch=$LAST_PID
wait_for_line "$WORK/run/logs/tandem-tool-uav.log" "run [0-9-]+ started" 30 || fail "the run did not start: $(tail -3 "$WORK/launch.out")"
kids=$(pgrep -P "$launch")
victim=""
for p in $kids; do tr '\0' ' ' <"/proc/$p/cmdline" 2>/dev/null | grep -q "/tandem-cable-sim " && victim=$p; done
[ -n "$victim" ] || fail "no tandem-cable-sim among launch.sh's children ($kids)"
# Wait until the run's participants have discovered each other's ports (every step topic flows: rows on disk).
end=$((SECONDS + 30))
until [ "$(wc -l <"$WORK/run/tool.csv" 2>/dev/null || echo 0)" -gt 1000 ] || [ $SECONDS -ge $end ]; do sleep 0.02; done
shm_files_of $kids >"$WORK/run.files"
grep -q '_el$' "$WORK/run.files" || fail "the run's participants hold no shared-memory segment"
! grep -q "done: " "$WORK/run/logs/tandem-tool-uav.log" || fail "the run was over before the kill"
kill -KILL "$victim"
wait_pid "$launch" 60; s=$?
[ "$s" != 124 ] || fail "launch.sh did not return within 60 s of the kill"
[ "$s" != 0 ] || fail "launch.sh exited 0 although tandem-cable-sim was killed"
left=()
while read -r f; do [ -e "$f" ] && left+=("$f"); done <"$WORK/run.files"
while read -r f; do [ -n "$f" ] && ! grep -qx -- "$f" "$WORK/run.files" && left+=("$f"); done < <(domain_port_files "$DOMAIN")
[ ${#left[@]} -eq 0 ] || fail "launch.sh left ${#left[@]} shared-memory file(s) of its run: ${left[*]}"
grep -q "tandem-cable-sim exited with status 137" "$WORK/launch.out" || fail "launch.sh did not report the killed participant: $(tail -5 "$WORK/launch.out")"
kill -0 "$other" 2>/dev/null || fail "the unrelated participant ended: $(tail -3 "$WORK/other.out")"
gone=()
while read -r f; do [ -e "$f" ] || gone+=("$f"); done <"$WORK/other.files"
[ ${#gone[@]} -eq 0 ] || fail "files of the unrelated participant (domain $OTHER_DOMAIN) were removed: ${gone[*]}"
pass "launch.sh status $s; all $(wc -l <"$WORK/run.files") shared-memory files of its run gone, the $(wc -l <"$WORK/other.files") of the unrelated participant kept"
