#!/usr/bin/env bash
# The paper's scenario in lockstep across four network namespaces (one per process, multicast dropped),
# started by deploy/launch_hosts.sh through `ip netns exec {host}`: its tool.csv must be byte-identical to
# the in-process run (tandem-sim), with or without random packet loss, with or without DDS-Security.
#
# Usage: tests/netns/test_paper_netns.sh [--loss PCT] [--secure] [--profile unicast|discovery_server]
#                                        [--bin DIR] [--scenario FILE] [--max-wall S] [--keep]
#   --loss PCT      random loss on every link (nftables), default 0
#   --secure        DDS-Security (material made by the test)
#   --security-via flag|profile   how the processes get it: "--security-dir" (flag, default) or the
#                   secure XML profile (profile: works with executables that do not take --security-dir)
#   --policy FILE   access policy for make_security.sh (default deploy/security/policy.conf)
#   --intruders     (with --secure) three intruders named like the ground station publish disturbance
#                   commands during the run from the cable's namespace: no credentials, another CA's
#                   certificate, a valid certificate without permission. The base's motion (base.csv) and
#                   tool.csv must be unchanged, the base's log must show the failed authentications, and the
#                   unpermitted writer must be refused.
#   --max-step-ms MS  fail if the tool waited longer than MS for one step (multi-second stall; default 1000)
#   --max-wall S    fail if the distributed run takes longer than S seconds (stall detector; default 300)
#   --placement launch|none  launch (default): the CPU placement of deploy/launch.sh, ground station on CPUs
#                   0..n-2, the three stepping participants on the last one (tests/netns/lib.sh,
#                   netns_placement_shell: on a 2-core machine the SCHED_FIFO participants starve an unplaced
#                   ground station, which separate hosts never do); none: the scheduler's choice
#   --keep          keep the work folder (run folder, logs)
# Needs root and the four executables (default build/bin); exit 77 (skipped) without them or without netns.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
# shellcheck source=lib.sh
. "$here/lib.sh"

placement=launch max_step_ms=1000 loss=0 secure=0 intruders=0 via=flag policy="" profile=unicast bin="$repo/build/bin" scenario="$repo/deploy/scenarios/paper.yaml" max_wall=300 keep=0
while [ $# -gt 0 ]; do
  case "$1" in
    --loss) loss=$2; shift 2 ;;
    --secure) secure=1; shift ;;
    --intruders) intruders=1; shift ;;
    --max-step-ms) max_step_ms=$2; shift 2 ;;
    --security-via) via=$2; shift 2 ;;
    --policy) policy=$2; shift 2 ;;
    --profile) profile=$2; shift 2 ;;
    --bin) bin=$2; shift 2 ;;
    --scenario) scenario=$2; shift 2 ;;
    --max-wall) max_wall=$2; shift 2 ;;
    --placement) placement=$2; shift 2 ;;
    --keep) keep=1; shift ;;
    *) echo "test_paper_netns: unknown argument $1"; exit 2 ;;
  esac
done
case "$placement" in launch|none) ;; *) echo "test_paper_netns: --placement launch or none"; exit 2 ;; esac
bin=$(cd "$bin" 2>/dev/null && pwd || echo "$bin")  # launch_hosts.sh runs the processes from their run folder
for e in tandem-sim tandem-base-uav tandem-tool-uav tandem-cable-sim tandem-ground-station; do
  [ -x "$bin/$e" ] || { echo "test_paper_netns: $bin/$e not built: skipped"; exit 77; }
done
netns_require || exit $?

work=$(mktemp -d "/tmp/tandem-paper-netns-$$-XXXX")
cleanup() { netns_teardown; [ $keep = 1 ] && echo "kept $work" || rm -rf "$work"; }
netns_setup 4 --loss "$loss"
trap cleanup EXIT

hosts="$work/hosts"
netns_hosts_file "$hosts" 1
extra=()
if [ $secure = 1 ]; then
  "$repo/deploy/security/make_security.sh" ${policy:+--policy "$policy"} "$work/sec" intruder >"$work/make_security.log" 2>&1
  extra+=(--security-dir "$work/sec" --security-via "$via")
fi
[ $intruders = 0 ] || [ $secure = 1 ] || { echo "test_paper_netns: --intruders needs --secure"; exit 2; }
remote_shell='ip netns exec {host}'
if [ $placement = launch ]; then
  netns_placement_shell "$work/netns-shell" 1   # host 1: the ground station
  remote_shell="$work/netns-shell {host}"
fi

"$bin/tandem-sim" "$scenario" --out "$work/ref" >"$work/sim.log" 2>&1 || { echo "tandem-sim failed"; cat "$work/sim.log"; exit 1; }

domain=$(( $$ % 200 + 10 ))
intruder_pids=()
if [ $intruders = 1 ]; then
  probe="$bin/tandem-netns-probe"
  [ -x "$probe" ] || probe=$(find "$bin/.." -name tandem-netns-probe -type f -perm -u+x | head -1)
  [ -x "$probe" ] || { echo "test_paper_netns: tandem-netns-probe not built: skipped"; exit 77; }
  "$repo/deploy/security/make_security.sh" "$work/other" intruder=ground_station >>"$work/make_security.log" 2>&1
  "$repo/deploy/dds/make_profiles.sh" unicast --hosts "$hosts" -o "$work/intruder.xml"
  dist=tandem/disturbance_command
  common=(--name tandem-ground-station --dds-profile "$work/intruder.xml" --domain "$domain" --pub "$dist"
          --duration "$max_wall" --log-warnings)
  netns_spawn 2 "$work/i-none.log" "$probe" "${common[@]}"; intruder_pids+=("$NETNS_PID")
  netns_spawn 2 "$work/i-otherca.log" "$probe" --role ground_station --security-dir "$work/other" "${common[@]}"
  intruder_pids+=("$NETNS_PID")
  netns_spawn 2 "$work/i-noperm.log" "$probe" --role intruder --security-dir "$work/sec" "${common[@]}"
  intruder_pids+=("$NETNS_PID")
fi
t0=$(date +%s%N)
set +e
"$repo/deploy/launch_hosts.sh" --hosts "$hosts" --scenario "$scenario" --mode lockstep --domain "$domain" \
  --profile "$profile" --remote-shell "$remote_shell" --bin-dir "$bin" --out "$work/run" \
  --timeout "$max_wall" "${extra[@]}" >"$work/launch.log" 2>&1
s=$?
set -e
wall_ms=$(( ($(date +%s%N) - t0) / 1000000 ))
for p in "${intruder_pids[@]}"; do kill "$p" 2>/dev/null || true; wait "$p" 2>/dev/null || true; done
label="profile $profile, loss $loss %, placement $placement"
[ $secure = 0 ] || label+=", secure ($via)"
dropped=0
for i in 1 2 3 4; do dropped=$((dropped + $(netns_loss_drops "$i"))); done
steps=$( (grep -c . "$work/run/tool.csv" 2>/dev/null || echo 1) | awk '{print $1 - 1}')
echo "test_paper_netns ($label): launcher status $s, wall time ${wall_ms} ms, $steps steps" \
     "($(awk -v n="$steps" -v ms="$wall_ms" 'BEGIN { printf "%.0f", (ms > 0 ? n * 1000 / ms : 0) }') steps/s" \
     "including start-up), $dropped packets dropped by the loss filters"

fail=0
[ "$s" = 0 ] || { echo "FAIL - the run failed (status $s)"; fail=1; }
if [ -f "$work/run/tool.csv" ] && cmp -s "$work/ref/tool.csv" "$work/run/tool.csv"; then
  echo "ok   - tool.csv identical to the in-process run ($(wc -l <"$work/run/tool.csv") lines)"
else
  echo "FAIL - tool.csv differs from the in-process run (or is missing)"; fail=1
fi
longest=$(sed -n 's/.*longest step wait \([0-9.]*\) ms.*/\1/p' "$work/run/logs/tandem-tool-uav.log" 2>/dev/null | tail -1)
if [ -n "$longest" ] && awk -v l="$longest" -v m="$max_step_ms" 'BEGIN { exit !(l <= m) }'; then
  echo "ok   - no stall: the longest wait for one step was $longest ms (limit $max_step_ms ms)"
else
  echo "FAIL - stall: the longest wait for one step was ${longest:-unknown} ms (limit $max_step_ms ms)"; fail=1
fi
if [ $intruders = 1 ]; then
  if cmp -s "$work/ref/base.csv" "$work/run/base.csv"; then echo "ok   - intruders: base.csv (the base's motion) unchanged"
  else echo "FAIL - intruders: base.csv differs from the in-process run"; fail=1; fi
  # Which participants see an intruder depends on the initial peers it reaches (participant ids per host):
  # the intrusion must be visible in at least one participant's log.
  n_auth=$(cat "$work"/run/logs/*.log | grep -c "failed authentication" || true)
  if [ "${n_auth:-0}" -gt 0 ]; then
    echo "ok   - intruders: $n_auth failed authentication(s) logged ($(grep -c "failed authentication" "$work"/run/logs/*.log | tr '\n' ' '))"
  else echo "FAIL - intruders: no failed authentication in the participants' logs"; fail=1; fi
  if grep -q "writer topic=$dist status=denied" "$work/i-noperm.log"; then
    echo "ok   - intruders: the writer of the certificate without permission was refused"
  else echo "FAIL - intruders: the unpermitted intruder's writer was not refused"; fail=1; fi
  for i in none otherca; do
    if grep -q "match kind=writer topic=$dist current=[1-9]" "$work/i-$i.log"; then
      echo "FAIL - intruder ($i) matched a reader"; fail=1
    else echo "ok   - intruder ($i) never matched a reader"; fi
  done
fi
[ "$wall_ms" -le $((max_wall * 1000)) ] || { echo "FAIL - slower than --max-wall $max_wall s"; fail=1; }
if [ $fail = 1 ]; then
  echo "--- launcher output"; cat "$work/launch.log"
  for f in "$work"/run/logs/*.out; do echo "--- $f"; tail -20 "$f"; done
  keep=1
  exit 1
fi
