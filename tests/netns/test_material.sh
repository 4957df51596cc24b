#!/usr/bin/env bash
# Deployment material, no root needed: profiles, security material, launcher dry run.
#   - deploy/dds templates well-formed, secure ones in sync, every variant generates from a hosts file;
#   - make_security.sh: certificates chain to the CA, every document's S/MIME signature verifies, each
#     grant's subject is its certificate's subject in RFC 2253 order, keys are 0600, re-running keeps the CA;
#   - tandem-netns-probe (if given) creates a participant from each profile, plain and secure, and
#     validate_security_dir names the missing file;
#   - deploy/launch_hosts.sh --dry-run on deploy/hosts.example.
# Usage: tests/netns/test_material.sh [PROBE]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
probe=${1:-${TANDEM_PROBE:-}}
mkp="$repo/deploy/dds/make_profiles.sh"
mks="$repo/deploy/security/make_security.sh"
work=$(mktemp -d "/tmp/tandem-material-$$-XXXX")
trap 'rm -rf "$work"' EXIT
fails=0
check() {
  local d=$1; shift
  if "$@"; then echo "ok   - $d"; else echo "FAIL - $d"; fails=$((fails + 1)); fi
}
well_formed() { python3 -c 'import sys, xml.etree.ElementTree as E; E.parse(sys.argv[1])' "$1"; }

# ---- profiles
check "templates well-formed and in sync" "$mkp" --check
for v in shm unicast discovery_server server; do
  check "make_profiles $v from hosts.example" "$mkp" "$v" --hosts "$repo/deploy/hosts.example" -o "$work/$v.xml"
done
check "unicast: one initial peer per distinct address of hosts.example" \
  [ "$(grep -c '<locator><udpv4><address>192.168' "$work/unicast.xml")" = 3 ]
check "discovery_server: the server address of hosts.example" \
  grep -q '<address>192.168.10.1</address><port>11811</port>' "$work/discovery_server.xml"
check "no secure discovery-server variant (refused with a reason)" \
  bash -c "! '$mkp' discovery_server --secure '$work' --role base_uav >/dev/null 2>'$work/ds.err' && grep -q 'unicast --secure' '$work/ds.err'"
check "every profile names tandem_participant as default" \
  bash -c "for f in '$repo'/deploy/dds/{shm,unicast,discovery_server,shm_secure,unicast_secure}.xml; do grep -q 'profile_name=\"tandem_participant\" is_default_profile=\"true\"' \"\$f\" || exit 1; done"
# The same values as ParticipantConfig's defaults (common/dds/include/tandem/dds/qos.hpp): every survivor of a
# crash must name the lost peer within 2 s (tests/dds/test_kill.sh).
check "lease 1.0 s / announcement 0.25 s in every participant profile and the server's" \
  bash -c "for f in '$repo'/deploy/dds/{shm,unicast,discovery_server,shm_secure,unicast_secure,fast_discovery_server}.xml; do grep -q '<leaseDuration><sec>1</sec><nanosec>0</nanosec></leaseDuration>' \"\$f\" && grep -q '<leaseAnnouncement><sec>0</sec><nanosec>250000000</nanosec></leaseAnnouncement>' \"\$f\" || exit 1; done"
check "the code defaults (no profile) are the same lease 1.0 s / announcement 0.25 s" \
  bash -c "grep -q 'lease_duration_s{1.0}' '$repo/common/dds/include/tandem/dds/qos.hpp' && grep -q 'announcement_period_s{0.25}' '$repo/common/dds/include/tandem/dds/qos.hpp'"

# ---- security material
sec="$work/sec"
"$mks" "$sec" intruder gs2=ground_station >"$work/mks.log" 2>&1
check "make_security.sh succeeded" grep -q "wrote $sec" "$work/mks.log"
for n in base_uav tool_uav cable_sim ground_station intruder gs2; do
  check "$n: certificate chains to the CA" bash -c "openssl verify -CAfile '$sec/identity_ca.pem' '$sec/$n/cert.pem' >/dev/null"
  check "$n: permissions signature verifies" \
    openssl smime -verify -in "$sec/$n/permissions.p7s" -CAfile "$sec/permissions_ca.pem" -out "$work/$n.xml"
  subj=$(openssl x509 -in "$sec/$n/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')
  check "$n: grant subject = certificate subject, RFC 2253 order ($subj)" \
    grep -q "<subject_name>$subj</subject_name>" "$work/$n.xml"
  check "$n: key is 0600" [ "$(stat -c %a "$sec/$n/key.pem")" = 600 ]
done 2>/dev/null
check "governance signature verifies" \
  openssl smime -verify -in "$sec/governance.p7s" -CAfile "$sec/permissions_ca.pem" -out "$work/gov.xml" 2>/dev/null
check "governance: unauthenticated participants refused, payload encrypted" \
  bash -c "grep -q '<allow_unauthenticated_participants>false' '$work/gov.xml' && grep -q '<data_protection_kind>ENCRYPT' '$work/gov.xml'"
check "only ground_station (and gs2) may publish commands" \
  bash -c "for n in base_uav tool_uav cable_sim intruder; do sed -n '/<publish>/,/<\/publish>/p' '$work/'\$n.xml | grep -q 'command<' && exit 1; done; sed -n '/<publish>/,/<\/publish>/p' '$work/gs2.xml' | grep -q disturbance_command"
check "intruder: no publish, no subscribe" bash -c "! grep -qE '<publish>|<subscribe>' '$work/intruder.xml'"
ca_before=$(md5sum <"$sec/identity_ca.pem")
"$mks" "$sec" >/dev/null 2>&1
check "re-running keeps the CA" [ "$(md5sum <"$sec/identity_ca.pem")" = "$ca_before" ]
check "re-made certificates still chain" openssl verify -CAfile "$sec/identity_ca.pem" "$sec/base_uav/cert.pem" >/dev/null

# ---- probe: participants from each profile (this host; the unicast/server ones just start)
if [ -x "$probe" ]; then
  d=$(( $$ % 200 + 10 ))
  for v in shm unicast discovery_server; do
    check "probe: participant from $v.xml" \
      bash -c "'$probe' --name m --dds-profile '$repo/deploy/dds/$v.xml' --domain $d --pub x --duration 0.2 | grep -q 'participant status=ok'"
  done
  "$mkp" shm --secure "$sec" --role base_uav -o "$work/shm_secure_base.xml"
  check "probe: secure participant from the generated shm_secure profile" \
    bash -c "'$probe' --name m --dds-profile '$work/shm_secure_base.xml' --domain $d --pub tandem/vehicle_state/base_uav --duration 0.2 | grep -q 'participant status=ok .*secure=1'"
  check "probe: secure participant with --security-dir (add_security_properties)" \
    bash -c "'$probe' --name m --role tool_uav --security-dir '$sec' --dds-profile '$repo/deploy/dds/shm.xml' --domain $d --pub tandem/vehicle_state/tool_uav --duration 0.2 | grep -q 'writer topic=tandem/vehicle_state/tool_uav status=ok'"
  rm "$sec/cable_sim/permissions.p7s"
  set +e
  out=$("$probe" --name m --role cable_sim --security-dir "$sec" --dds-profile "$repo/deploy/dds/shm.xml" --domain $d --duration 0.2)
  s=$?
  set -e
  check "validate_security_dir names the missing file (exit $s)" \
    bash -c "[ $s = 2 ] && grep -q 'missing $sec/cable_sim/permissions.p7s' <<<\"\$1\"" _ "$out"
else
  echo "skip - probe checks (no tandem-netns-probe given)"
fi

# ---- launcher
check "launch_hosts.sh --dry-run on hosts.example" \
  bash -c "'$repo/deploy/launch_hosts.sh' --hosts '$repo/deploy/hosts.example' --scenario '$repo/deploy/scenarios/paper.yaml' --dry-run --out '$work/dry' | grep -q '^\[uav1\] .*tandem-base-uav .*--dds-profile .*/profiles/base_uav.xml'"
check "launch_hosts.sh refuses a hosts file without tool_uav" \
  bash -c "grep -v '^tool_uav' '$repo/deploy/hosts.example' > '$work/h2'; ! '$repo/deploy/launch_hosts.sh' --hosts '$work/h2' --scenario '$repo/deploy/scenarios/paper.yaml' --dry-run --out '$work/dry2' 2>/dev/null"

if [ $fails -gt 0 ]; then echo "test_material: $fails check(s) failed"; exit 1; fi
echo "test_material: all checks passed"
