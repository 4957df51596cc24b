# shellcheck shell=bash
# Network-namespace harness for the multi-host tests (source it; needs root, iproute2, nftables).
#
#   netns_setup N [--loss PCT] [--allow-multicast]
#       makes N "hosts": namespaces ${NETNS_PREFIX}h1..hN, each with one veth into a bridge that lives in
#       its own namespace ${NETNS_PREFIX}br; host i has address ${NETNS_SUBNET}.$((10+i))/24 and lo up.
#       Multicast is dropped inside every host (discovery must work without it) unless --allow-multicast.
#       --loss PCT: nftables inside each host drops PCT % of the IPv4 packets it receives, at random
#       (`numgen random mod 100 < PCT drop`; this kernel has no netem): every link loses PCT %.
#   netns_host I        -> namespace name of host I          netns_addr I -> its address
#   netns_exec I CMD... -> runs CMD inside host I
#   netns_spawn I LOG CMD... -> starts CMD inside host I in the background, output to LOG; its PID (the
#                       command's own, not a subshell's: safe to signal) is in NETNS_PID
#   netns_loss I PCT    -> changes the loss of host I (0 removes it)
#   netns_teardown      -> kills what still runs in the namespaces, deletes them (installed as EXIT trap)
#   netns_placement_shell FILE I -> writes FILE, a remote shell for deploy/launch_hosts.sh (--remote-shell
#                       "FILE {host}") that runs a command in a host's namespace with deploy/launch.sh's CPU
#                       placement: host I (the ground station's) on CPUs 0..n-2, every other host on the last CPU
#                       (no placement with one CPU or without taskset). See the function for why.
#
# Names carry the caller's PID ($$) so that parallel runs never collide; the addresses exist only inside the
# test's own namespaces. Everything is removed on exit, on failure and on Ctrl-C.

NETNS_PREFIX=${NETNS_PREFIX:-tdm$$}
NETNS_SUBNET=${NETNS_SUBNET:-10.77.$(( $$ % 250 + 1 ))}
NETNS_N=0
NETNS_CREATED=()
NETNS_BR="${NETNS_PREFIX}br"

netns_log() { echo "netns: $*" >&2; }

netns_require() {
  if [ "$(id -u)" -ne 0 ]; then netns_log "needs root (network namespaces)"; return 77; fi
  local c
  for c in ip nft; do
    command -v "$c" >/dev/null || { netns_log "missing $c (apt-get install iproute2 nftables)"; return 77; }
  done
  # Probe once: some containers forbid namespaces even to root.
  local t="${NETNS_PREFIX}probe"
  if ! ip netns add "$t" 2>/dev/null; then netns_log "cannot create network namespaces here"; return 77; fi
  ip netns del "$t"
}

netns_host() { echo "${NETNS_PREFIX}h$1"; }
netns_addr() { echo "${NETNS_SUBNET}.$((10 + $1))"; }
# check DESCRIPTION COMMAND...: runs COMMAND, prints "ok   - DESCRIPTION" or "FAIL - DESCRIPTION" and counts the
# failures in $fails (the tests exit non-zero when it is not 0).
fails=0
check() {
  local d=$1; shift
  if "$@"; then echo "ok   - $d"; else echo "FAIL - $d"; fails=$((fails + 1)); fi
}

# netns_hosts_file FILE ["DS_INDEX ..." [PORT]]: the hosts file of deploy/launch_hosts.sh for namespaces 1-4 (ground
# station, cable sim, base, tool), with a discovery server in each namespace DS_INDEX given (on PORT if given).
netns_hosts_file() {
  local f=$1 ds=${2:-} port=${3:-}
  {
    echo "ground_station    $(netns_host 1)  $(netns_addr 1)"
    echo "cable_sim         $(netns_host 2)  $(netns_addr 2)"
    echo "base_uav          $(netns_host 3)  $(netns_addr 3)"
    echo "tool_uav          $(netns_host 4)  $(netns_addr 4)"
    for d in $ds; do echo "discovery_server  $(netns_host "$d")  $(netns_addr "$d")${port:+  port=$port}"; done
  } >"$f"
}
netns_exec() { local i=$1; shift; ip netns exec "$(netns_host "$i")" "$@"; }
netns_spawn() {
  local ns log=$2
  ns=$(netns_host "$1"); shift 2
  # A simple command in the background: $! is the forked child, which `ip netns exec` replaces by CMD.
  ip netns exec "$ns" "$@" >"$log" 2>&1 &
  NETNS_PID=$!
}

netns_placement_shell() {
  local file=$1 gs_host cpus_gs="" cpus_nodes="" n
  gs_host=$(netns_host "$2")
  n=$(nproc 2>/dev/null || echo 1)
  if [ "$n" -ge 2 ] && command -v taskset >/dev/null; then cpus_gs="0-$((n - 2))" cpus_nodes="$((n - 1))"; fi
  # Namespaces share the machine's CPUs: the three stepping participants run at SCHED_FIFO, the ground station
  # does not. Unplaced on 2 cores, with other load beside them, the ground station gets too little CPU and falls
  # behind its RELIABLE streams; under loss the repairs it then needs (a heartbeat after every repaired sample,
  # each answered by a new NACK) grow faster than it drains them, and the vehicles' recorder window runs out.
  # Measured, 5 % loss and two busy loops at normal priority: unplaced 4 of 5 runs failed (15-25x the usual
  # traffic, 1.3-1.7 s stalls), placed 5 of 5 passed with the usual traffic. Separate hosts never share CPUs;
  # on one host deploy/launch.sh places them so, and the namespaces do the same.
  cat >"$file" <<EOF
#!/usr/bin/env bash
# Remote shell for launch_hosts.sh: HOST CMD... -> CMD in namespace HOST, placed as deploy/launch.sh places it.
h=\$1; shift
cpus=$cpus_nodes
[ "\$h" = "$gs_host" ] && cpus=$cpus_gs
if [ -n "\$cpus" ]; then exec ip netns exec "\$h" taskset -c "\$cpus" "\$@"; fi
exec ip netns exec "\$h" "\$@"
EOF
  chmod +x "$file"
}

netns_teardown() {
  local ns pid
  for ns in "${NETNS_CREATED[@]}"; do
    # Only the processes this test started live in its namespaces: stop them, then delete the namespace.
    for pid in $(ip netns pids "$ns" 2>/dev/null); do kill -TERM "$pid" 2>/dev/null || true; done
  done
  for ns in "${NETNS_CREATED[@]}"; do
    for _ in 1 2 3 4 5 6 7 8 9 10; do
      [ -z "$(ip netns pids "$ns" 2>/dev/null)" ] && break
      sleep 0.2
    done
    for pid in $(ip netns pids "$ns" 2>/dev/null); do kill -KILL "$pid" 2>/dev/null || true; done
    ip netns del "$ns" 2>/dev/null || true
  done
  NETNS_CREATED=()
}

netns_loss() {
  local i=$1 pct=$2 ns
  ns=$(netns_host "$i")
  ip netns exec "$ns" nft delete table inet tandem_loss 2>/dev/null || true
  [ "$pct" -gt 0 ] || return 0
  ip netns exec "$ns" nft -f - <<EOF
table inet tandem_loss {
  chain input {
    type filter hook input priority 0; policy accept;
    iif "lo" accept
    meta nfproto ipv4 numgen random mod 100 < $pct counter drop
  }
}
EOF
}

netns_setup() {
  local n=$1; shift
  local loss=0 allow_mc=0 i ns veth
  while [ $# -gt 0 ]; do
    case "$1" in
      --loss) loss=$2; shift 2 ;;
      --allow-multicast) allow_mc=1; shift ;;
      *) netns_log "netns_setup: unknown option $1"; return 1 ;;
    esac
  done
  trap netns_teardown EXIT
  trap 'exit 130' INT
  trap 'exit 143' TERM
  NETNS_N=$n
  ip netns add "$NETNS_BR"
  NETNS_CREATED+=("$NETNS_BR")
  ip -n "$NETNS_BR" link set lo up
  ip -n "$NETNS_BR" link add br0 type bridge
  # No IGMP snooping: the bridge floods multicast like a plain switch (multicast must still be unused).
  ip -n "$NETNS_BR" link set br0 type bridge mcast_snooping 0 2>/dev/null || true
  ip -n "$NETNS_BR" link set br0 up
  for i in $(seq 1 "$n"); do
    ns=$(netns_host "$i")
    veth="v${NETNS_PREFIX#tdm}h$i"   # <= 15 characters: v<pid>h<i>
    ip netns add "$ns"
    NETNS_CREATED+=("$ns")
    ip -n "$ns" link set lo up
    ip link add "$veth" netns "$NETNS_BR" type veth peer name eth0 netns "$ns"
    ip -n "$NETNS_BR" link set "$veth" master br0 up
    ip -n "$ns" addr add "$(netns_addr "$i")/24" dev eth0
    ip -n "$ns" link set eth0 up
    # A multicast route, so that a profile that still tried multicast would send it (and the filter below
    # would count and drop it) instead of failing with "network unreachable".
    ip -n "$ns" route add 224.0.0.0/4 dev eth0
    if [ $allow_mc = 0 ]; then
      ip netns exec "$ns" nft -f - <<EOF
table inet tandem_nomcast {
  chain output {
    type filter hook output priority 0; policy accept;
    ip daddr 224.0.0.0/4 meta l4proto udp counter drop
    ip daddr 224.0.0.0/4 drop
  }
  chain input {
    type filter hook input priority 0; policy accept;
    ip daddr 224.0.0.0/4 meta l4proto udp counter drop
    ip daddr 224.0.0.0/4 drop
  }
}
EOF
    fi
    if [ "$loss" -gt 0 ]; then netns_loss "$i" "$loss"; fi
  done
  netns_log "made $n hosts ${NETNS_PREFIX}h1..h$n on ${NETNS_SUBNET}.0/24 (loss ${loss} %, multicast $([ $allow_mc = 1 ] && echo allowed || echo dropped))"
}

# UDP multicast packets host I sent or received so far (dropped; RTPS discovery would be UDP): proves nobody
# relied on multicast. (The kernel's own IGMP/MLD reports are dropped too but not counted.)
netns_multicast_drops() {
  { netns_exec "$1" nft list table inet tandem_nomcast 2>/dev/null || true; } |
    awk '/udp counter/ {for (k=1;k<=NF;k++) if ($k=="packets") s+=$(k+1)} END {print s+0}'
}
# Packets dropped so far by the loss filter of host I.
netns_loss_drops() {
  { netns_exec "$1" nft list table inet tandem_loss 2>/dev/null || true; } |
    awk '/counter/ {for (k=1;k<=NF;k++) if ($k=="packets") s+=$(k+1)} END {print s+0}'
}
