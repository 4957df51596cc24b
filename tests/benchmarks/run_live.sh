#!/usr/bin/env bash
# Lockstep throughput of the paper run (10 000 steps) with the ground station's live server off, on with no
# client, and on with 3 Foxglove clients subscribed to every channel before the start:
#   tests/benchmarks/run_live.sh [BIN_DIR] [--repeat N]
# The three kinds alternate in each of N rounds (default 7; the order turns from round to round), so that the
# machine's load falls on all alike; each round gives the ratios of its two runs with the server to its run
# without, and the median of those per-round ratios is the figure (a shared machine's load drifts between
# rounds, less within one).
# Placement as deploy/launch.sh: base, tool and cable on the last CPU (at their SCHED_FIFO priority), the ground
# station on the others; the clients (node tests/live/foxglove_check.mjs watch) where the scheduler puts them.
# Prints steps/s of each run (summary.json steps_per_s), the per-round ratios and the medians, and the ground
# station's CPU time per run (what the server adds to the process, less sensitive to the machine's load).
# Needs web/node_modules (cd web && npm ci --ignore-scripts). Run it alone (flock /tmp/tandem-dds-tests.lock).
set -u
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
bin="$repo/build/bin" repeat=7
while [ $# -gt 0 ]; do
  case "$1" in
    --repeat) repeat=$2; shift 2 ;;
    -h|--help) sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) bin=$1; shift ;;
  esac
done
work=$(mktemp -d /tmp/tandem-bench-live-XXXXXX)
pids=()
trap 'for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done; rm -rf "$work"' EXIT
domain=117 port=48117
paper="$repo/deploy/scenarios/paper.yaml"
median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
ncpu=$(nproc) node_cpus=() gs_cpus=()
if [ "$ncpu" -ge 2 ] && command -v taskset >/dev/null; then
  node_cpus=(taskset -c $((ncpu - 1))); gs_cpus=(taskset -c "0-$((ncpu - 2))")
fi
wait_line() {  # FILE REGEX: polls until REGEX is in FILE (30 s at most)
  local end=$((SECONDS + 30))
  until grep -Eq -- "$2" "$1" 2>/dev/null; do
    [ $SECONDS -lt $end ] || { echo "timed out waiting for /$2/ in $1" >&2; return 1; }
    sleep 0.05
  done
}
run_once() {  # run_once KIND N: KIND off | server | clients; prints steps/s
  local kind=$1 d="$work/$1-$2" live=0 c
  mkdir -p "$d/logs"
  [ "$kind" = off ] || live=$port
  "${gs_cpus[@]}" /usr/bin/time -f '%U %S' -o "$d/gs.time" "$bin/tandem-ground-station" --scenario "$paper" --domain $domain --out "$d/run" --no-stdin \
    --log-dir "$d/logs" --live-port $live >"$d/gs.out" 2>&1 &
  local gs=$! clients=()
  wait_line "$d/gs.out" "waiting for tandem-base-uav" || return 1
  if [ "$kind" = clients ]; then
    for c in 1 2 3; do
      node "$repo/tests/live/foxglove_check.mjs" "$repo/web" "ws://127.0.0.1:$port" "$d/client$c.json" watch 120 \
        >"$d/client$c.out" 2>&1 &
      clients+=($!); pids+=($!)
      wait_line "$d/client$c.out" "^subscribed" || return 1
    done
  fi
  local nodes=()
  for n in tandem-cable-sim tandem-base-uav tandem-tool-uav; do
    "${node_cpus[@]}" "$bin/$n" --scenario "$paper" --domain $domain --log-dir "$d/logs" >"$d/$n.out" 2>&1 &
    nodes+=($!); pids+=($!)
  done
  wait "$gs" || { echo "$kind run failed: $(tail -3 "$d/gs.out")" >&2; return 1; }
  wait "${nodes[@]}" "${clients[@]}" 2>/dev/null
  python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['steps_per_s'])" "$d/run/summary.json"
  awk '{printf "%.3f\n", $1 + $2}' "$d/gs.time" >>"$work/cpu_$kind"  # the ground station's CPU seconds
}
echo "$(uname -srm), $(nproc) CPUs, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
echo "start: $(uptime)"
for k in off server clients ratio_server ratio_clients cpu_off cpu_server cpu_clients; do : >"$work/$k"; done
kinds=(off server clients)
for i in $(seq "$repeat"); do
  declare -A v=()
  for j in 0 1 2; do
    k=${kinds[$(((i + j) % 3))]}
    v[$k]=$(run_once $k "$i") || { v[$k]=; continue; }
    echo "${v[$k]}" >>"$work/$k"
  done
  if [ -n "${v[off]}" ] && [ -n "${v[server]}" ] && [ -n "${v[clients]}" ]; then
    rs=$(awk -v o="${v[off]}" -v s="${v[server]}" 'BEGIN {print s / o}'); echo "$rs" >>"$work/ratio_server"
    rc=$(awk -v o="${v[off]}" -v c="${v[clients]}" 'BEGIN {print c / o}'); echo "$rc" >>"$work/ratio_clients"
    printf 'round %d: no server %6.0f, server %6.0f (%5.1f%%), 3 clients %6.0f (%5.1f%%) steps/s; load %s\n' "$i" \
      "${v[off]}" "${v[server]}" "$(awk -v r="$rs" 'BEGIN {print 100 * r}')" "${v[clients]}" \
      "$(awk -v r="$rc" 'BEGIN {print 100 * r}')" "$(cut -d' ' -f1 /proc/loadavg)"
  else
    echo "round $i: a run failed; round left out"
  fi
  unset v
done
echo "end: $(uptime)"
mo=$(median <"$work/off"); ms=$(median <"$work/server"); mc=$(median <"$work/clients")
rs=$(median <"$work/ratio_server"); rc=$(median <"$work/ratio_clients")
awk -v o="$mo" -v s="$ms" -v c="$mc" -v rs="$rs" -v rc="$rc" 'BEGIN {
  printf "medians: no server %.0f steps/s, server %.0f, 3 clients %.0f\n", o, s, c
  printf "median of the per-round ratios: server, no client %.1f%%; server, 3 clients %.1f%%\n", 100 * rs, 100 * rc }'
echo "the ground station's CPU time (user + system) per run, median: no server $(median <"$work/cpu_off") s, server" \
  "$(median <"$work/cpu_server") s, 3 clients $(median <"$work/cpu_clients") s"
