#!/usr/bin/env bash
# The host's scheduling latency beside a real-time run's deadline misses, on the same CPUs in the same session:
#   tests/benchmarks/run_realtime_latency.sh [BIN_DIR] [--scenario FILE] [--repeat N] [--domain D]
# For each of N rounds: cyclictest alone for 10 s (one SCHED_FIFO thread per CPU at the participants' priority 20,
# a 1 ms period: Debian rt-tests), then the real-time run of FILE (default deploy/scenarios/paper3d.yaml) through
# deploy/launch.sh with the same cyclictest beside it for the run's length. Prints cyclictest's min / avg / max
# wake-up latency per CPU and its wake-ups later than 1 ms (a period), and each participant's deadline misses.
set -u
repo=$(cd "$(dirname "$0")/../.." && pwd)
bin="$repo/build/bin" repeat=3 domain=209 scenario="$repo/deploy/scenarios/paper3d.yaml"
while [ $# -gt 0 ]; do
  case $1 in
    --repeat) repeat=$2; shift 2 ;;
    --scenario) scenario=$(realpath "$2"); shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    -h|--help) sed -n '2,7p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) bin=$1; shift ;;
  esac
done
command -v cyclictest >/dev/null || { echo "cyclictest not found (apt-get install -y rt-tests)" >&2; exit 2; }
work=$(mktemp -d /tmp/tandem-rtlat-XXXXXX)
trap 'rm -rf "$work"' EXIT
ncpu=$(nproc)
duration=$(sed -n 's/^duration_s: *//p' "$scenario")
# cyclictest FILE SECONDS: one thread per CPU, 1 ms period, histogram to 10 ms; prints one line per CPU.
latency() {
  cyclictest -m -q -p 20 --policy=fifo -i 1000 -d 0 -t "$ncpu" -a "0-$((ncpu - 1))" -D "$2" -h 10000 >"$1" 2>&1
  python3 - "$1" <<'PY'
import sys
late, hist = {}, []
for line in open(sys.argv[1]):
    if line.startswith("#") or not line.strip():
        if line.startswith("# Min Latencies:"): mins = line.split()[3:]
        if line.startswith("# Avg Latencies:"): avgs = line.split()[3:]
        if line.startswith("# Max Latencies:"): maxs = line.split()[3:]
        if line.startswith("# Histogram Overflows:"): over = line.split()[3:]
        continue
    f = line.split()
    if f[0].isdigit(): hist.append([int(x) for x in f])
for c in range(len(mins)):
    n = sum(h[c + 1] for h in hist)
    over1 = sum(h[c + 1] for h in hist if h[0] > 1000) + int(over[c])
    print(f"    CPU {c}: latency min {int(mins[c])} us, avg {int(avgs[c])} us, max {int(maxs[c])} us; "
          f"{over1} of {n} wake-ups later than 1 ms ({100 * over1 / max(n, 1):.3f} %)")
PY
}
echo "$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $ncpu CPUs, Linux $(uname -r); load average $(cut -d' ' -f1-3 /proc/loadavg)"
for i in $(seq "$repeat"); do
  echo "round $i: cyclictest alone, 10 s:"
  latency "$work/alone$i" 10
  echo "round $i: real-time run of $(basename "$scenario") (${duration} s) with cyclictest beside it:"
  out="$work/rt$i"
  latency "$work/beside$i" "$(python3 -c "import math; print(math.ceil($duration) + 2)")" >"$work/beside$i.txt" &
  lat=$!
  TANDEM_BIN_DIR="$bin" timeout 120 "$repo/deploy/launch.sh" "$scenario" --mode realtime --domain "$domain" \
    --out "$out" </dev/null >"$out.log" 2>&1
  status=$?
  wait "$lat"
  cat "$work/beside$i.txt"
  [ -f "$out/summary.json" ] || { echo "  run failed ($status): $(tail -3 "$out.log")"; continue; }
  python3 -c "
import json; s=json.load(open('$out/summary.json'))
print(f\"  run: completed {s['completed']}, alarms {len(s['alarms'])}, max error {s['controllers'][s['controller']]['max_error_m'] if 'controller' in s else list(s['controllers'].values())[0]['max_error_m']:.4f} m\")
for n,p in s['participants'].items():
    print(f\"    {n}: deadline misses {p['deadline_misses']}/{p['ticks']} ({100*p['deadline_miss_ratio']:.3f} %, worst {p['max_overrun_s']*1e3:.1f} ms late), sample age mean {p['mean_sample_age_s']*1e3:.3f} ms, max {p['max_sample_age_s']*1e3:.1f} ms\")"
done
