#!/usr/bin/env bash
# DDS-Security material (deploy/security/make_security.sh) and the secure profiles, with tandem-netns-probe:
#   1. every role may create exactly the writers and readers deploy/security/policy.conf grants it, and a
#      writer outside its grant is refused (create_datawriter returns nullptr);
#   2. across namespaces (secure unicast profile, --security-dir and the secure XML profile both used), the
#      ground station's disturbance commands reach the base UAV;
#   3. intruders publishing disturbance commands reach nothing: no credentials; a certificate of another
#      CA claiming to be ground_station; a valid certificate without permission (its writer is refused);
#      a valid certificate with permissions signed by another CA (forged). The base receives samples
#      from the ground station only, and the intrusions it can see are in its log;
#   4. a packet capture on the bridge shows the payload marker in clear without security, never with it
#      (needs tshark; skipped otherwise).
# Usage: tests/netns/test_security.sh [PROBE]   (default: $TANDEM_PROBE). Needs root; exit 77 if no netns.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
# shellcheck source=lib.sh
. "$here/lib.sh"
netns_require || exit $?
probe=${1:-${TANDEM_PROBE:-}}
[ -x "$probe" ] || { echo "test_security: give the path of tandem-netns-probe (argument or TANDEM_PROBE)"; exit 2; }
mkp="$repo/deploy/dds/make_profiles.sh"
mks="$repo/deploy/security/make_security.sh"
policy="$repo/deploy/security/policy.conf"

work=$(mktemp -d "/tmp/tandem-security-$$-XXXX")
cleanup() { netns_teardown; rm -rf "$work"; }
netns_setup 4
trap cleanup EXIT
domain=$(( $$ % 200 + 10 ))

# ---- material: ours (+ a join-only intruder), another CA's, and a forged mix
sec="$work/sec"; other="$work/other"; forged="$work/forged"
"$mks" "$sec" intruder >"$work/mks.log" 2>&1
"$mks" "$other" intruder=ground_station >>"$work/mks.log" 2>&1
mkdir -p "$forged/intruder"
cp "$sec/identity_ca.pem" "$forged/"                            # identity: genuine (our CA)
cp "$other/permissions_ca.pem" "$other/governance.p7s" "$forged/" # permissions: signed by another CA
cp "$sec/intruder/cert.pem" "$sec/intruder/key.pem" "$forged/intruder/"
cp "$other/intruder/permissions.p7s" "$forged/intruder/"          # grants the ground station's rights
check "material made (CA, 4 roles + intruder)" test -s "$sec/ground_station/permissions.p7s"
check "no CA key outside private/" bash -c "! find '$sec' -name '*key*' ! -path '*/private/*' | grep -v '/key.pem$'"
check "private keys are 0600" bash -c "[ \"\$(stat -c %a '$sec/base_uav/key.pem')\" = 600 ]"

# ---- 1. grants, locally (shared memory, one namespace)
shm="$repo/deploy/dds/shm.xml"
grants() {  # ROLE pub|sub -> topics the policy grants (exact names only)
  awk -v role="$1" -v col="$2" '
    { sub(/#.*/, "") } NF == 3 {
      list = (col == "pub") ? $2 : $3
      if (list == "*") list = "base_uav,tool_uav,cable_sim,ground_station"
      n = split(list, a, ",")
      for (i = 1; i <= n; i++) if (a[i] == role && $1 !~ /[*?[]/) print $1
    }' "$policy"
}
all_topics=$(awk '{ sub(/#.*/, "") } NF == 3 { print $1 }' "$policy")
for role in base_uav tool_uav cable_sim ground_station; do
  args=()
  for t in $(grants "$role" pub); do args+=(--pub "$t"); done
  for t in $(grants "$role" sub); do args+=(--sub "$t"); done
  set +e
  netns_exec 1 "$probe" --name "g-$role" --role "$role" --security-dir "$sec" --dds-profile "$shm" \
    --domain "$domain" "${args[@]}" --duration 0.1 >"$work/grant-$role.log" 2>&1; s=$?
  set -e
  check "$role: every granted writer and reader is created" [ "$s" = 0 ]
  denied=0 tried=0
  for t in $all_topics; do
    grants "$role" pub | grep -qx "$t" && continue
    tried=$((tried + 1))
    set +e
    netns_exec 1 "$probe" --name "d-$role" --role "$role" --security-dir "$sec" --dds-profile "$shm" \
      --domain "$domain" --pub "$t" --duration 0.05 >"$work/deny-$role.log" 2>&1; s=$?
    set -e
    [ "$s" = 3 ] && grep -q "writer topic=$t status=denied" "$work/deny-$role.log" && denied=$((denied + 1))
  done
  check "$role: refused as writer on the $tried topics it may not publish ($denied refused)" [ "$denied" = "$tried" ]
done

# ---- 2./3. across namespaces: h1 ground station, h3 base UAV, h2/h4 intruders
hosts="$work/hosts"
netns_hosts_file "$hosts"
"$mkp" unicast --hosts "$hosts" -o "$work/unicast.xml"
"$mkp" unicast --hosts "$hosts" --secure "$sec" --role ground_station -o "$work/gs_secure.xml"
uc="$work/unicast.xml"
dist=tandem/disturbance_command

capture_start() {  # FILE: tshark on the bridge, in the bridge's namespace
  cap_pid=""
  command -v tshark >/dev/null || return 0
  ip netns exec "$NETNS_BR" tshark -q -i br0 -f udp -w "$1" >/dev/null 2>&1 &
  cap_pid=$!
  sleep 1.5   # tshark needs a moment before it captures
}
capture_stop() { [ -z "$cap_pid" ] || { sleep 0.5; kill -INT "$cap_pid"; wait "$cap_pid" || true; }; }
marker_count() { [ -s "$1" ] && grep -a -c "TANDEM-PROBE-PLAINTEXT" "$1" || echo 0; }

capture_start "$work/secure.pcap"
netns_spawn 3 "$work/base.log" "$probe" --name base --role base_uav --security-dir "$sec" --dds-profile "$uc" \
  --domain "$domain" --sub "$dist" --duration 9 --log-warnings
p_base=$NETNS_PID
netns_spawn 1 "$work/gs.log" "$probe" --name gs --dds-profile "$work/gs_secure.xml" --domain "$domain" \
  --pub "$dist" --duration 8 --payload "disturbance-from-gs"
p_gs=$NETNS_PID
netns_spawn 2 "$work/i-none.log" "$probe" --name intruder-none --dds-profile "$uc" --domain "$domain" \
  --pub "$dist" --duration 7
p1=$NETNS_PID
netns_spawn 2 "$work/i-otherca.log" "$probe" --name intruder-otherca --role ground_station --security-dir "$other" \
  --dds-profile "$uc" --domain "$domain" --pub "$dist" --duration 7
p2=$NETNS_PID
netns_spawn 4 "$work/i-noperm.log" "$probe" --name intruder-noperm --role intruder --security-dir "$sec" \
  --dds-profile "$uc" --domain "$domain" --pub "$dist" --duration 7
p3=$NETNS_PID
netns_spawn 4 "$work/i-forged.log" "$probe" --name intruder-forged --role intruder --security-dir "$forged" \
  --dds-profile "$uc" --domain "$domain" --pub "$dist" --duration 7
p4=$NETNS_PID
for p in "$p1" "$p2" "$p3" "$p4" "$p_gs" "$p_base"; do wait "$p" || true; done
capture_stop

check "secure: the base UAV received the ground station's commands" \
  grep -qE "recv topic=$dist count=[1-9][0-9]* from=gs:" "$work/base.log"
check "secure: the base UAV received from the ground station only" \
  grep -qE "recv topic=$dist count=[0-9]+ from=gs:[0-9]+ " "$work/base.log"
for i in none otherca forged; do
  check "intruder ($i) created its writer (the refusal is remote)" grep -q "writer topic=$dist status=ok" "$work/i-$i.log"
  check "intruder ($i) never matched a reader" bash -c "! grep -q 'match kind=writer topic=$dist current=[1-9]' '$work/i-$i.log'"
done
check "intruder (valid cert, no permission): writer refused locally" \
  grep -q "writer topic=$dist status=denied" "$work/i-noperm.log"
check "base log shows the unauthenticated participant refused" grep -q "auth status=unauthorized" "$work/base.log"
check "base log shows the forged permissions refused" grep -q "PermissionsCA differs from local" "$work/base.log"

# ---- 4. plaintext on the wire
if command -v tshark >/dev/null; then
  capture_start "$work/plain.pcap"
  netns_spawn 3 "$work/base-plain.log" "$probe" --name base --dds-profile "$uc" --domain "$domain" --sub "$dist" --duration 4
  pb=$NETNS_PID
  netns_spawn 1 "$work/gs-plain.log" "$probe" --name gs --dds-profile "$uc" --domain "$domain" --pub "$dist" --duration 3.5
  pg=$NETNS_PID
  wait "$pg" || true; wait "$pb" || true
  capture_stop
  n_plain=$(marker_count "$work/plain.pcap")
  # The secure capture holds the ground station's (encrypted) samples and the no-credential intruder's
  # plaintext ones: only the marker of the ground station's payload matters.
  n_gs=$(grep -a -c "disturbance-from-gs" "$work/secure.pcap" || true)
  check "capture: the marker is visible without security ($n_plain packets)" [ "$n_plain" -gt 0 ]
  check "capture: the ground station's payload never appears in clear with security (${n_gs:-0})" [ "${n_gs:-0}" = 0 ]
  check "capture: the secure capture did record traffic" [ -s "$work/secure.pcap" ]
else
  echo "skip - packet capture (tshark not installed: DEBIAN_FRONTEND=noninteractive apt-get install -y tshark)"
fi

if [ $fails -gt 0 ]; then
  echo "test_security: $fails check(s) failed; logs kept in $work"
  trap netns_teardown EXIT
  exit 1
fi
echo "test_security: all checks passed"
