#!/usr/bin/env bash
# Runs a scenario across the four Tandem participants on this host (shared memory transport):
#   deploy/launch.sh SCENARIO [--mode lockstep|realtime] [--domain N] [--out DIR] [--controller sf|ehgo]
#                    [--command-port N] [--commands FILE] [--peer-timeout-s S] [--join-timeout-s S] [--no-pin]
# Starts tandem-cable-sim, tandem-base-uav, tandem-tool-uav and tandem-ground-station, waits for the
# ground station, then stops the others (SIGTERM; SIGKILL after 10 s) and exits with the ground station's status.
# Every process logs into the run folder (DIR/logs/<name>.log). Binaries: $TANDEM_BIN_DIR (default
# build/bin next to this repository). The ground station reads commands from this terminal.
# Lockstep with two CPUs or more: the three stepping participants share the last CPU and the ground station
# gets the others (--no-pin: no placement). The lockstep exchange is sequential, and a hand-off between
# processes on one CPU costs far less than a cross-CPU wake-up (docs/ARCHITECTURE.md, "Placement and scheduling"). In real
# time the participants run concurrently and are not pinned.
set -u

usage() { sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'; }

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/.." && pwd)
bin=${TANDEM_BIN_DIR:-$repo/build/bin}

scenario="" mode=lockstep domain=17 out="" controller="" gs_extra=() common_extra=() pin=1
while [ $# -gt 0 ]; do
  case "$1" in
    -h|--help) usage; exit 0 ;;
    --mode) mode=${2:?--mode needs a value}; shift 2 ;;
    --domain) domain=${2:?--domain needs a value}; shift 2 ;;
    --out) out=${2:?--out needs a value}; shift 2 ;;
    --controller) controller=${2:?--controller needs a value}; shift 2 ;;
    --command-port|--commands) gs_extra+=("$1" "${2:?$1 needs a value}"); shift 2 ;;
    --peer-timeout-s|--join-timeout-s) common_extra+=("$1" "${2:?$1 needs a value}"); shift 2 ;;
    --no-pin) pin=0; shift ;;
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
[ -n "$out" ] || out="runs/$(date +%Y%m%d-%H%M%S)"
mkdir -p "$out/logs" || { echo "launch.sh: cannot create the run folder '$out/logs'" >&2; exit 2; }
logs="$out/logs"
names=(tandem-cable-sim tandem-base-uav tandem-tool-uav tandem-ground-station)
for b in "${names[@]}"; do
  # The console output of each process goes to its own file: a folder that takes no file stops here.
  : 2>/dev/null >"$logs/$b.out" || { echo "launch.sh: cannot write '$logs/$b.out': $( (: >"$logs/$b.out") 2>&1 | sed 's/.*: //')" >&2; exit 2; }
done

common=(--scenario "$scenario" --domain "$domain" --mode "$mode" --log-dir "$logs" "${common_extra[@]}")
tool_args=()
[ -n "$controller" ] && tool_args=(--controller "$controller")

node_cpus=() gs_cpus=()
ncpu=$(nproc 2>/dev/null || echo 1)
if [ "$pin" = 1 ] && [ "$mode" = lockstep ] && [ "$ncpu" -ge 2 ] && command -v taskset >/dev/null; then
  node_cpus=(taskset -c $((ncpu - 1)))
  gs_cpus=(taskset -c "0-$((ncpu - 2))")
fi

pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
  # A participant that does not stop within 10 s of SIGTERM (stuck, or starved on its CPU) is killed, and the
  # shared-memory segments it leaves are removed.
  local end=$((SECONDS + 10)) killed=0
  for p in "${pids[@]}"; do
    while kill -0 "$p" 2>/dev/null && [ $SECONDS -lt $end ]; do sleep 0.1; done
    if kill -0 "$p" 2>/dev/null; then
      echo "launch.sh: process $p ignored SIGTERM for 10 s; killing it" >&2
      kill -KILL "$p" 2>/dev/null; killed=1
    fi
    wait "$p" 2>/dev/null
  done
  [ $killed = 0 ] || ! command -v fastdds >/dev/null || fastdds shm clean >/dev/null 2>&1
}
trap 'cleanup; exit 130' INT
trap 'cleanup; exit 143' TERM

# Console output of each process also goes to its own file (the spdlog file log has the same lines).
"${node_cpus[@]}" "$bin/tandem-cable-sim" "${common[@]}" >"$logs/tandem-cable-sim.out" 2>&1 & pids+=($!)
"${node_cpus[@]}" "$bin/tandem-base-uav" "${common[@]}" >"$logs/tandem-base-uav.out" 2>&1 & pids+=($!)
"${node_cpus[@]}" "$bin/tandem-tool-uav" "${common[@]}" "${tool_args[@]}" >"$logs/tandem-tool-uav.out" 2>&1 & pids+=($!)

stdin_flag=()
[ -t 0 ] || stdin_flag=(--no-stdin)
"${gs_cpus[@]}" "$bin/tandem-ground-station" "${common[@]}" --out "$out" "${gs_extra[@]}" "${stdin_flag[@]}" &
gs=$!
wait "$gs"
status=$?
cleanup
echo "launch.sh: ground station exited with status $status; logs in $logs"
exit "$status"
