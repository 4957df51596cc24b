#!/usr/bin/env bash
# The Fast DDS XML profiles of deploy/dds across network namespaces, with tandem-netns-probe standing in
# for the four processes (one namespace each, multicast dropped, optional random loss):
#   - the templates are well-formed and the secure ones in sync (make_profiles.sh --check);
#   - shm.xml: two participants of one host talk; a participant in another namespace is not seen;
#   - unicast (initial peers from a hosts file) and discovery_server (fast-discovery-server): all four
#     participants match and every stream arrives, with 0 % and with LOSS % loss, and nothing tried
#     multicast (the nftables counters stay at 0);
#   - a participant killed with SIGKILL is reported lost by the others within 2 s (lease 1.0 s).
# Usage: tests/netns/test_profiles.sh [PROBE] [LOSS]   (defaults: $TANDEM_PROBE, 5)
# Needs root. Exit 77 (skipped) without network namespaces.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
# shellcheck source=lib.sh
. "$here/lib.sh"
netns_require || exit $?
probe=${1:-${TANDEM_PROBE:-}}
loss=${2:-5}
[ -x "$probe" ] || { echo "test_profiles: give the path of tandem-netns-probe (argument or TANDEM_PROBE)"; exit 2; }
mkp="$repo/deploy/dds/make_profiles.sh"

work=$(mktemp -d "/tmp/tandem-profiles-$$-XXXX")
cleanup() { netns_teardown; rm -rf "$work"; }
netns_setup 4
trap cleanup EXIT
domain=$(( $$ % 200 + 10 ))

check "profile templates well-formed and in sync" "$mkp" --check

hosts="$work/hosts"
netns_hosts_file "$hosts" 1 11811
"$mkp" unicast --hosts "$hosts" -o "$work/unicast.xml"
"$mkp" discovery_server --hosts "$hosts" -o "$work/ds.xml"
"$mkp" server --hosts "$hosts" -o "$work/ds_server.xml"

t=tandem
declare -a topics
topics[1]="--pub $t/disturbance_command --sub $t/vehicle_state/base_uav --sub $t/vehicle_state/tool_uav --sub $t/cable_state"
topics[2]="--pub $t/cable_state --sub $t/vehicle_state/base_uav --sub $t/vehicle_state/tool_uav"
topics[3]="--pub $t/vehicle_state/base_uav --sub $t/disturbance_command --sub $t/cable_state"
topics[4]="--pub $t/vehicle_state/tool_uav --sub $t/cable_state --sub $t/vehicle_state/base_uav"

# spawn_probe I NAME PROFILE ARGS... -> background probe in host I, log $work/NAME.log, PID in P[I]
declare -a P
spawn_probe() {
  local i=$1 name=$2 xml=$3; shift 3
  netns_spawn "$i" "$work/$name.log" "$probe" --name "$name" --dds-profile "$xml" --domain "$domain" "$@"
  P[$i]=$NETNS_PID
}

# Four probes, one per host, for 8 s: each must receive 40 samples (of 400 sent) of every stream it reads.
# (A fixed duration, not "stop when served": a participant that leaves early starves a late matcher.)
four_probes() {  # LABEL PROFILE
  local label=$1 xml=$2 i s ok=1
  for i in 1 2 3 4; do
    # shellcheck disable=SC2086
    spawn_probe "$i" "$label-h$i" "$xml" ${topics[$i]} --min-recv 40 --duration 8
  done
  for i in 1 2 3 4; do
    set +e; wait "${P[$i]}"; s=$?; set -e
    [ "$s" = 0 ] || { ok=0; echo "  $label: probe of host $i exited $s"; grep -E "recv topic|error" "$work/$label-h$i.log" | sed 's/^/    /'; }
  done
  [ $ok = 1 ]
}

# A probe killed with SIGKILL: the others report it lost; prints the worst delay in ms.
kill_detect() {  # LABEL PROFILE -> 0 if every survivor saw the loss within 2000 ms
  local label=$1 xml=$2 i t_kill worst=0 d ok=1
  for i in 1 2 3 4; do
    # Each survivor ends when host 3's participant is lost (not at the first departure it sees).
    # shellcheck disable=SC2086
    spawn_probe "$i" "$label-h$i" "$xml" ${topics[$i]} --duration 25 --exit-when-lost "$label-h3"
  done
  # Wait (up to 15 s) until every host sees the three others, then kill host 3's probe.
  for _ in $(seq 1 150); do
    all=1
    for i in 1 2 3 4; do
      [ "$(grep -c "peer event=discovered name=$label-" "$work/$label-h$i.log" 2>/dev/null)" -ge 3 ] || all=0
    done
    [ $all = 1 ] && break; sleep 0.1
  done
  sleep 0.5
  t_kill=$(date +%s%3N)
  kill -KILL "${P[3]}"
  for i in 1 2 4; do wait "${P[$i]}" || true; done
  wait "${P[3]}" 2>/dev/null || true
  for i in 1 2 4; do
    d=$(awk -v k="$t_kill" '/peer event=lost .*name='"$label"'-h3/ { for (j=1;j<=NF;j++) if ($j ~ /^epoch_ms=/) { print substr($j,10)-k; exit } }' "$work/$label-h$i.log")
    if [ -z "$d" ]; then echo "  $label: host $i never reported the loss"; ok=0; continue; fi
    [ "$d" -gt "$worst" ] && worst=$d
  done
  echo "  $label: lost peer detected after at most ${worst} ms"
  [ $ok = 1 ] && [ "$worst" -le 2000 ]
}

# ---- shared memory
spawn_probe 1 shm-a "$repo/deploy/dds/shm.xml" --pub x --sub y --until-recv 20 --duration 10
pa=${P[1]}
spawn_probe 1 shm-b "$repo/deploy/dds/shm.xml" --pub y --sub x --until-recv 20 --duration 10
pb=${P[1]}
spawn_probe 2 shm-c "$repo/deploy/dds/shm.xml" --sub x --duration 3
pc=${P[2]}
set +e; wait "$pa"; sa=$?; wait "$pb"; sb=$?; wait "$pc"; set -e
check "shm: two participants of one host exchange samples" [ "$sa$sb" = 00 ]
check "shm: a participant in another namespace is not reached" \
  bash -c "grep -q 'recv topic=x count=0 ' '$work/shm-c.log'"
rm -f /dev/shm/fastrtps_* 2>/dev/null || true   # (none expected: clean exits)

# ---- unicast and discovery server, without and with loss
for pct in 0 "$loss"; do
  for i in 1 2 3 4; do netns_loss "$i" "$pct"; done
  check "unicast, $pct % loss: four participants, every stream arrives" four_probes "uc$pct" "$work/unicast.xml"
  netns_spawn 1 "$work/server$pct.log" fast-discovery-server -x "$work/ds_server.xml"
  srv=$NETNS_PID
  sleep 0.5
  check "discovery server, $pct % loss: four participants, every stream arrives" four_probes "ds$pct" "$work/ds.xml"
  kill -TERM "$srv"; wait "$srv" || true
done
drops=0
for i in 1 2 3 4; do drops=$((drops + $(netns_multicast_drops "$i"))); done
check "no multicast sent or expected (dropped multicast packets: $drops)" [ "$drops" = 0 ]
lost=0
for i in 1 2 3 4; do lost=$((lost + $(netns_loss_drops "$i"))); done
[ "$loss" = 0 ] || check "the loss filter did drop packets ($lost)" [ "$lost" -gt 0 ]

# ---- lost peer detection (with the loss still on)
check "unicast, $loss % loss: SIGKILLed participant reported lost within 2 s" kill_detect kuc "$work/unicast.xml"
netns_spawn 1 "$work/server-k.log" fast-discovery-server -x "$work/ds_server.xml"
srv=$NETNS_PID
sleep 0.5
check "discovery server, $loss % loss: SIGKILLed participant reported lost within 2 s" kill_detect kds "$work/ds.xml"
kill -TERM "$srv"; wait "$srv" || true

if [ $fails -gt 0 ]; then echo "test_profiles: $fails check(s) failed (logs: $work, kept)"; trap netns_teardown EXIT; exit 1; fi
echo "test_profiles: all checks passed"
