#!/usr/bin/env bash
# The Fast DDS XML profiles of deploy/dds across network namespaces, with tandem-netns-probe standing in
# for the four processes (one namespace each, multicast dropped, optional random loss):
#   - the templates are well-formed and the secure ones in sync (make_profiles.sh --check);
#   - shm.xml: two participants of one host talk; a participant in another namespace is not seen;
#   - unicast (initial peers from a hosts file) and discovery_server (fast-discovery-server): all four
#     participants match and every stream arrives, with 0 % and with LOSS % loss, and nothing tried
#     multicast (the nftables counters stay at 0);
#   - a participant killed with SIGKILL is reported lost by the others within 2 s (lease 1.0 s);
#   - two discovery servers: one aborts (SIGABRT) while the participants discover each other, and every stream
#     still arrives through the other; a server that dies on its own fails its check naming how it died.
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
hosts2="$work/hosts2"   # two discovery servers, ids 0 and 1, on hosts 1 and 2
netns_hosts_file "$hosts2" "1 2" 11811
"$mkp" discovery_server --hosts "$hosts2" -o "$work/ds2.xml"
"$mkp" server --hosts "$hosts2" --id 0 -o "$work/ds2_server0.xml"
"$mkp" server --hosts "$hosts2" --id 1 -o "$work/ds2_server1.xml"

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

# start_server I NAME PROFILE: fast-discovery-server in host I, returns once it says it runs (bounded); PID in SRV.
start_server() {
  netns_spawn "$1" "$work/$2.log" fast-discovery-server -x "$3"
  SRV=$NETNS_PID
  for _ in $(seq 1 100); do
    grep -q "### Server is running ###" "$work/$2.log" 2>/dev/null && return 0
    kill -0 "$SRV" 2>/dev/null || break
    sleep 0.1
  done
  echo "  discovery server $2 did not start: $(tail -5 "$work/$2.log" | tr '\n' ' ')"
  return 1
}
# stop_server NAME PID: 0 if the server still ran (it is stopped); else says how it died, with its last output.
# (Debian's Fast DDS keeps its assertions: a failed one aborts the server, and its output names it.)
stop_server() {
  local name=$1 pid=$2 s
  if kill -0 "$pid" 2>/dev/null; then kill -TERM "$pid"; wait "$pid" 2>/dev/null; return 0; fi
  wait "$pid"; s=$?
  echo "  discovery server $name died during the check (exit $s$([ "$s" -gt 128 ] && echo ", SIG$(kill -l $((s - 128)))")): $(tail -5 "$work/$name.log" | tr '\n' ' ')"
  return 1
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
  check "discovery server, $pct % loss: the server starts" start_server 1 "server$pct" "$work/ds_server.xml"
  srv=$SRV
  check "discovery server, $pct % loss: four participants, every stream arrives" four_probes "ds$pct" "$work/ds.xml"
  check "discovery server, $pct % loss: the server ran to the end" stop_server "server$pct" "$srv"
done
drops=0
for i in 1 2 3 4; do drops=$((drops + $(netns_multicast_drops "$i"))); done
check "no multicast sent or expected (dropped multicast packets: $drops)" [ "$drops" = 0 ]
lost=0
for i in 1 2 3 4; do lost=$((lost + $(netns_loss_drops "$i"))); done
[ "$loss" = 0 ] || check "the loss filter did drop packets ($lost)" [ "$lost" -gt 0 ]

# ---- lost peer detection (with the loss still on)
check "unicast, $loss % loss: SIGKILLed participant reported lost within 2 s" kill_detect kuc "$work/unicast.xml"
check "discovery server, $loss % loss: the server starts" start_server 1 server-k "$work/ds_server.xml"
srv=$SRV
check "discovery server, $loss % loss: SIGKILLed participant reported lost within 2 s" kill_detect kds "$work/ds.xml"
check "discovery server, $loss % loss: the server ran to the end" stop_server server-k "$srv"

# ---- two discovery servers, one of them aborting while the participants discover each other (with the loss on).
# A single server that dies then leaves endpoints unmatched, even restarted 0.3 s later (measured: 6 of 9 rounds
# had a stream that never arrived in 8 or 15 s); with a second server every stream arrives.
ds_abort() {
  local i n s0 s1 ok=0
  start_server 1 ds2-s0 "$work/ds2_server0.xml" || return 1
  s0=$SRV
  start_server 2 ds2-s1 "$work/ds2_server1.xml" || { kill -TERM "$s0"; wait "$s0"; return 1; }
  s1=$SRV
  for i in 1 2 3 4; do
    # shellcheck disable=SC2086
    spawn_probe "$i" "dsx-h$i" "$work/ds2.xml" ${topics[$i]} --min-recv 40 --duration 8
  done
  # Abort server 0 once every participant has met a server (bounded): discovery is then under way.
  for _ in $(seq 1 100); do
    n=0
    for i in 1 2 3 4; do grep -q "peer event=discovered name=.* guid=44\.53\.0" "$work/dsx-h$i.log" 2>/dev/null && n=$((n + 1)); done
    [ "$n" = 4 ] && break
    sleep 0.05
  done
  kill -ABRT "$s0"; wait "$s0" 2>/dev/null || true
  echo "  server 0 aborted once $n of 4 participants had met a server"
  for i in 1 2 3 4; do
    wait "${P[$i]}" || { ok=1; echo "  ds_abort: probe of host $i missed a stream"; grep -E "recv topic" "$work/dsx-h$i.log" | sed 's/^/    /'; }
  done
  stop_server ds2-s1 "$s1" || ok=1
  return $ok
}
check "two discovery servers, $loss % loss: server 0 aborts during discovery, every stream still arrives" ds_abort

if [ $fails -gt 0 ]; then echo "test_profiles: $fails check(s) failed (logs: $work, kept)"; trap netns_teardown EXIT; exit 1; fi
echo "test_profiles: all checks passed"
