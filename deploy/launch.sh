#!/usr/bin/env bash
# Runs a scenario across the four Tandem participants on this host (shared memory transport):
#   deploy/launch.sh SCENARIO [--mode lockstep|realtime] [--domain N] [--out DIR] [--controller KIND]
#                    [--command-port N] [--commands FILE] [--lease-s S] [--peer-timeout-s S] [--join-timeout-s S] [--no-pin] [--overwrite]
#                    [--live-port N (default 8765; 0 = off)] [--live-bind ADDR] [--live-rate-hz R] [--live-token-file F] [--live-allow-origin O]
# The scenario and the options are checked once first (tandem-ground-station --check-config): a problem is printed
# once, exit 2, and nothing is started or made. --controller goes to all four (a parameter of the run they agree on).
# Starts tandem-cable-sim, tandem-base-uav, tandem-tool-uav and tandem-ground-station, waits for the
# ground station, then stops the others (SIGTERM; SIGKILL after 10 s) and exits with the ground station's status.
# A participant that fails (exits non-zero) while the ground station runs is reported at once with its name,
# status and its last error (else the last line of its output); the others are stopped (at start-up at once, during the run after a
# few seconds in which the ground station reports the loss itself) and launch.sh exits non-zero (2 when that
# participant refused its configuration or a run in progress that is not this launch's, else 1).
# However they ended, the shared-memory files (/dev/shm) of this launch's participants are removed once no
# live process holds them; files of other participants are never touched.
# Every process logs into the run folder (DIR/logs/<name>.log). Binaries: $TANDEM_BIN_DIR (default
# build/bin next to this repository). The ground station reads commands from this terminal, and serves the run
# live on http://127.0.0.1:8765/ (its page) and ws://127.0.0.1:8765 (Foxglove); a port already taken is
# reported and the run goes on without it.
# Lockstep with two CPUs or more: the three stepping participants share the last CPU and the ground station
# gets the others (--no-pin: no placement). The lockstep exchange is sequential, and a hand-off between
# processes on one CPU costs far less than a cross-CPU wake-up (docs/ARCHITECTURE.md, "Placement and scheduling"). In real
# time the participants run concurrently and are not pinned.
set -u
# A closed standard output (launch.sh ... | head -1) must not end the launcher: its own lines then fail (EPIPE)
# instead of killing it by SIGPIPE, and the participants inherit the ignored signal too.
trap '' PIPE
say() { { echo "$@"; } 2>/dev/null; }

usage() { sed -n '2,19p' "$0" | sed 's/^# \{0,1\}//'; }

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/.." && pwd)
bin=${TANDEM_BIN_DIR:-$repo/build/bin}

scenario="" mode=lockstep domain=17 out="" controller="" gs_extra=() common_extra=() pin=1 overwrite=0 live_port=""
while [ $# -gt 0 ]; do
  case "$1" in
    -h|--help) usage; exit 0 ;;
    --mode) mode=${2:?--mode needs a value}; shift 2 ;;
    --domain) domain=${2:?--domain needs a value}; shift 2 ;;
    --out) out=${2:?--out needs a value}; shift 2 ;;
    --controller) controller=${2:?--controller needs a value}; shift 2 ;;
    --command-port|--commands) gs_extra+=("$1" "${2:?$1 needs a value}"); shift 2 ;;
    --live-port) live_port=${2:?--live-port needs a value}; shift 2 ;;
    --live-bind|--live-rate-hz|--live-token-file|--live-allow-origin) gs_extra+=("$1" "${2:?$1 needs a value}"); shift 2 ;;
    --lease-s|--peer-timeout-s|--join-timeout-s) common_extra+=("$1" "${2:?$1 needs a value}"); shift 2 ;;
    --no-pin) pin=0; shift ;;
    --overwrite) overwrite=1; gs_extra+=(--overwrite); shift ;;
    -*) echo "launch.sh: unknown option '$1'" >&2; usage >&2; exit 2 ;;
    *) [ -z "$scenario" ] || { echo "launch.sh: more than one scenario ('$1')" >&2; exit 2; }; scenario=$1; shift ;;
  esac
done
[ -n "$scenario" ] || { echo "launch.sh: no scenario given" >&2; usage >&2; exit 2; }
[ -f "$scenario" ] || { echo "launch.sh: scenario '$scenario' not found" >&2; exit 2; }
case "$mode" in lockstep|realtime) ;; *) echo "launch.sh: --mode must be lockstep or realtime" >&2; exit 2 ;; esac
for b in tandem-ground-station tandem-base-uav tandem-tool-uav tandem-cable-sim; do
  [ -x "$bin/$b" ] || { echo "launch.sh: $bin/$b not found (build first, or set TANDEM_BIN_DIR)" >&2; exit 2; }
done
# The controller is a parameter of the run, which all four agree on at the start (their run hash): each is given it.
run_args=()
[ -n "$controller" ] && run_args=(--controller "$controller")
# The scenario and the options, checked once by the ground station's own parser before any folder is made or any
# participant starts: a problem is printed once, and the scenario's dimension is the one the programs read.
check=(--scenario "$scenario" --domain "$domain" --mode "$mode" "${common_extra[@]}" "${run_args[@]}" "${gs_extra[@]}")
[ -z "$live_port" ] || check+=(--live-port "$live_port")
checked=$("$bin/tandem-ground-station" "${check[@]}" --check-config 2>&1 </dev/null); st=$?
dimension=$(sed -n 's/^dimension: //p' <<<"$checked")
if [ "$st" -ne 0 ] || [ -z "$dimension" ]; then
  # (grep -m1, not grep | head: with SIGPIPE ignored, a grep that outlives head says "write error: Broken pipe")
  why=$(grep -m1 -v '^[[:space:]]*$' <<<"$checked")
  [ -n "$why" ] || why="tandem-ground-station --check-config exited with status $st, naming no dimension"
  echo "launch.sh: ${why#tandem-ground-station: }" >&2
  exit 2
fi
# The live server serves either dimension (a 3-D run is drawn in 3-D).
[ -n "$live_port" ] || live_port=8765
gs_extra+=(--live-port "$live_port")
# The run folder, settled before any participant starts or any log is opened: by default a new one, unique
# even for launches in the same second; a given one is locked for the whole launch (on the folder itself; the
# ground station locks DIR/.tandem.lock), so two launches cannot both write into it, and refused when it holds
# a run, unless --overwrite. The participants inherit the lock: it lasts as long as any of them.
if [ -z "$out" ]; then
  mkdir -p runs && out=$(mktemp -d "runs/$(date +%Y%m%d-%H%M%S)-XXXXXX") && chmod 755 "$out" ||
    { echo "launch.sh: cannot create a run folder in runs/" >&2; exit 2; }
fi
mkdir -p "$out" || { echo "launch.sh: cannot create run folder '$out'" >&2; exit 2; }
in_use="launch.sh: run folder '$out' is in use by another run; use another --out"
exec 9<"$out" && flock -n 9 || { echo "$in_use" >&2; exit 2; }
if [ -e "$out/.tandem.lock" ] && ! flock -n "$out/.tandem.lock" true; then echo "$in_use" >&2; exit 2; fi
if [ "$overwrite" = 0 ]; then
  for f in tool.csv summary.json run.json; do
    [ ! -e "$out/$f" ] || { echo "launch.sh: run folder '$out' already holds a run ($f); use --overwrite or another --out" >&2; exit 2; }
  done
fi
mkdir -p "$out/logs" || { echo "launch.sh: cannot create the run folder '$out/logs'" >&2; exit 2; }
logs="$out/logs"
names=(tandem-cable-sim tandem-base-uav tandem-tool-uav tandem-ground-station)
for b in "${names[@]}"; do
  # The console output of each process goes to its own file: a folder that takes no file stops here.
  : 2>/dev/null >"$logs/$b.out" || { echo "launch.sh: cannot write '$logs/$b.out': $( (: >"$logs/$b.out") 2>&1 | sed 's/.*: //')" >&2; exit 2; }
done

common=(--scenario "$scenario" --domain "$domain" --mode "$mode" --log-dir "$logs" "${common_extra[@]}" "${run_args[@]}")

node_cpus=() gs_cpus=()
ncpu=$(nproc 2>/dev/null || echo 1)
if [ "$pin" = 1 ] && [ "$mode" = lockstep ] && [ "$ncpu" -ge 2 ] && command -v taskset >/dev/null; then
  node_cpus=(taskset -c $((ncpu - 1)))
  gs_cpus=(taskset -c "0-$((ncpu - 2))")
fi

declare -A pid_of=() shm_files=()
pids=() status=""
# Shared-memory files this launch's participants have open or mapped (their segments and "_el" lock files, the
# domain's port segments fastrtps_port<N> with their locks and semaphores): noted while they run, so that they
# can be removed however the participants end (a SIGKILLed participant cannot remove its own).
note_shm() {
  local p f fds=() maps=()
  for p in "${pids[@]}"; do [ -d "/proc/$p" ] && fds+=("/proc/$p/fd") && maps+=("/proc/$p/maps"); done
  [ ${#fds[@]} -gt 0 ] || return 0
  while read -r f; do shm_files[$f]=1; done < <(
    find "${fds[@]}" -lname '/dev/shm/*' -printf '%l\n' 2>/dev/null
    awk '$6 ~ /^\/dev\/shm\// {print $6}' "${maps[@]}" 2>/dev/null)
}
# Removes the noted files once nothing on this host uses them. Files come in groups: a segment or port segment
# with its "_el" / "_sl" lock files and its semaphore sem.<name>_mutex. The locks and semaphores are opened only
# for a moment, so a group is removed only when no live process holds (open or mapped) any file of it: a port
# of another run on the domain (mapped by its listener) is never touched, nor its semaphore.
shm_group() { local b=${1#/dev/shm/}; b=${b#sem.}; b=${b%_mutex}; b=${b%_el}; b=${b%_sl}; echo "$b"; }
# The unicast port segments of each participant follow from the domain and the participant id it logged
# ("participant id N": fastrtps_port<7400 + 250 domain + 10 + 2 N> and the next one): noted from its log too, so
# that a participant that ended between two looks at /proc still has its ports removed.
note_ports() {
  local n id base=$((7400 + 250 * domain))
  for n in "${names[@]}"; do
    id=$(awk 'match($0, /participant id [0-9]+/) { s = substr($0, RSTART, RLENGTH); sub(/.* /, "", s); print s; exit }' \
           "$logs/$n.out" "$logs/$n.log" 2>/dev/null)
    [ -n "$id" ] || continue
    shm_files[/dev/shm/fastrtps_port$((base + 10 + 2 * id))]=1
    shm_files[/dev/shm/fastrtps_port$((base + 11 + 2 * id))]=1
  done
}
remove_shm() {
  note_ports
  [ ${#shm_files[@]} -gt 0 ] || return 0
  local -A held=() groups=()
  local f g
  while read -r f; do held[$(shm_group "$f")]=1; done < <(
    find /proc/[0-9]*/fd -lname '/dev/shm/*' -printf '%l\n' 2>/dev/null
    awk '$6 ~ /^\/dev\/shm\// {print $6}' /proc/[0-9]*/maps 2>/dev/null)
  for f in "${!shm_files[@]}"; do groups[$(shm_group "$f")]=1; done
  for g in "${!groups[@]}"; do
    [ -z "${held[$g]:-}" ] || continue
    rm -f -- "/dev/shm/$g" "/dev/shm/${g}_el" "/dev/shm/${g}_sl" "/dev/shm/sem.${g}_mutex"
  done
}
cleanup() {
  note_shm
  # The ground station first: stopped while waiting, it tells the others (RUN_STOP) and names why.
  [ -z "${gs:-}" ] || kill -TERM "$gs" 2>/dev/null
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
  # A participant that does not stop within 10 s of SIGTERM (stuck, or starved on its CPU) is killed.
  local end=$((SECONDS + 10))
  for p in "${pids[@]}"; do
    while kill -0 "$p" 2>/dev/null && [ $SECONDS -lt $end ]; do sleep 0.1; done
    if kill -0 "$p" 2>/dev/null; then
      echo "launch.sh: process $p ignored SIGTERM for 10 s; killing it" >&2
      kill -KILL "$p" 2>/dev/null
    fi
    wait "$p" 2>/dev/null
    local st=$?
    [ "$p" != "${gs:-}" ] || [ -n "$status" ] || status=$st
  done
  remove_shm
}
trap 'cleanup; exit 130' INT
trap 'cleanup; exit 143' TERM

start() {  # start NAME CMD...: in the background, console output in $logs/NAME.out
  local name=$1; shift
  "$@" >"$logs/$name.out" 2>&1 &
  pid_of[$name]=$!; pids+=($!)
}
# Console output of each process also goes to its own file (the spdlog file log has the same lines).
start tandem-cable-sim "${node_cpus[@]}" "$bin/tandem-cable-sim" "${common[@]}"
start tandem-base-uav "${node_cpus[@]}" "$bin/tandem-base-uav" "${common[@]}"
start tandem-tool-uav "${node_cpus[@]}" "$bin/tandem-tool-uav" "${common[@]}"

stdin_flag=()
[ -t 0 ] || stdin_flag=(--no-stdin)
# A background job of a script gets /dev/null as its standard input unless it is redirected: give the ground
# station this terminal, so that it reads the operator's commands.
"${gs_cpus[@]}" "$bin/tandem-ground-station" "${common[@]}" --out "$out" "${gs_extra[@]}" "${stdin_flag[@]}" <&0 &
gs=$!
pids+=("$gs")

# Watch all four until the ground station ends. A participant that ends with a non-zero status is reported at
# once; the others are stopped at once during start-up, and after a grace period once the run is going (the
# ground station then names the loss itself and writes its results).
failed="" failed_status=0 grace_end=""
watching=(tandem-cable-sim tandem-base-uav tandem-tool-uav)
tick=0
while [ -z "$status" ]; do
  [ $((tick % 5)) = 0 ] && note_shm
  if ! kill -0 "$gs" 2>/dev/null; then wait "$gs"; status=$?; break; fi
  left=()
  for n in "${watching[@]}"; do
    p=${pid_of[$n]}
    if kill -0 "$p" 2>/dev/null; then left+=("$n"); continue; fi
    wait "$p"; s=$?
    [ "$s" -ne 0 ] || continue
    # Its last error (warnings may follow it: the run control of others it ignored on its way out), else its last line.
    last=$(grep ' \[error\] ' "$logs/$n.out" 2>/dev/null | tail -n 1)
    [ -n "$last" ] || last=$(grep -v '^[[:space:]]*$' "$logs/$n.out" 2>/dev/null | tail -n 1)
    how="status $s"; [ "$s" -gt 128 ] && how="status $s (signal $((s - 128)))"
    echo "launch.sh: $n exited with $how: ${last:-(no output)}" >&2
    if [ -z "$failed" ]; then
      failed=$n failed_status=$s
      if grep -q "starting run\|rejoining run" "$logs/tandem-ground-station.log" 2>/dev/null; then
        grace_end=$((SECONDS + 5))
      else
        grace_end=$SECONDS
      fi
    fi
  done
  watching=("${left[@]}")
  [ -z "$grace_end" ] || [ $SECONDS -lt "$grace_end" ] || break  # cleanup stops the ground station too
  sleep 0.1  # poll period of the watch
  tick=$((tick + 1))
done
cleanup
say "launch.sh: ground station exited with status $status; logs in $logs"
if [ -n "$failed" ]; then
  say "launch.sh: $failed failed (status $failed_status)"
  [ "$failed_status" = 2 ] && exit 2
  [ "$status" -ne 0 ] && exit "$status"
  exit 1
fi
exit "$status"
