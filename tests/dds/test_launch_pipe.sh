#!/usr/bin/env bash
# A closed standard output (args: BIN SRC DOMAIN WORK): `deploy/launch.sh paper.yaml | head -1` on the paper run.
# head exits after the first line; the ground station and launch.sh must carry on (no SIGPIPE): status 0, every
# row (equal to tandem-sim's) and summary.json written, and nothing of the run's shared memory left in /dev/shm.
source "$(dirname "$0")/lib.sh"
"$BIN/tandem-sim" "$PAPER" --out "$WORK/ref" >"$WORK/sim.out" 2>&1 || fail "tandem-sim failed: $(tail -3 "$WORK/sim.out")"
export TANDEM_BIN_DIR="$BIN"
clear_stale_domain_files "$DOMAIN"
(
  "$SRC/deploy/launch.sh" "$PAPER" --domain "$DOMAIN" "${TOLERANT[@]}" --out "$WORK/run" </dev/null 2>"$WORK/launch.err" | head -1 >"$WORK/head.out"
  echo "${PIPESTATUS[0]}" >"$WORK/launch.status"
) &
pipeline=$!
SPAWNED+=("$pipeline")
wait_for_line "$WORK/run/logs/tandem-tool-uav.log" "run [0-9-]+ started" 30 || fail "the run did not start: $(tail -3 "$WORK/launch.err")"
# The run's participants and their shared-memory files, while they run (bounded poll until all four hold some).
pids=$(pgrep -f -- "--domain $DOMAIN --mode lockstep --log-dir $WORK/run/logs")
shm_files_of $pids >"$WORK/run.files"
wait_pid "$pipeline" 60; s=$?
[ "$s" != 124 ] || fail "launch.sh | head -1 did not end within 60 s"
[ -s "$WORK/head.out" ] || fail "head got no line"
status=$(cat "$WORK/launch.status")
[ "$status" = 0 ] || fail "launch.sh exited $status with its output closed (141 = SIGPIPE): $(tail -5 "$WORK/launch.err")"
[ -s "$WORK/run/summary.json" ] || fail "no summary.json: $(tail -3 "$WORK/run/logs/tandem-ground-station.log")"
grep -q '^  "completed": true' "$WORK/run/summary.json" && grep -q '^  "ok": true' "$WORK/run/summary.json" ||
  fail "summary.json: the run did not complete: $(grep -E '"(ok|completed|error)"' "$WORK/run/summary.json" | tr -s ' ')"
grep -q '"steps_recorded": 10000' "$WORK/run/summary.json" || fail "summary.json: $(grep steps_recorded "$WORK/run/summary.json")"
for f in tool.csv base.csv cable.csv; do
  cmp "$WORK/ref/$f" "$WORK/run/$f" || fail "$f differs from tandem-sim's ($(wc -l <"$WORK/run/$f") lines)"
done
grep -q '_el$' "$WORK/run.files" || fail "found no shared-memory segment of the run's participants ($pids) while it ran"
left=()
while read -r f; do [ -e "$f" ] && left+=("$f"); done <"$WORK/run.files"
while read -r f; do [ -n "$f" ] && left+=("$f"); done < <(domain_port_files "$DOMAIN")
[ ${#left[@]} -eq 0 ] || fail "the run left shared-memory files: ${left[*]}"

# The ground station alone, with SIGPIPE at its default (not inherited as ignored from launch.sh): its own
# handling must keep it alive too.
spawn cable $(node_cmd tandem-cable-sim --scenario "$PAPER")
spawn base $(node_cmd tandem-base-uav --scenario "$PAPER")
spawn tool $(node_cmd tandem-tool-uav --scenario "$PAPER")
(
  trap - PIPE
  $(node_cmd tandem-ground-station --scenario "$PAPER" --out "$WORK/run_gs" --no-stdin) 2>"$WORK/gs.err" | head -1 >"$WORK/gs_head.out"
  echo "${PIPESTATUS[0]}" >"$WORK/gs.status"
) &
gs_pipeline=$!
SPAWNED+=("$gs_pipeline")
wait_pid "$gs_pipeline" 60; s=$?
[ "$s" != 124 ] || fail "tandem-ground-station | head -1 did not end within 60 s"
gs_status=$(cat "$WORK/gs.status")
[ "$gs_status" = 0 ] || fail "tandem-ground-station | head -1 exited $gs_status (141 = SIGPIPE): $(tail -3 "$WORK/gs.err")"
grep -q '^  "completed": true' "$WORK/run_gs/summary.json" || fail "tandem-ground-station | head -1: no complete summary.json"
cmp "$WORK/ref/tool.csv" "$WORK/run_gs/tool.csv" || fail "tandem-ground-station | head -1: tool.csv differs from tandem-sim's"
pass "launch.sh | head -1 and tandem-ground-station | head -1: status 0, every row equal to tandem-sim's, summary.json, /dev/shm clean"
