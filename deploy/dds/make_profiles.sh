#!/usr/bin/env bash
# Writes the Fast DDS XML profile a Tandem process should use, from the templates in this folder:
#
#   make_profiles.sh VARIANT [options]
#     VARIANT  shm               one host, shared memory only                       (shm.xml)
#              unicast           several hosts, UDPv4, initial peers, no multicast  (unicast.xml)
#              discovery_server  several hosts through fast-discovery-server        (discovery_server.xml)
#              server            the profile of fast-discovery-server itself (-x)   (fast_discovery_server.xml)
#   Options:
#     --hosts FILE        hosts file (deploy/hosts.example): unicast takes one initial peer per distinct
#                         address of its process lines; discovery_server / server take the address and
#                         port of each discovery_server line (the Nth line is server id N)
#     --peers "A B .."    initial peers (addresses), instead of or on top of --hosts
#     --server ADDR[:PORT]  a discovery server (repeatable: server ids 0, 1, ... in order; default from
#                         --hosts, else 127.0.0.1:11811). Two or more: a client stays served when one dies.
#     --id N              server: the profile of server id N (default 0); it is a client of servers 0..N-1
#     --secure DIR --role ROLE
#                         the secure variant (<variant>_secure.xml): DDS-Security with the material of
#                         ROLE in DIR (made by deploy/security/make_security.sh); paths made absolute
#     -o FILE             output file (default: stdout)
#   make_profiles.sh --check
#     checks that every template is well-formed and that each *_secure.xml is its plain template plus
#     the security properties (so the two never drift apart); exit 1 if not.
#
# The plain templates work as they are on one host (peers / server 127.0.0.1). The generated file keeps
# the profile name tandem_participant (is_default_profile="true").
#
# There is no secure discovery-server variant: Debian's Fast DDS 2.9.1 is built without the secure
# discovery server. Measured: with a plain server, secure clients reject each other's endpoints
# ("Security manager returns an error for reader"); with a secured server nothing is discovered.
# Secure multi-host deployments use `unicast --secure` (initial peers).
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
die() { echo "make_profiles: $*" >&2; exit 1; }
usage() { sed -n '2,/^set -euo/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//'; }

# The security properties block inserted before </rtps> of a plain template (8-space indentation).
# @SECURITY_DIR@ and @ROLE@ are replaced when a secure profile is generated.
security_block() {
  cat <<'EOF'
        <!-- DDS-Security: PKI-DH authentication, Access-Permissions, AES-GCM-GMAC encryption.
             Files made by deploy/security/make_security.sh; governance and permissions are signed. -->
        <propertiesPolicy>
          <properties>
            <property><name>dds.sec.auth.plugin</name><value>builtin.PKI-DH</value></property>
            <property><name>dds.sec.auth.builtin.PKI-DH.identity_ca</name><value>file://@SECURITY_DIR@/identity_ca.pem</value></property>
            <property><name>dds.sec.auth.builtin.PKI-DH.identity_certificate</name><value>file://@SECURITY_DIR@/@ROLE@/cert.pem</value></property>
            <property><name>dds.sec.auth.builtin.PKI-DH.private_key</name><value>file://@SECURITY_DIR@/@ROLE@/key.pem</value></property>
            <property><name>dds.sec.access.plugin</name><value>builtin.Access-Permissions</value></property>
            <property><name>dds.sec.access.builtin.Access-Permissions.permissions_ca</name><value>file://@SECURITY_DIR@/permissions_ca.pem</value></property>
            <property><name>dds.sec.access.builtin.Access-Permissions.governance</name><value>file://@SECURITY_DIR@/governance.p7s</value></property>
            <property><name>dds.sec.access.builtin.Access-Permissions.permissions</name><value>file://@SECURITY_DIR@/@ROLE@/permissions.p7s</value></property>
            <property><name>dds.sec.crypto.plugin</name><value>builtin.AES-GCM-GMAC</value></property>
          </properties>
        </propertiesPolicy>
EOF
}

# plain template -> secure template: the block before </rtps>, and the header comment says so.
to_secure() {
  local block
  block=$(security_block)
  awk -v block="$block" '
    /<\/rtps>/ && !done { print block; done = 1 }
    { print }
  ' "$1" | sed '0,/<!-- Tandem Fast DDS profile: /s//<!-- Tandem Fast DDS profile (SECURE: DDS-Security, see the end of the file; a template: make_profiles.sh with the options secure DIR and role ROLE fills in the paths): /'
}

well_formed() {  # FILE -> 0 if well-formed XML (python3 or xmllint when present; else not checked)
  if command -v python3 >/dev/null; then
    python3 -c 'import sys, xml.etree.ElementTree as E; E.parse(sys.argv[1])' "$1" 2>/dev/null
  elif command -v xmllint >/dev/null; then
    xmllint --noout "$1" 2>/dev/null
  fi
}

check() {
  local ok=0 v
  for v in shm unicast discovery_server fast_discovery_server shm_secure unicast_secure; do
    [ -r "$here/$v.xml" ] || { echo "make_profiles: missing $here/$v.xml"; ok=1; continue; }
    well_formed "$here/$v.xml" || { echo "make_profiles: $v.xml is not well-formed XML"; ok=1; }
    grep -q 'profile_name="tandem_participant" is_default_profile="true"' "$here/$v.xml" ||
      [ "$v" = fast_discovery_server ] || { echo "make_profiles: $v.xml lacks profile tandem_participant"; ok=1; }
  done
  for v in shm unicast; do
    if ! diff -u <(to_secure "$here/$v.xml") "$here/${v}_secure.xml" >/dev/null; then
      echo "make_profiles: ${v}_secure.xml is not ${v}.xml + security; regenerate it with:"
      echo "  $0 --write-secure-templates"
      ok=1
    fi
  done
  [ $ok = 0 ] && echo "make_profiles: templates ok"
  return $ok
}

# ---- hosts file ----
# Lines: ROLE HOST ADDRESS [key=value ...]; ROLE discovery_server takes port=N (default 11811).
hosts_addresses() {
  awk '{ sub(/#.*/, "") } NF >= 3 && $1 != "discovery_server" { print $3 }' "$1" | awk '!seen[$0]++'
}
hosts_servers() {  # every discovery_server line's ADDRESS:PORT, in order (server ids 0, 1, ...)
  awk '{ sub(/#.*/, "") } NF >= 3 && $1 == "discovery_server" {
         port = 11811
         for (i = 4; i <= NF; i++) if ($i ~ /^port=/) port = substr($i, 6)
         print $3 ":" port }' "$1"
}

valid_ipv4() { [[ "$1" =~ ^[0-9]{1,3}(\.[0-9]{1,3}){3}$ ]]; }

variant=""; hosts=""; peers=""; servers=(); server_id=0; secure_dir=""; role=""; out=""
while [ $# -gt 0 ]; do
  case "$1" in
    --check) check; exit $? ;;
    --write-secure-templates)
      for v in shm unicast; do to_secure "$here/$v.xml" >"$here/${v}_secure.xml"; done
      echo "make_profiles: wrote shm_secure.xml unicast_secure.xml"; exit 0 ;;
    --hosts) hosts=${2:?--hosts FILE}; shift 2 ;;
    --peers) peers="$peers ${2:?--peers LIST}"; shift 2 ;;
    --server) servers+=("${2:?--server ADDR[:PORT]}"); shift 2 ;;
    --id) server_id=${2:?--id N}; shift 2 ;;
    --secure) secure_dir=${2:?--secure DIR}; shift 2 ;;
    --role) role=${2:?--role ROLE}; shift 2 ;;
    -o) out=${2:?-o FILE}; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    -*) die "unknown option $1 (see --help)" ;;
    *) [ -z "$variant" ] || die "one variant only"; variant=$1; shift ;;
  esac
done
[ -n "$variant" ] || { usage >&2; exit 1; }
[ -z "$hosts" ] || [ -r "$hosts" ] || die "cannot read hosts file $hosts"
if [ -n "$secure_dir" ]; then
  case "$variant" in
    discovery_server) die "no secure discovery-server variant with Debian's Fast DDS 2.9.1 (built without the secure discovery server); use: unicast --secure DIR --role ROLE" ;;
    server) die "the discovery server cannot be secured with this Fast DDS build" ;;
  esac
  [ -n "$role" ] || die "--secure needs --role ROLE"
  [ -d "$secure_dir" ] || die "security directory $secure_dir does not exist (make it with deploy/security/make_security.sh)"
  secure_dir=$(cd "$secure_dir" && pwd)
  [[ "$role" =~ ^[A-Za-z0-9_][A-Za-z0-9_.-]*$ ]] || die "invalid role '$role'"
  for f in identity_ca.pem permissions_ca.pem governance.p7s "$role/cert.pem" "$role/key.pem" "$role/permissions.p7s"; do
    [ -s "$secure_dir/$f" ] || die "missing $secure_dir/$f (run deploy/security/make_security.sh $secure_dir)"
  done
fi

case "$variant" in
  shm|unicast) template="$here/$variant.xml"; [ -z "$secure_dir" ] || template="$here/${variant}_secure.xml" ;;
  discovery_server) template="$here/discovery_server.xml" ;;
  server) template="$here/fast_discovery_server.xml" ;;
  *) die "unknown variant '$variant' (shm, unicast, discovery_server, server)" ;;
esac
[ -r "$template" ] || die "missing template $template"

# Substitutions: the block between "<!-- NAME begin -->" and "<!-- NAME end -->" becomes $2.
replace_block() {  # NAME TEXT  (stdin -> stdout)
  awk -v name="$1" -v text="$2" '
    $0 ~ "<!-- " name " begin -->" { print; print text; skip = 1; next }
    $0 ~ "<!-- " name " end -->"   { skip = 0 }
    !skip { print }
  '
}

# Fast DDS's GUID prefix of discovery server N (what fast-discovery-server -i N takes).
server_prefix() { printf '44.53.%02x.5f.45.50.52.4f.53.49.4d.41' "$1"; }

# remote_servers INDENT COUNT: RemoteServer elements for servers 0..COUNT-1 of addrs / ports (generate()).
remote_servers() {
  local pad i
  pad=$(printf '%*s' "$1" '')
  for ((i = 0; i < $2; i++)); do
    printf '%s<RemoteServer prefix="%s">\n' "$pad" "$(server_prefix "$i")"
    printf '%s  <metatrafficUnicastLocatorList>\n' "$pad"
    printf '%s    <locator><udpv4><address>%s</address><port>%s</port></udpv4></locator>\n' "$pad" "${addrs[$i]}" "${ports[$i]}"
    printf '%s  </metatrafficUnicastLocatorList>\n' "$pad"
    printf '%s</RemoteServer>' "$pad"
    [ "$i" -eq $(( $2 - 1 )) ] || printf '\n'
  done
}

generate() {
  local text="" a addr port list=""
  case "$variant" in
    unicast)
      [ -z "$hosts" ] || list=$(hosts_addresses "$hosts")
      list=$(printf '%s\n' $list $peers | awk 'NF && !seen[$0]++')
      [ -n "$list" ] || die "unicast: no peers (give --hosts FILE or --peers LIST)"
      for a in $list; do
        valid_ipv4 "$a" || die "unicast: '$a' is not an IPv4 address (hosts file: use addresses, not names)"
        text+="            <locator><udpv4><address>$a</address></udpv4></locator>"$'\n'
      done
      replace_block PEERS "${text%$'\n'}" <"$template" ;;
    discovery_server|server)
      [ ${#servers[@]} -gt 0 ] || [ -z "$hosts" ] || mapfile -t servers < <(hosts_servers "$hosts")
      [ ${#servers[@]} -gt 0 ] || servers=("127.0.0.1:11811")
      [ ${#servers[@]} -le 256 ] || die "discovery server: at most 256 servers (ids 0..255)"
      local -a addrs=() ports=()
      for a in "${servers[@]}"; do
        addr=${a%%:*}; port=11811
        [ "$addr" = "$a" ] || port=${a#*:}
        valid_ipv4 "$addr" || die "discovery server: '$addr' is not an IPv4 address"
        [[ "$port" =~ ^[0-9]+$ ]] && [ "$port" -gt 0 ] && [ "$port" -lt 65536 ] || die "discovery server: bad port '$port'"
        addrs+=("$addr"); ports+=("$port")
      done
      if [ "$variant" = discovery_server ]; then
        replace_block SERVERS "$(remote_servers 14 "${#addrs[@]}")" <"$template"
      else
        [[ "$server_id" =~ ^[0-9]+$ ]] && [ "$server_id" -lt ${#addrs[@]} ] ||
          die "server: --id '$server_id' must be one of 0..$(( ${#addrs[@]} - 1 )) (one per discovery server)"
        text="            <locator><udpv4><address>${addrs[$server_id]}</address><port>${ports[$server_id]}</port></udpv4></locator>"
        list=""
        [ "$server_id" -eq 0 ] || list="            <discoveryServersList>"$'\n'"$(remote_servers 14 "$server_id")"$'\n'"            </discoveryServersList>"
        replace_block SERVER "$text" <"$template" | replace_block PREFIX "        <prefix>$(server_prefix "$server_id")</prefix>" |
          replace_block PEERS "$list"
      fi ;;
    shm) cat "$template" ;;
  esac
}

result=$(generate)
if [ -n "$secure_dir" ]; then
  result=$(sed -e "s#@SECURITY_DIR@#$secure_dir#g" -e "s#@ROLE@#$role#g" <<<"$result")
fi
if [ -n "$out" ]; then
  mkdir -p "$(dirname "$out")"
  printf '%s\n' "$result" >"$out"
  well_formed "$out" || die "generated $out is not well-formed XML"
else
  printf '%s\n' "$result"
fi
