#!/usr/bin/env bash
# Distributed lockstep throughput beside the bare step barrier, on this host (shared memory):
#   tests/benchmarks/run_distributed.sh [BIN_DIR] [--repeat N] [--realtime] [--scenario FILE]
# 1. tandem-barrier: base + tool + replier + a RELIABLE recorder, same transport, QoS, sample types,
#    resend protocol and CPU placement as the lockstep run, no physics, 10 000 steps;
# 2. the paper scenario (10 000 steps at 1 kHz) across the four participants in lockstep (deploy/launch.sh);
#    --scenario FILE runs another one instead (deploy/scenarios/paper3d.yaml: the 3-D run on the 3-D topics);
# 3. with --realtime, one real-time run of the same scenario: deadline misses and sample ages per participant.
# Prints steps/s of each repetition (barrier and run alternating), the medians, the median of the per-pair
# ratios and the real-time factor at 1 kHz.
# Across network namespaces (0 % / 5 % loss / DDS-Security, as tests/netns): tests/benchmarks/run_netns.sh.
set -u
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
bin="$repo/build/bin" repeat=3 realtime=0 scenario="$repo/deploy/scenarios/paper.yaml"
while [ $# -gt 0 ]; do
  case "$1" in
    --repeat) repeat=$2; shift 2 ;;
    --realtime) realtime=1; shift ;;
    --scenario) scenario=$(realpath "$2"); shift 2 ;;
    -h|--help) sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) bin=$1; shift ;;
  esac
done
work=$(mktemp -d /tmp/tandem-bench-XXXXXX)
trap 'rm -rf "$work"' EXIT
domain=88
median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }

# The same placement as deploy/launch.sh: the stepping roles on the last CPU, the recorder on the others.
ncpu=$(nproc) node_cpus=() rec_cpus=()
if [ "$ncpu" -ge 2 ] && command -v taskset >/dev/null; then
  node_cpus=(taskset -c $((ncpu - 1))); rec_cpus=(taskset -c "0-$((ncpu - 2))")
fi
barrier_once() {
  local pids=() b="$bin/tandem-barrier"
  "${rec_cpus[@]}" "$b" --role recorder --steps 10000 --domain $domain >/dev/null & pids+=($!)
  "${node_cpus[@]}" "$b" --role base --steps 10000 --domain $domain >/dev/null & pids+=($!)
  "${node_cpus[@]}" "$b" --role tool --steps 10000 --domain $domain >/dev/null & pids+=($!)
  timeout 120 "${node_cpus[@]}" "$b" --role replier --steps 10000 --domain $domain | sed -n 's/.*= \([0-9.]*\) steps\/s.*/\1/p'
  wait "${pids[@]}"
}

run_once() {  # prints "ground-station-steps/s cable-steps/s"
  local out="$work/run$1"
  TANDEM_BIN_DIR="$bin" timeout 120 "$repo/deploy/launch.sh" "$scenario" --domain $((domain + 1)) \
    --out "$out" "${@:2}" </dev/null >"$out.log" 2>&1 || { echo "run failed: $(tail -3 "$out.log")" >&2; return 1; }
  python3 -c "
import json,sys; s=json.load(open('$out/summary.json')); c=s['participants']['tandem-cable-sim']
print(s['steps_per_s'], c['steps']/c['wall_time_s'] if c['wall_time_s'] else 0)"
}

# Barrier and lockstep run alternate (barrier, run, barrier, run, ...), and each run is set against the barrier
# measured just before it: on a shared VM the load drifts over minutes, and a ratio of two medians taken minutes
# apart carries that drift. The median of these pair ratios is the figure to quote.
echo "bare barrier (10000 steps, SHM, recorder attached) and distributed lockstep run of $(basename "$scenario") (10000 steps), alternating:"
: >"$work/barrier"; : >"$work/gs"; : >"$work/cable"; : >"$work/ratio"
for i in $(seq "$repeat"); do
  b=$(barrier_once)
  read -r g c < <(run_once "$i") || continue
  [ -n "$b" ] || continue
  printf '  barrier %.0f steps/s, lockstep run %.0f steps/s recorded by the ground station (%.0f steps/s at the cable sim): %.0f%%\n' \
    "$b" "$g" "$c" "$(awk -v g="$g" -v b="$b" 'BEGIN {print 100 * g / b}')"
  echo "$b" >>"$work/barrier"; echo "$g" >>"$work/gs"; echo "$c" >>"$work/cable"
  awk -v g="$g" -v b="$b" 'BEGIN {print g / b}' >>"$work/ratio"
done
mb=$(median <"$work/barrier"); mg=$(median <"$work/gs"); mc=$(median <"$work/cable"); mr=$(median <"$work/ratio")
awk -v b="$mb" -v g="$mg" -v c="$mc" -v r="$mr" 'BEGIN {
  printf "median: barrier %.0f steps/s; lockstep run %.0f steps/s (%.1fx real time at 1 kHz); cable sim %.0f steps/s; lockstep / barrier, median of the pairs: %.0f%%\n",
         b, g, g / 1000, c, 100 * r }'
if [ "$realtime" = 1 ]; then
  echo "real-time run of $(basename "$scenario"):"
  out="$work/rt"
  TANDEM_BIN_DIR="$bin" timeout 60 "$repo/deploy/launch.sh" "$scenario" --mode realtime \
    --domain $((domain + 2)) --out "$out" </dev/null >"$out.log" 2>&1 || echo "real-time run failed: $(tail -3 "$out.log")"
  python3 -c "
import json; s=json.load(open('$out/summary.json'))
for n,p in s['participants'].items():
    print(f\"  {n}: deadline misses {p['deadline_misses']}/{p['ticks']} ({100*p['deadline_miss_ratio']:.3f} %, worst {p['max_overrun_s']*1e3:.1f} ms late), sample age mean {p['mean_sample_age_s']*1e3:.3f} ms, max {p['max_sample_age_s']*1e3:.1f} ms\")
print(f\"  tracking: max error {s['controllers']['ehgo']['max_error_m']:.4f} m\")"
fi
