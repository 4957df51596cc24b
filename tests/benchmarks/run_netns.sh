#!/usr/bin/env bash
# The bare step barrier beside the distributed lockstep paper run, across network namespaces:
#   tests/benchmarks/run_netns.sh [BIN_DIR] [--repeat N] [--setups "plain loss5 secure"] [--placement launch|none]
# Four namespaces on a bridge, one per role (ground station / recorder, cable sim / replier, base, tool), unicast
# UDP with the deploy/dds/unicast.xml profile made from the hosts file, multicast dropped: the set-up, profiles
# and CPU placement of tests/netns/test_paper_netns.sh (tests/netns/lib.sh). For each set-up
#   plain   0 % loss
#   loss5   5 % random loss on every link (nftables)
#   secure  0 % loss, DDS-Security (deploy/security/make_security.sh material, given with --security-dir)
# and each repetition: tandem-barrier (base, tool, replier, RELIABLE recorder; 10 000 steps), then the paper
# scenario in lockstep (10 000 steps, deploy/launch_hosts.sh through the namespaces). Prints steps/s of each
# run, excluding start-up and discovery (the replier's count for the barrier, the tool's for the lockstep run),
# the medians and the ratio, and the machine. A benchmark, not a test: it fails only if a run fails.
# Needs root (namespaces); every address exists only inside the namespaces it makes and removes.
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
# shellcheck source=../netns/lib.sh
. "$repo/tests/netns/lib.sh"

bin="$repo/build/bin" repeat=3 setups="plain loss5 secure" placement=launch steps=10000
while [ $# -gt 0 ]; do
  case "$1" in
    --repeat) repeat=$2; shift 2 ;;
    --setups) setups=$2; shift 2 ;;
    --placement) placement=$2; shift 2 ;;
    -h|--help) sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "run_netns: unknown option $1" >&2; exit 2 ;;
    *) bin=$1; shift ;;
  esac
done
bin=$(cd "$bin" && pwd) || exit 2
for e in tandem-barrier tandem-sim tandem-base-uav tandem-tool-uav tandem-cable-sim tandem-ground-station; do
  [ -x "$bin/$e" ] || { echo "run_netns: $bin/$e not built" >&2; exit 2; }
done
case "$placement" in launch|none) ;; *) echo "run_netns: --placement launch or none" >&2; exit 2 ;; esac
netns_require || exit $?

work=$(mktemp -d "/tmp/tandem-bench-netns-$$-XXXX")
netns_setup 4
trap 'netns_teardown; rm -rf "$work"' EXIT
median() { sort -g | awk '{a[NR]=$1} END {if (NR == 0) print "nan"; else print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }

hosts="$work/hosts"
netns_hosts_file "$hosts"
"$repo/deploy/dds/make_profiles.sh" unicast --hosts "$hosts" -o "$work/unicast.xml" || exit 1
"$repo/deploy/security/make_security.sh" "$work/sec" >"$work/make_security.log" 2>&1 || { cat "$work/make_security.log"; exit 1; }
# The remote shell of launch_hosts.sh, and how the barrier's roles are started: HOST CMD...
shell=(ip netns exec)
remote_shell='ip netns exec {host}'
if [ $placement = launch ]; then
  netns_placement_shell "$work/netns-shell" 1
  shell=("$work/netns-shell")
  remote_shell="$work/netns-shell {host}"
fi
"$bin/tandem-sim" "$repo/deploy/scenarios/paper.yaml" --out "$work/ref" >"$work/sim.log" 2>&1 || { cat "$work/sim.log"; exit 1; }

domain=$(( $$ % 100 + 100 ))   # a fresh domain per run (the namespaces are private anyway)
failures=0

barrier_once() {  # DOMAIN SECURE_ARGS... -> prints "steps/s recorder-cable-samples"
  local d=$1 pids=() r out="$work/barrier-$1"; shift
  local common=(--steps "$steps" --domain "$d" --dds-profile "$work/unicast.xml" "$@")
  mkdir -p "$out"
  "${shell[@]}" "$(netns_host 1)" timeout 150 "$bin/tandem-barrier" --role recorder "${common[@]}" >"$out/recorder.out" 2>&1 &
  pids+=($!)
  "${shell[@]}" "$(netns_host 3)" timeout 150 "$bin/tandem-barrier" --role base "${common[@]}" >"$out/base.out" 2>&1 & pids+=($!)
  "${shell[@]}" "$(netns_host 4)" timeout 150 "$bin/tandem-barrier" --role tool "${common[@]}" >"$out/tool.out" 2>&1 & pids+=($!)
  "${shell[@]}" "$(netns_host 2)" timeout 150 "$bin/tandem-barrier" --role replier "${common[@]}" >"$out/replier.out" 2>&1
  local s=$?
  for r in "${pids[@]}"; do wait "$r"; done
  r=$(sed -n 's/.*= \([0-9.]*\) steps\/s.*/\1/p' "$out/replier.out")
  if [ $s != 0 ] || [ -z "$r" ]; then
    echo "barrier failed (replier status $s): $(tail -n 2 "$out"/*.out | tr '\n' ' ')" >&2; return 1
  fi
  echo "$r $(sed -n 's/.*samples, \([0-9]*\) cable steps.*/\1/p' "$out/recorder.out")"
}

lockstep_once() {  # DOMAIN LAUNCH_HOSTS_ARGS... -> prints "tool-steps/s longest-step-wait-ms"
  local d=$1 run="$work/run-$1"; shift
  "$repo/deploy/launch_hosts.sh" --hosts "$hosts" --scenario "$repo/deploy/scenarios/paper.yaml" --mode lockstep \
    --domain "$d" --profile unicast --remote-shell "$remote_shell" --bin-dir "$bin" --out "$run" --timeout 300 "$@" \
    >"$run.log" 2>&1 || { echo "lockstep run failed: $(tail -n 3 "$run.log" | tr '\n' ' ')" >&2; return 1; }
  cmp -s "$work/ref/tool.csv" "$run/tool.csv" || { echo "lockstep run: tool.csv differs from the in-process run" >&2; return 1; }
  sed -n 's/.*done: [0-9]* steps in [0-9.]* s (\([0-9]*\) steps\/s); longest step wait \([0-9.]*\) ms.*/\1 \2/p' \
    "$run/logs/tandem-tool-uav.log"
}

cpu=$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -1)
echo "machine: $(nproc) CPUs, $cpu, Linux $(uname -r); load average $(cut -d' ' -f1-3 /proc/loadavg) at the start"
echo "set-up: 4 namespaces, unicast UDP, placement $placement, $steps steps, $repeat repetition(s)"
summary=()
for setup in $setups; do
  loss=0 barrier_args=() launch_args=()
  case "$setup" in
    plain) ;;
    loss5) loss=5 ;;
    secure) barrier_args=(--security-dir "$work/sec"); launch_args=(--security-dir "$work/sec") ;;
    *) echo "run_netns: unknown set-up $setup (plain, loss5, secure)" >&2; exit 2 ;;
  esac
  for i in 1 2 3 4; do netns_loss "$i" "$loss"; done
  : >"$work/$setup.barrier"; : >"$work/$setup.lockstep"
  echo "$setup (loss $loss %$([ "$setup" = secure ] && echo ', DDS-Security')):"
  for rep in $(seq "$repeat"); do
    domain=$((domain + 2))
    if b=$(barrier_once "$domain" "${barrier_args[@]}"); then
      read -r bs bc <<<"$b"
      echo "  barrier   $bs steps/s (the recorder got ${bc:-?} of the $steps cable steps)"
      echo "$bs" >>"$work/$setup.barrier"
    else failures=$((failures + 1)); fi
    if l=$(lockstep_once $((domain + 1)) "${launch_args[@]}"); then
      read -r ls lw <<<"$l"
      echo "  lockstep  $ls steps/s (longest wait for one step $lw ms)"
      echo "$ls" >>"$work/$setup.lockstep"
    else failures=$((failures + 1)); fi
  done
  mb=$(median <"$work/$setup.barrier"); ml=$(median <"$work/$setup.lockstep")
  summary+=("$(awk -v s="$setup" -v b="$mb" -v l="$ml" -v nb="$(wc -l <"$work/$setup.barrier")" \
                   -v nl="$(wc -l <"$work/$setup.lockstep")" 'BEGIN {
    printf "  %-7s barrier %6.0f steps/s (%d runs), lockstep %6.0f steps/s (%d runs): %.0f %% of the barrier",
           s, b, nb, l, nl, (b > 0 ? 100 * l / b : 0) }')")
done
echo "medians:"
printf '%s\n' "${summary[@]}"
echo "load average $(cut -d' ' -f1-3 /proc/loadavg) at the end"
[ $failures = 0 ] || { echo "run_netns: $failures run(s) failed" >&2; exit 1; }
