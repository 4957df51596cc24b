#!/usr/bin/env bash
# Kill test: one participant SIGKILLed in the middle of a lockstep run (args: BIN SRC DOMAIN WORK VICTIM, VICTIM one
# of cable, base, tool, gs). The run is the paper scenario lengthened to 60 s (same name and content otherwise), so
# that it cannot end before the kill lands (10 s of simulated time take only ~2-3 s in lockstep). The others must
#   - each notice within 2 s and name the lost peer (a line of its own output naming it, timed from the kill;
#     lease 1.0 s, announcements every 0.25 s: common/dds/include/tandem/dds/qos.hpp);
#   - stop on their own with a non-zero status;
#   - (ground station surviving) have every row up to the last recorded step on disk: tool/base/cable.csv hold
#     exactly summary.json's steps_recorded rows, and they are the in-process run's first rows;
#   - leave none of their own Fast DDS shared-memory segments in /dev/shm (a segment's owner holds its
#     "_el" lock file open; the shared per-port semaphores sem.fastrtps_port*_mutex are not owned by anyone).
DETECTION_TIMING=1  # times failure detection: the default lease and peer timeout (lib.sh, TOLERANT)
source "$(dirname "$0")/lib.sh"
VICTIM=${5:?victim: cable, base, tool or gs}
rows_msg=""
declare -A NAME=([cable]=tandem-cable-sim [base]=tandem-base-uav [tool]=tandem-tool-uav [gs]=tandem-ground-station)
victim_name=${NAME[$VICTIM]:?unknown victim $VICTIM}
mkdir -p "$WORK/logs"
SCENARIO="$WORK/paper.yaml"
scenario_with_duration 60.0 "$SCENARIO"
t_ref=$(date +%s%N)
"$BIN/tandem-sim" "$SCENARIO" --out "$WORK/ref" >"$WORK/sim.out" 2>&1 || fail "tandem-sim failed: $(tail -3 "$WORK/sim.out")"
echo "in-process reference (60 s simulated, CSV written): $(( ($(date +%s%N) - t_ref) / 1000000 )) ms"

declare -A PID
spawn cable $(node_cmd tandem-cable-sim --scenario "$SCENARIO"); PID[cable]=$LAST_PID
spawn base $(node_cmd tandem-base-uav --scenario "$SCENARIO"); PID[base]=$LAST_PID
spawn tool $(node_cmd tandem-tool-uav --scenario "$SCENARIO"); PID[tool]=$LAST_PID
spawn gs $(node_cmd tandem-ground-station --scenario "$SCENARIO" --out "$WORK/run" --no-stdin); PID[gs]=$LAST_PID
wait_for_line "$WORK/tool.out" "run [0-9-]+ started" 30 || fail "run did not start"
# Kill once some steps are on disk (the recorder writes in blocks): poll the file, bounded.
end=$((SECONDS + 30))
until [ "$(wc -l <"$WORK/run/tool.csv" 2>/dev/null || echo 0)" -gt 1000 ] || [ $SECONDS -ge $end ]; do sleep 0.01; done
[ "$(wc -l <"$WORK/run/tool.csv" 2>/dev/null || echo 0)" -gt 1000 ] || fail "fewer than 1000 steps on disk 30 s after the start"

survivors=()
for r in cable base tool gs; do [ "$r" = "$VICTIM" ] || survivors+=("$r"); done
# Segments owned by each survivor, while it runs.
owned=()
for r in "${survivors[@]}"; do
  for fd in /proc/"${PID[$r]}"/fd/*; do
    f=$(readlink "$fd" 2>/dev/null) || continue
    case "$f" in /dev/shm/fastrtps_*_el) owned+=("${f%_el}" "$f") ;; esac
  done
done
[ ${#owned[@]} -gt 0 ] || fail "found no shared-memory segment owned by the survivors (transport not SHM?)"

# The kill must land in the middle of the run: every participant still running, none done.
for r in cable base tool gs; do
  kill -0 "${PID[$r]}" 2>/dev/null || fail "$r ended before the kill: $(tail -3 "$WORK/$r.out")"
done
! grep -q "done: " "$WORK/tool.out" || fail "the run was over before the kill"
shm_files_of "${PID[$VICTIM]}" >"$WORK/victim.files"  # what the victim holds: removed at the end, nothing else
kill -KILL "${PID[$VICTIM]}"
t_kill=$(date +%s%N)
# Each survivor: when its output first names the victim (any line saying it is lost/gone/missing), and its exit.
declare -A noticed_ms status
pending=("${survivors[@]}")
end=$((SECONDS + 15))
while [ ${#pending[@]} -gt 0 ] && [ $SECONDS -lt $end ]; do
  left=()
  for r in "${pending[@]}"; do
    if [ -z "${noticed_ms[$r]:-}" ] && grep -E -- "lost|gone|within|lease|left|stopped|FAILED|failed" "$WORK/$r.out" 2>/dev/null |
         grep -q -- "$victim_name"; then
      noticed_ms[$r]=$(( ($(date +%s%N) - t_kill) / 1000000 ))
    fi
    if kill -0 "${PID[$r]}" 2>/dev/null || [ -z "${noticed_ms[$r]:-}" ]; then left+=("$r"); fi
  done
  pending=("${left[@]}")
  [ ${#pending[@]} -eq 0 ] || sleep 0.02  # poll period of the log check
done
[ ${#pending[@]} -eq 0 ] || fail "${pending[*]} did not name $victim_name and stop within 15 s: $(tail -3 "$WORK/${pending[0]}.out")"
summary="" last=0 late=()
for r in "${survivors[@]}"; do
  summary+="$r ${noticed_ms[$r]} ms, "
  [ "${noticed_ms[$r]}" -le "$last" ] || last=${noticed_ms[$r]}
  # Every survivor within 2 s (+ the 20 ms poll period): from its own lease, or from a peer's report.
  [ "${noticed_ms[$r]}" -le $((2000 * TIME_FACTOR + 20)) ] || late+=("$r (${noticed_ms[$r]} ms)")
  wait_pid "${PID[$r]}" 5; s=$?
  [ $s -ne 0 ] && [ $s -ne 124 ] || fail "$r exited $s after $victim_name was killed (want an error, in time)"
done
echo "named $victim_name after: ${summary%, }"
[ ${#late[@]} -eq 0 ] || fail "lost $victim_name noticed after more than $((2 * TIME_FACTOR)) s by ${late[*]} (${summary%, })"

if [ "$VICTIM" != gs ]; then
  grep -q "RUN FAILED: .*$victim_name" "$WORK/gs.out" || fail "ground station does not name $victim_name: $(grep -E 'FAIL|error' "$WORK/gs.out")"
  # A surviving vehicle's abort, naming the victim, is logged by the station as it arrives (not when the station's
  # own loop next looks, which a write to the dead peer's shared-memory port can hold up for a second).
  grep -Eq "peer tandem-(base|tool|cable)-[a-z]+ aborted the run: .*$victim_name" "$WORK/gs.out" ||
    fail "the ground station did not log a vehicle's abort naming $victim_name: $(grep -E 'peer|FAIL' "$WORK/gs.out" | head -5)"
  n=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['steps_recorded'])" "$WORK/run/summary.json") ||
    fail "no summary.json"
  for csv in tool base cable; do
    rows=$(( $(wc -l <"$WORK/run/$csv.csv") - 1 ))
    [ "$rows" -eq "$n" ] || fail "$csv.csv has $rows rows, the ground station recorded $n steps"
    head -n $((n + 1)) "$WORK/ref/$csv.csv" | cmp -s - "$WORK/run/$csv.csv" || fail "$csv.csv is not the in-process run's first $n rows"
  done
  rows_msg="; $n rows of each CSV on disk, equal to the in-process run's"
fi

# A participant segment (fastrtps_<id>) is the survivor's own: it must be gone once the survivor exited. A port
# segment (fastrtps_port<N>) is shared by its listener and every sender that opened it, and the killed process
# still holds its reference: a clean survivor cannot delete it, but nothing alive may keep it either, so
# no live process may map it once the survivors are gone (checked, then removed by this test).
left=()
for f in "${owned[@]}"; do case "$f" in /dev/shm/fastrtps_port*) ;; *) [ -e "$f" ] && left+=("$f") ;; esac; done
[ ${#left[@]} -eq 0 ] || fail "the survivors left their shared-memory segments behind: ${left[*]}"
held=()
for f in "${owned[@]}"; do
  [ -e "$f" ] || continue
  grep -qs -- "$f" /proc/[0-9]*/maps && held+=("$f")
done
[ ${#held[@]} -eq 0 ] || fail "segments of the survivors still mapped by a live process: ${held[*]}"
# Fast DDS 2.9 cannot reclaim a port segment whose last other user died (its lock file is gone, so
# `fastdds shm clean` does not see it): remove the ones this run made, now that no process maps them.
for f in "${owned[@]}"; do case "$f" in /dev/shm/fastrtps_port*) rm -f "$f" "/dev/shm/sem.${f#/dev/shm/}_mutex" ;; esac; done
# The victim's own files (its segment and lock file), once no live process holds them: never a global
# `fastdds shm clean`, which would reach other runs' files on this machine.
held=$(held_shm)
while read -r f; do [ -e "$f" ] && ! grep -qx -- "$f" <<<"$held" && rm -f -- "$f"; done <"$WORK/victim.files"
pass "killed $victim_name: every survivor named it within $last ms (${summary%, }); all stopped with errors$rows_msg; no segment of a survivor left"
