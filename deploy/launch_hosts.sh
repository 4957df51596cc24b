#!/usr/bin/env bash
# Runs a scenario with the four Tandem processes spread over several hosts (hosts file), each started
# through a remote shell (ssh by default), and gathers every log and result into one local run folder.
#
# Usage: deploy/launch_hosts.sh --hosts FILE --scenario FILE [options]
#   --mode lockstep|realtime   time model (default lockstep)
#   --domain N                 DDS domain id (default 17)
#   --profile P                auto (default: shm if every process is on one host, else unicast) | shm |
#                              unicast | discovery_server | an XML file of your own (used as is)
#   --security-dir DIR         secure run with the material of deploy/security/make_security.sh DIR
#                              (checked for every role before anything starts)
#   --security-via flag|profile
#                              flag (default): the plain profile plus "--security-dir" to each process;
#                              profile: the secure XML profile carries the security (no extra flag)
#   --out DIR                  local run folder (default runs/hosts-<date>-<pid>)
#   --remote-shell CMD         command prefix that runs a command on a host (also $TANDEM_REMOTE_SHELL);
#                              placeholders {host} (HOST column), {ssh} (ssh target), {addr} (ADDRESS);
#                              split on spaces. Default: "ssh -o BatchMode=yes {ssh}".
#                              Examples: 'ip netns exec {host}'   'env'  (all local)
#   --remote-shell-kind string|argv
#                              string: CMD takes the remote command as one shell string (ssh);
#                              argv: CMD execs its arguments (ip netns exec, env, sudo). Default: string
#                              if CMD starts with ssh, else argv
#   --shared-fs | --no-shared-fs
#                              whether every host sees this folder at the same path (default: yes unless
#                              the remote shell is ssh). Without: profiles, scenario and security material
#                              are pushed to DIR/runs/<run id> on each host (through the remote shell,
#                              with tar) and logs and results fetched back the same way
#   --bin-dir DIR              folder of the executables on every host (overrides the hosts file's bin=)
#   --controller KIND          the run's controller (sf, ehgo: tandem-sim --help), passed to every participant
#   --args "ARGS"              extra arguments for every process (split on spaces)
#   --gs-args "ARGS"           extra arguments for the ground station
#   --gs-stdin                 connect this terminal's input to the ground station (live commands);
#                              otherwise it gets --no-stdin
#   --timeout S                stop everything after S seconds (exit 124; default: no limit)
#   --grace S                  time the others get to end by themselves after the ground station ended,
#                              or the ground station after another process failed (default 5)
#   --dry-run                  print what would run, start nothing
#
# Each process runs as:  tandem-<proc> --scenario FILE --domain N --mode M --dds-profile XML
#                        --log-dir DIR [--security-dir DIR]   (+ --out RUN for the ground station)
# Exit status: the ground station's (124 on --timeout, 130/143 on Ctrl-C/SIGTERM, 2 on bad usage).
# On Ctrl-C, on a failure or at the end, every process started is stopped (SIGTERM, then SIGKILL after
# 5 s, addressed by the PID it wrote at start), and logs are gathered.
set -uo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/.." && pwd)
roles=(cable_sim base_uav tool_uav ground_station)   # start order; the ground station waits for the rest

usage() { sed -n '2,/^set -uo/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//'; }
die() { echo "launch_hosts: $*" >&2; exit 2; }
log() {
  if [ -n "${run:-}" ]; then echo "launch_hosts: $*" | tee -a "$run/launch.log" >&2; else echo "launch_hosts: $*" >&2; fi
}

hosts_file="" scenario="" mode=lockstep domain=17 profile=auto security_dir="" security_via=flag out=""
remote_shell=${TANDEM_REMOTE_SHELL:-"ssh -o BatchMode=yes {ssh}"} rs_kind="" shared_fs="" bin_override=""
controller="" all_args="" gs_args="" gs_stdin=0 timeout_s=0 grace_s=5 dry_run=0
while [ $# -gt 0 ]; do
  case "$1" in
    -h|--help) usage; exit 0 ;;
    --hosts) hosts_file=${2:?--hosts FILE}; shift 2 ;;
    --scenario) scenario=${2:?--scenario FILE}; shift 2 ;;
    --mode) mode=${2:?--mode}; shift 2 ;;
    --domain) domain=${2:?--domain N}; shift 2 ;;
    --profile) profile=${2:?--profile P}; shift 2 ;;
    --security-dir) security_dir=${2:?--security-dir DIR}; shift 2 ;;
    --security-via) security_via=${2:?--security-via flag|profile}; shift 2 ;;
    --out) out=${2:?--out DIR}; shift 2 ;;
    --remote-shell) remote_shell=${2?--remote-shell CMD}; shift 2 ;;
    --remote-shell-kind) rs_kind=${2:?--remote-shell-kind string|argv}; shift 2 ;;
    --shared-fs) shared_fs=1; shift ;;
    --no-shared-fs) shared_fs=0; shift ;;
    --bin-dir) bin_override=${2:?--bin-dir DIR}; shift 2 ;;
    --controller) controller=${2:?--controller sf|ehgo}; shift 2 ;;
    --args) all_args=${2?--args ARGS}; shift 2 ;;
    --gs-args) gs_args=${2?--gs-args ARGS}; shift 2 ;;
    --gs-stdin) gs_stdin=1; shift ;;
    --timeout) timeout_s=${2:?--timeout S}; shift 2 ;;
    --grace) grace_s=${2:?--grace S}; shift 2 ;;
    --dry-run) dry_run=1; shift ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done

# ---------------------------------------------------------------- arguments
[ -n "$hosts_file" ] || die "no --hosts FILE (see deploy/hosts.example)"
[ -r "$hosts_file" ] || die "cannot read hosts file $hosts_file"
[ -n "$scenario" ] || die "no --scenario FILE"
[ -f "$scenario" ] || die "scenario $scenario not found"
case "$mode" in lockstep|realtime) ;; *) die "--mode must be lockstep or realtime" ;; esac
[[ "$domain" =~ ^[0-9]+$ ]] && [ "$domain" -le 232 ] || die "--domain must be 0..232"
[[ "$timeout_s" =~ ^[0-9]+$ ]] || die "--timeout must be whole seconds"
[[ "$grace_s" =~ ^[0-9]+$ ]] || die "--grace must be whole seconds"
case "$security_via" in flag|profile) ;; *) die "--security-via must be flag or profile" ;; esac
[ -z "$rs_kind" ] || [ "$rs_kind" = string ] || [ "$rs_kind" = argv ] || die "--remote-shell-kind: string or argv"
if [ -z "$rs_kind" ]; then
  case "$remote_shell" in ssh|ssh\ *|*/ssh|*/ssh\ *) rs_kind=string ;; *) rs_kind=argv ;; esac
fi
[ -n "$shared_fs" ] || { [ "$rs_kind" = string ] && shared_fs=0 || shared_fs=1; }

# ---------------------------------------------------------------- hosts file
declare -A role_host host_ssh host_dir host_bin host_addr
ds_host="" ds_addr="" ds_port=11811
lineno=0
while IFS= read -r line || [ -n "$line" ]; do
  lineno=$((lineno + 1))
  line=${line%%#*}
  read -r -a f <<<"$line"
  [ ${#f[@]} -gt 0 ] || continue
  [ ${#f[@]} -ge 3 ] || die "$hosts_file:$lineno: expected ROLE HOST ADDRESS [key=value ...]"
  r=${f[0]} h=${f[1]} a=${f[2]}
  [[ "$a" =~ ^[0-9]{1,3}(\.[0-9]{1,3}){3}$ ]] || die "$hosts_file:$lineno: '$a' is not an IPv4 address"
  [[ "$h" =~ ^[A-Za-z0-9_.-]+$ ]] || die "$hosts_file:$lineno: bad host name '$h'"
  if [ -n "${host_addr[$h]:-}" ] && [ "${host_addr[$h]}" != "$a" ]; then
    die "$hosts_file:$lineno: host $h has two addresses (${host_addr[$h]}, $a)"
  fi
  host_addr[$h]=$a
  for kv in "${f[@]:3}"; do
    case "$kv" in
      ssh=*) host_ssh[$h]=${kv#ssh=} ;;
      dir=*) host_dir[$h]=${kv#dir=} ;;
      bin=*) host_bin[$h]=${kv#bin=} ;;
      port=*) [ "$r" = discovery_server ] || die "$hosts_file:$lineno: port= is for the discovery_server line"
              ds_port=${kv#port=} ;;
      *) die "$hosts_file:$lineno: unknown key '$kv' (ssh=, dir=, bin=, port=)" ;;
    esac
  done
  case "$r" in
    discovery_server)
      [ -z "$ds_host" ] || die "$hosts_file:$lineno: a second discovery_server line: this launcher starts one server (for two, start them yourself and pass the participants' profile as a file: docs/DEPLOY.md, section 4)"
      ds_host=$h; ds_addr=$a ;;
    base_uav|tool_uav|cable_sim|ground_station)
      [ -z "${role_host[$r]:-}" ] || die "$hosts_file:$lineno: $r listed twice"
      role_host[$r]=$h ;;
    *) die "$hosts_file:$lineno: unknown role '$r' (base_uav, tool_uav, cable_sim, ground_station, discovery_server)" ;;
  esac
done <"$hosts_file"
for r in "${roles[@]}"; do [ -n "${role_host[$r]:-}" ] || die "$hosts_file: no line for $r"; done

distinct_hosts=$(printf '%s\n' "${role_host[@]}" | sort -u | wc -l)
if [ "$profile" = auto ]; then
  [ "$distinct_hosts" -eq 1 ] && profile=shm || profile=unicast
fi
case "$profile" in
  shm) [ "$distinct_hosts" -eq 1 ] || die "--profile shm needs every process on one host (shared memory does not cross hosts)" ;;
  unicast) ;;
  discovery_server)
    [ -n "$ds_host" ] || die "--profile discovery_server needs a discovery_server line in $hosts_file"
    [ -z "$security_dir" ] || die "no secure discovery-server set-up with Debian's Fast DDS 2.9.1; use --profile unicast" ;;
  *) [ -f "$profile" ] || die "--profile: '$profile' is neither shm/unicast/discovery_server nor a file" ;;
esac

if [ -n "$security_dir" ]; then
  [ -d "$security_dir" ] || die "security directory $security_dir not found (make it: deploy/security/make_security.sh $security_dir)"
  security_dir=$(cd "$security_dir" && pwd)
  for r in "${roles[@]}"; do
    for f in identity_ca.pem permissions_ca.pem governance.p7s "$r/cert.pem" "$r/key.pem" "$r/permissions.p7s"; do
      [ -s "$security_dir/$f" ] || die "missing $security_dir/$f (deploy/security/make_security.sh $security_dir)"
    done
  done
  if [ "$security_via" = profile ] && [ -f "$profile" ]; then
    die "--security-via profile needs a named profile (shm or unicast), not a file"
  fi
fi

# ---------------------------------------------------------------- run folder
run_id="hosts-$(date +%Y%m%d-%H%M%S)-$$"
[ -n "$out" ] || out="$repo/runs/$run_id"
mkdir -p "$out/logs" "$out/profiles" "$out/pids" || die "cannot create run folder $out"
run=$(cd "$out" && pwd)
cp "$hosts_file" "$run/hosts.txt"
cp "$scenario" "$run/scenario.yaml"
: >"$run/launch.log"

exe_of() { echo "tandem-${1//_/-}"; }
# Remote run folder of a host (where its processes read their inputs and write logs and results).
rdir_of() {
  if [ "$shared_fs" = 1 ]; then echo "$run"; else echo "${host_dir[$1]}/runs/$run_id"; fi
}
bin_of() {
  if [ -n "$bin_override" ]; then echo "$bin_override"
  elif [ -n "${host_bin[$1]:-}" ]; then echo "${host_bin[$1]}"
  elif [ "$shared_fs" = 1 ]; then echo "$repo/build/bin"
  else echo "${host_dir[$1]}/build/bin"; fi
}

# The remote shell of a host, as an array in RS.
rs_for() {
  local h=$1 s
  s=${remote_shell//\{host\}/$h}
  s=${s//\{ssh\}/${host_ssh[$h]:-${host_addr[$h]}}}
  s=${s//\{addr\}/${host_addr[$h]}}
  read -r -a RS <<<"$s"
}
# on_host HOST SCRIPT: runs the shell SCRIPT on HOST (stdin/stdout passed through).
on_host() {
  local h=$1 script=$2
  rs_for "$h"
  if [ "$rs_kind" = string ]; then "${RS[@]}" "bash -c $(printf '%q' "$script")"
  else "${RS[@]}" bash -c "$script"; fi
}

# Hosts without dir=: ~/tandem on that host (asked through the remote shell; placeholder in a dry run).
if [ "$shared_fs" = 0 ]; then
  for h in $(printf '%s\n' "${role_host[@]}" ${ds_host:+"$ds_host"} | sort -u); do
    [ -n "${host_dir[$h]:-}" ] && continue
    if [ $dry_run = 1 ]; then host_dir[$h]='<home>/tandem'; continue; fi
    home=$(on_host "$h" 'cd && pwd' </dev/null) && [ -n "$home" ] ||
      die "cannot reach $h through the remote shell ($remote_shell); set dir= in $hosts_file or check ssh"
    host_dir[$h]="$home/tandem"
  done
fi

# ---------------------------------------------------------------- profiles
make_profile() {  # ROLE -> RUN/profiles/ROLE.xml
  local r=$1 dst="$run/profiles/$1.xml" args=()
  if [ -f "$profile" ]; then cp "$profile" "$dst"; return; fi
  case "$profile" in
    unicast) args=(unicast --hosts "$hosts_file") ;;
    discovery_server) args=(discovery_server --server "$ds_addr:$ds_port") ;;
    shm) args=(shm) ;;
  esac
  if [ -n "$security_dir" ] && [ "$security_via" = profile ]; then
    # Made (and checked) against the local material, then pointed at the copy the host will have.
    "$here/dds/make_profiles.sh" "${args[@]}" --secure "$security_dir" --role "$r" -o "$dst.tmp" ||
      die "cannot make the secure profile of $r"
    sed "s#file://$security_dir/#file://$(rdir_of "${role_host[$r]}")/security/#g" "$dst.tmp" >"$dst"
    rm -f "$dst.tmp"
  else
    "$here/dds/make_profiles.sh" "${args[@]}" -o "$dst" || die "cannot make the profile of $r"
  fi
}
for r in "${roles[@]}"; do make_profile "$r"; done
if [ "$profile" = discovery_server ]; then
  "$here/dds/make_profiles.sh" server --server "$ds_addr:$ds_port" -o "$run/profiles/discovery_server.xml" ||
    die "cannot make the discovery server profile"
fi
if [ -n "$security_dir" ]; then
  # Only what each host needs: the shared public files and the folders of the roles it runs (never private/).
  mkdir -p "$run/security"
  cp "$security_dir/identity_ca.pem" "$security_dir/permissions_ca.pem" "$security_dir/governance.p7s" "$run/security/"
  for r in "${roles[@]}"; do
    mkdir -p "$run/security/$r"
    cp "$security_dir/$r/cert.pem" "$security_dir/$r/permissions.p7s" "$run/security/$r/"
    install -m 600 "$security_dir/$r/key.pem" "$run/security/$r/key.pem"
  done
  chmod -R go-rwx "$run/security"
fi

# ---------------------------------------------------------------- command lines
command_of() {  # ROLE -> the shell command run on its host
  local r=$1 h=${role_host[$1]} rd bin args
  rd=$(rdir_of "$h"); bin=$(bin_of "$h")
  args=(--scenario "$rd/scenario.yaml" --domain "$domain" --mode "$mode" --dds-profile "$rd/profiles/$r.xml"
        --log-dir "$rd/logs")
  if [ -n "$security_dir" ] && [ "$security_via" = flag ]; then args+=(--security-dir "$rd/security"); fi
  [ -n "$controller" ] && args+=(--controller "$controller")  # all four agree on it (their run hash)
  [ "$r" = ground_station ] && args+=(--out "$rd")
  [ "$r" = ground_station ] && [ $gs_stdin = 0 ] && args+=(--no-stdin)
  # shellcheck disable=SC2206  # split on spaces on purpose
  local extra=($all_args)
  args+=("${extra[@]}")
  if [ "$r" = ground_station ]; then
    # shellcheck disable=SC2206
    local gextra=($gs_args)
    args+=("${gextra[@]}")
  fi
  # $$ of this shell is the process's PID after exec: the stop path signals exactly it.
  printf 'cd %q && echo $$ > %q && exec %q' "$rd" "$rd/pids/$r.pid" "$bin/$(exe_of "$r")"
  printf ' %q' "${args[@]}"
}
ds_command() {
  local rd
  rd=$(rdir_of "$ds_host")
  printf 'cd %q && echo $$ > %q && exec fast-discovery-server -x %q' "$rd" "$rd/pids/discovery_server.pid" \
    "$rd/profiles/discovery_server.xml"
}

{
  echo "# run $run_id: $(date -u +%Y-%m-%dT%H:%M:%SZ)  profile=$profile security=${security_dir:+$security_via}"
  echo "# remote shell ($rs_kind): $remote_shell   shared fs: $shared_fs"
  [ "$profile" = discovery_server ] && echo "[$ds_host] $(ds_command)"
  for r in "${roles[@]}"; do echo "[${role_host[$r]}] $(command_of "$r")"; done
} >"$run/commands.txt"
if [ $dry_run = 1 ]; then cat "$run/commands.txt"; rm -rf "$run/security"; exit 0; fi

# ---------------------------------------------------------------- push inputs
used_hosts=$( { printf '%s\n' "${role_host[@]}"; [ "$profile" = discovery_server ] && echo "$ds_host"; } | sort -u)
if [ "$shared_fs" = 0 ]; then
  for h in $used_hosts; do
    rd=$(rdir_of "$h")
    items=(scenario.yaml profiles)
    if [ -d "$run/security" ]; then
      # Key material: the shared public files and the folders of the roles this host runs, nothing more.
      items+=(security/identity_ca.pem security/permissions_ca.pem security/governance.p7s)
      for r in "${roles[@]}"; do [ "${role_host[$r]}" = "$h" ] && items+=("security/$r"); done
    fi
    log "pushing inputs to $h:$rd"
    tar -C "$run" -czf - "${items[@]}" | on_host "$h" "mkdir -p $rd/logs $rd/pids && tar -C $rd -xzf -" ||
      die "cannot push the run inputs to $h (remote shell: $remote_shell)"
  done
fi

# ---------------------------------------------------------------- start, watch, stop
declare -A pid status
started=()
stopping=0
final_status=""

start() {  # NAME HOST COMMAND
  local n=$1 h=$2 cmd=$3 in=/dev/null
  [ "$n" = ground_station ] && [ $gs_stdin = 1 ] && in=/dev/stdin
  rs_for "$h"
  if [ "$rs_kind" = string ]; then
    "${RS[@]}" "bash -c $(printf '%q' "$cmd")" <"$in" >"$run/logs/$(exe_of "$n").out" 2>&1 &
  else
    "${RS[@]}" bash -c "$cmd" <"$in" >"$run/logs/$(exe_of "$n").out" 2>&1 &
  fi
  pid[$n]=$!
  started+=("$n")
  log "started $n on $h (local pid ${pid[$n]})"
}

alive() { [ -n "${pid[$1]:-}" ] && [ -z "${status[$1]:-}" ] && kill -0 "${pid[$1]}" 2>/dev/null; }
reap() {  # records the exit status of every process that ended
  local n
  for n in "${started[@]}"; do
    if [ -z "${status[$n]:-}" ] && ! kill -0 "${pid[$n]}" 2>/dev/null; then
      wait "${pid[$n]}"; status[$n]=$?
      log "$n exited with status ${status[$n]}"
    fi
  done
}

signal_remote() {  # NAME SIGNAL: signals the process by the PID it wrote on its host
  local n=$1 sig=$2 h rd
  if [ "$n" = discovery_server ]; then h=$ds_host; else h=${role_host[$n]}; fi
  rd=$(rdir_of "$h")
  on_host "$h" "p=\$(cat $rd/pids/$n.pid 2>/dev/null) && [ -n \"\$p\" ] && kill -$sig \$p 2>/dev/null" \
    </dev/null >/dev/null 2>&1 || true
}

stop_all() {  # stops whatever still runs: SIGTERM, up to 5 s, then SIGKILL
  local n any killed=0
  for n in ground_station tool_uav base_uav cable_sim discovery_server; do
    alive "$n" && { log "stopping $n (SIGTERM)"; signal_remote "$n" TERM; }
  done
  for _ in $(seq 1 50); do
    reap; any=0
    for n in "${started[@]}"; do alive "$n" && any=1; done
    [ $any = 0 ] && break
    sleep 0.1
  done
  for n in "${started[@]}"; do
    if alive "$n"; then
      log "$n did not stop within 5 s: SIGKILL"
      signal_remote "$n" KILL; kill -KILL "${pid[$n]}" 2>/dev/null; killed=1
    fi
  done
  sleep 0.2; reap
  if [ $killed = 1 ] && [ "$profile" = shm ]; then
    # A SIGKILLed Fast DDS participant leaves its shared-memory segments behind.
    on_host "${role_host[ground_station]}" "command -v fastdds >/dev/null && fastdds shm clean" </dev/null >/dev/null 2>&1 || true
  fi
}

gather() {
  [ "$shared_fs" = 1 ] && return 0
  local h rd
  for h in $used_hosts; do
    rd=$(rdir_of "$h")
    on_host "$h" "cd $rd 2>/dev/null && tar --exclude=./security --exclude=./profiles --exclude=./scenario.yaml -czf - ." \
      </dev/null 2>/dev/null | tar -C "$run" -xzf - 2>/dev/null || log "could not fetch the results of $h"
    # The copy of the key material on the host is not needed any more.
    on_host "$h" "rm -rf $rd/security" </dev/null >/dev/null 2>&1 || true
  done
}

finish() {  # EXIT_STATUS
  local code=$1 n
  trap - INT TERM
  stop_all
  gather
  # The staged copy of the key material is not needed any more (the originals stay in --security-dir).
  rm -rf "$run/security"
  {
    for n in "${started[@]}"; do echo "$n ${status[$n]:-unknown}"; done
  } >"$run/status.txt"
  log "run folder: $run"
  for n in "${started[@]}"; do log "  $n: exit ${status[$n]:-?}"; done
  exit "$code"
}

on_signal() {
  [ $stopping = 1 ] && return
  stopping=1
  log "interrupted: stopping everything"
  finish "$1"
}
trap 'on_signal 130' INT
trap 'on_signal 143' TERM

log "run $run_id: profile $profile, mode $mode, domain $domain${security_dir:+, secure ($security_via)}"
if [ "$profile" = discovery_server ]; then
  start discovery_server "$ds_host" "$(ds_command)"
  sleep 1   # the server is up before the clients look for it (they would retry anyway)
fi
for r in "${roles[@]}"; do start "$r" "${role_host[$r]}" "$(command_of "$r")"; done

t0=$SECONDS
failed_at=""
while :; do
  reap
  if [ -n "${status[ground_station]:-}" ]; then
    final_status=${status[ground_station]}
    break
  fi
  # Another process failed: the ground station should notice (lost peer) and end by itself; give it
  # --grace seconds, then stop everything.
  for r in cable_sim base_uav tool_uav discovery_server; do
    if [ -n "${status[$r]:-}" ] && [ "${status[$r]}" != 0 ] && [ -z "$failed_at" ]; then
      failed_at=$SECONDS
      log "$r failed (status ${status[$r]}): the ground station has $grace_s s to end"
    fi
  done
  if [ -n "$failed_at" ] && [ $((SECONDS - failed_at)) -ge "$grace_s" ]; then
    log "the ground station did not end after the failure: stopping everything"
    stop_all; final_status=${status[ground_station]:-1}
    [ "$final_status" = 0 ] && final_status=1
    break
  fi
  if [ "$timeout_s" -gt 0 ] && [ $((SECONDS - t0)) -ge "$timeout_s" ]; then
    log "timeout after $timeout_s s: stopping everything"
    stop_all; final_status=124
    break
  fi
  sleep 0.2
done

# The ground station ended: the others stop on its RUN_STOP; give them --grace seconds.
deadline=$((SECONDS + grace_s))
while [ $SECONDS -lt $deadline ]; do
  reap; any=0
  for r in cable_sim base_uav tool_uav; do alive "$r" && any=1; done
  [ $any = 0 ] && break
  sleep 0.2
done
finish "$final_status"
