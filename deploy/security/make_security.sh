#!/usr/bin/env bash
# Makes the DDS-Security material of a Tandem deployment:
#   - a CA (EC prime256v1) that signs the identities, the governance and the permissions;
#   - an identity (EC key + certificate) per participant role, and per extra name given;
#   - one governance document (encrypted payloads, signed metadata, protected discovery and liveliness,
#     unauthenticated participants refused, join access control on);
#   - one permissions document per participant, from the access policy (deploy/security/policy.conf);
# all documents signed with `openssl smime -sign -text`.
#
# Usage: deploy/security/make_security.sh [options] [OUTDIR] [EXTRA...]
#   OUTDIR   default deploy/security/generated/ (git-ignored; never commit keys)
#   EXTRA    NAME        an extra identity with a valid certificate whose permissions let it join the
#                        domain but publish and subscribe nothing (e.g. "intruder" for the tests);
#            NAME=ROLE   an extra identity with the same rights as ROLE (e.g. "gs2=ground_station").
# Options:
#   --policy FILE   access policy (default: policy.conf next to this script)
#   --days N        validity of certificates and permissions (default 3650)
#   --domains A-B   DDS domain ids the permissions and governance cover (default 0-232)
#   --cn-prefix P   prefix of every participant's CN (default: none; CN = role name)
#   --new-ca        make a new CA even if OUTDIR already has one (invalidates every identity made before)
#   -h, --help
#
# Re-running on an existing OUTDIR keeps its CA (so identities already distributed stay valid) and
# remakes the documents and the identities of the names given (the 4 roles always).
#
# Layout (read by tandem::dds::add_security_properties, common/dds/include/tandem/dds/security.hpp):
#   OUTDIR/identity_ca.pem, permissions_ca.pem, governance.xml, governance.p7s        shared, public
#   OUTDIR/<name>/cert.pem, key.pem (0600), permissions.xml, permissions.p7s          one per participant
#   OUTDIR/private/ca_key.pem, ca_cert.pem                                             never leaves this host
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
roles=(base_uav tool_uav cable_sim ground_station)

policy="$here/policy.conf"
days=3650
domains="0-232"
cn_prefix=""
new_ca=0
outdir=""
extras=()

die() { echo "make_security: $*" >&2; exit 1; }
usage() { sed -n '2,/^set -euo/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//'; }

while [ $# -gt 0 ]; do
  case "$1" in
    --policy) policy=${2:?--policy FILE}; shift 2 ;;
    --days) days=${2:?--days N}; shift 2 ;;
    --domains) domains=${2:?--domains A-B}; shift 2 ;;
    --cn-prefix) cn_prefix=${2?--cn-prefix P}; shift 2 ;;
    --new-ca) new_ca=1; shift ;;
    -h|--help) usage; exit 0 ;;
    -*) die "unknown option $1 (see --help)" ;;
    *) if [ -z "$outdir" ]; then outdir=$1; else extras+=("$1"); fi; shift ;;
  esac
done
[ -n "$outdir" ] || outdir="$here/generated"
command -v openssl >/dev/null || die "openssl not found (apt-get install openssl)"
[ -r "$policy" ] || die "cannot read policy file $policy"
[[ "$days" =~ ^[0-9]+$ ]] && [ "$days" -gt 0 ] || die "--days must be a positive integer, got '$days'"
[[ "$domains" =~ ^([0-9]+)-([0-9]+)$ ]] || die "--domains must be A-B, got '$domains'"
dmin=${BASH_REMATCH[1]}; dmax=${BASH_REMATCH[2]}
[ "$dmin" -le "$dmax" ] && [ "$dmax" -le 232 ] || die "--domains: need A <= B <= 232, got '$domains'"

is_role() { local r; for r in "${roles[@]}"; do [ "$r" = "$1" ] && return 0; done; return 1; }
valid_name() { [[ "$1" =~ ^[A-Za-z0-9_][A-Za-z0-9_.-]*$ ]]; }

# ---- access policy -> per-role publish / subscribe lists ----
declare -A pub sub   # role -> newline-separated topic list
expand_roles() {     # "a,b" | "*" | "-"  -> one role per line
  case "$1" in
    "*") printf '%s\n' "${roles[@]}" ;;
    "-") ;;
    *) tr ',' '\n' <<<"$1" ;;
  esac
}
policy_topics=()
topic_re='^[][A-Za-z0-9_/*?.-]+$'
lineno=0
while IFS= read -r line || [ -n "$line" ]; do
  lineno=$((lineno + 1))
  line=${line%%#*}
  read -r topic pubs subs rest <<<"$line" || true
  [ -n "${topic:-}" ] || continue
  [ -n "${subs:-}" ] && [ -z "${rest:-}" ] || die "$policy:$lineno: expected 'TOPIC PUBLISHERS SUBSCRIBERS'"
  [[ "$topic" =~ $topic_re ]] || die "$policy:$lineno: unexpected characters in topic '$topic'"
  policy_topics+=("$topic")
  for r in $(expand_roles "$pubs"); do
    is_role "$r" || die "$policy:$lineno: unknown role '$r' (roles: ${roles[*]})"
    pub[$r]+="$topic"$'\n'
  done
  for r in $(expand_roles "$subs"); do
    is_role "$r" || die "$policy:$lineno: unknown role '$r' (roles: ${roles[*]})"
    sub[$r]+="$topic"$'\n'
  done
done <"$policy"
[ ${#policy_topics[@]} -gt 0 ] || die "$policy: no topic"

# Topic names are defined in common/dds (the manifest, topics.hpp; tests/dds/test_topic_manifest.cpp checks the
# grants role by role): warn if a name there is missing from the policy.
for hdr in "$repo"/common/dds/include/tandem/dds/topics.hpp; do
  [ -r "$hdr" ] || continue
  while IFS= read -r t; do
    found=0
    for p in "${policy_topics[@]}"; do
      # shellcheck disable=SC2053  # glob match on purpose: policy topics may be patterns
      if [ "$p" = "$t" ] || [[ "$t" == $p ]]; then found=1; break; fi
      [[ "$p" == "$t"/* ]] && found=2
    done
    case $found in
      0) echo "make_security: warning: topic \"$t\" ($(basename "$hdr")) is not in $(basename "$policy")" >&2 ;;
      2) echo "make_security: note: topic \"$t\" ($(basename "$hdr")) is split per writer in $(basename "$policy") ($t/<role>)" >&2 ;;
    esac
  done < <(grep -ho '^ *{"tandem/[^"]*"' "$hdr" | sed 's/.*"\(.*\)"/\1/')
done

# ---- CA ----
mkdir -p "$outdir"
outdir=$(cd "$outdir" && pwd)
priv="$outdir/private"
mkdir -p "$priv"; chmod 700 "$priv"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

if [ $new_ca = 1 ] || [ ! -s "$priv/ca_key.pem" ] || [ ! -s "$priv/ca_cert.pem" ]; then
  ca_cn="Tandem CA $(date -u +%Y%m%dT%H%M%SZ) $$"
  openssl ecparam -name prime256v1 -genkey -noout -out "$priv/ca_key.pem" 2>/dev/null
  chmod 600 "$priv/ca_key.pem"
  openssl req -x509 -new -sha256 -key "$priv/ca_key.pem" -days "$days" -subj "/C=ZZ/O=Tandem/CN=$ca_cn" \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,digitalSignature,keyCertSign,cRLSign" \
    -out "$priv/ca_cert.pem"
  echo "make_security: new CA '$ca_cn'"
fi
cp "$priv/ca_cert.pem" "$outdir/identity_ca.pem"
cp "$priv/ca_cert.pem" "$outdir/permissions_ca.pem"

sign() {  # sign XML_IN P7S_OUT
  openssl smime -sign -text -in "$1" -out "$2" -signer "$priv/ca_cert.pem" -inkey "$priv/ca_key.pem"
}

# ---- governance ----
cat >"$outdir/governance.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- Tandem governance (made by deploy/security/make_security.sh). Every topic:
     payload encrypted (AES-GCM), submessages signed (GMAC: heartbeats, acknacks and gaps cannot be
     forged), discovery and liveliness of the endpoints encrypted; only authenticated participants whose
     permissions allow the domain may join. RTPS-message protection is off: it would MAC every message a
     second time on top of the submessage protection. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>$dmin</min><max>$dmax</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>SIGN</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
sign "$outdir/governance.xml" "$outdir/governance.p7s"

# ---- identities and permissions ----
not_before=$(date -u -d '-1 day' +%Y-%m-%dT%H:%M:%S)
not_after=$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)

topics_xml() {  # newline-separated topics -> <topic> lines
  local t
  while IFS= read -r t; do [ -n "$t" ] && printf '            <topic>%s</topic>\n' "$t"; done <<<"$1" | sort -u
}

make_identity() {  # NAME RIGHTS_ROLE ("" = join only)
  local name=$1 rights=$2 d="$outdir/$1" subject
  mkdir -p "$d"
  openssl ecparam -name prime256v1 -genkey -noout -out "$d/key.pem" 2>/dev/null
  chmod 600 "$d/key.pem"
  openssl req -new -sha256 -key "$d/key.pem" -subj "/C=ZZ/O=Tandem/CN=${cn_prefix}${name}" -out "$tmp/$name.csr"
  printf 'basicConstraints=critical,CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n' >"$tmp/$name.ext"
  openssl x509 -req -sha256 -in "$tmp/$name.csr" -CA "$priv/ca_cert.pem" -CAkey "$priv/ca_key.pem" \
    -set_serial "0x$(openssl rand -hex 16)" -days "$days" -extfile "$tmp/$name.ext" -out "$d/cert.pem" 2>/dev/null
  # Fast DDS compares the grant's subject with the certificate's in RFC 2253 order (CN first); any other
  # order fails participant creation with only "Problem creating RTPSParticipant".
  subject=$(openssl x509 -in "$d/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')
  {
    cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- Permissions of $name (made by deploy/security/make_security.sh from $(basename "$policy")$(
    [ -n "$rights" ] && [ "$rights" != "$name" ] && echo ", rights of $rights")$(
    [ -z "$rights" ] && echo ": join only, no topic")). -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="${name}_grant">
      <subject_name>$subject</subject_name>
      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>
      <allow_rule>
        <domains><id_range><min>$dmin</min><max>$dmax</max></id_range></domains>
EOF
    if [ -n "$rights" ] && [ -n "${pub[$rights]:-}" ]; then
      printf '        <publish>\n          <topics>\n%s\n          </topics>\n        </publish>\n' "$(topics_xml "${pub[$rights]}")"
    fi
    if [ -n "$rights" ] && [ -n "${sub[$rights]:-}" ]; then
      printf '        <subscribe>\n          <topics>\n%s\n          </topics>\n        </subscribe>\n' "$(topics_xml "${sub[$rights]}")"
    fi
    cat <<EOF
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  } >"$d/permissions.xml"
  sign "$d/permissions.xml" "$d/permissions.p7s"
  if [ -n "$rights" ]; then echo "make_security: $name  ($subject, rights of $rights)"
  else echo "make_security: $name  ($subject, join only: no topic)"; fi
}

for r in "${roles[@]}"; do make_identity "$r" "$r"; done
for e in "${extras[@]}"; do
  name=${e%%=*}; rights=""
  [ "$name" != "$e" ] && rights=${e#*=}
  valid_name "$name" || die "invalid extra name '$name'"
  [ "$name" != private ] || die "'private' is reserved"
  is_role "$name" && die "extra name '$name' is a role name (roles are always made)"
  [ -z "$rights" ] || is_role "$rights" || die "extra '$e': unknown role '$rights'"
  make_identity "$name" "$rights"
done

cat >"$outdir/README.txt" <<EOF
Tandem DDS-Security material, made $(date -u +%Y-%m-%dT%H:%M:%SZ) by deploy/security/make_security.sh.
Copy to each host: identity_ca.pem permissions_ca.pem governance.p7s and the folder of the role(s) it runs;
never copy private/ (the CA key). Example:
  tar -C $outdir -czf - identity_ca.pem permissions_ca.pem governance.p7s base_uav | \\
    ssh HOST 'mkdir -p /opt/tandem/security && tar -C /opt/tandem/security -xzf -'
Use: tandem-<process> --security-dir DIR ...   (DIR = the folder holding identity_ca.pem)
EOF
echo "make_security: wrote $outdir (keep $priv to yourself)"
