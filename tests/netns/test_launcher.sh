#!/usr/bin/env bash
# deploy/launch_hosts.sh across network namespaces (remote shell `ip netns exec {host}`), with stand-in
# executables (tests/netns/fake: tandem-netns-probe per role), so the launcher is tested on its own:
#   1. a normal run: the ground station's status (0) is returned, logs and results land in one run
#      folder, the other processes are stopped, nothing is left running;
#   2. a process fails: the ground station notices (lost peer), the launcher returns non-zero;
#   3. Ctrl-C (SIGINT to the launcher): everything stops, exit 130;
#   4. no shared filesystem: inputs pushed and logs fetched through the remote shell (tar);
#   5. the discovery-server profile (the launcher starts fast-discovery-server in its namespace).
# Usage: tests/netns/test_launcher.sh [PROBE]   (PROBE: path of tandem-netns-probe; env TANDEM_PROBE)
# Needs root. Exit 77 (skipped) without network namespaces.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
# shellcheck source=lib.sh
. "$here/lib.sh"
netns_require || exit $?
probe=${1:-${TANDEM_PROBE:-}}
[ -x "$probe" ] || { echo "test_launcher: give the path of tandem-netns-probe (argument or TANDEM_PROBE)"; exit 2; }
export TANDEM_PROBE=$probe

work=$(mktemp -d "/tmp/tandem-launcher-$$-XXXX")
cleanup() { netns_teardown; rm -rf "$work"; }
netns_setup 4
trap cleanup EXIT

bin="$work/bin"; mkdir -p "$bin"
for e in tandem-base-uav tandem-tool-uav tandem-cable-sim tandem-ground-station; do
  ln -s "$here/fake/fake_tandem.sh" "$bin/$e"
done
hosts="$work/hosts"
netns_hosts_file "$hosts" 2 11811
domain=$(( $$ % 200 + 10 ))
launch=("$repo/deploy/launch_hosts.sh" --hosts "$hosts" --scenario "$repo/deploy/scenarios/paper.yaml"
        --remote-shell 'ip netns exec {host}' --bin-dir "$bin" --domain "$domain" --grace 3)
nothing_left() {
  local i
  for i in 1 2 3 4; do [ -z "$(ip netns pids "$(netns_host "$i")")" ] || return 1; done
}

# 1. normal run
r1="$work/run1"
set +e; "${launch[@]}" --out "$r1" >"$work/l1.log" 2>&1; s=$?; set -e
check "normal run returns the ground station's status 0 (got $s)" [ "$s" = 0 ]
check "ground station log in the run folder" grep -q "done exit=0" "$r1/logs/tandem-ground-station.log"
check "every process log in the run folder" \
  bash -c "ls '$r1/logs/'tandem-{base-uav,tool-uav,cable-sim,ground-station}.log >/dev/null"
check "ground station received every stream" \
  bash -c "! grep -q 'recv topic=.* count=0 ' '$r1/logs/tandem-ground-station.log'"
check "status file lists the four processes" [ "$(wc -l <"$r1/status.txt")" = 4 ]
check "the others were stopped cleanly (SIGTERM, exit 0)" \
  bash -c "grep -E '^(base_uav|tool_uav|cable_sim) ' '$r1/status.txt' | awk '\$2 != 0 {bad=1} END {exit bad}'"
check "nothing left running in the namespaces" nothing_left

# 2. a process fails mid-run: the ground station sees the lost peer and fails; so does the launcher
r2="$work/run2"
set +e; FAKE_FAIL_ROLE=base_uav FAKE_FAIL_AFTER_S=2 FAKE_GS_SAMPLES=100000 "${launch[@]}" --out "$r2" \
  >"$work/l2.log" 2>&1; s=$?; set -e
check "failure of base_uav gives a non-zero status (got $s)" [ "$s" != 0 ]
check "ground station named the lost peer" grep -q "peer event=lost .*name=tandem-base-uav" "$r2/logs/tandem-ground-station.log"
check "nothing left running after the failure" nothing_left

# 3. Ctrl-C
r3="$work/run3"
# Job control on: a background job of a script otherwise starts with SIGINT ignored (and cannot trap it).
set -m
FAKE_GS_SAMPLES=100000 FAKE_GS_TIMEOUT_S=60 "${launch[@]}" --out "$r3" >"$work/l3.log" 2>&1 &
lp=$!
set +m
# Interrupt once the ground station is running (its participant is up), however loaded the machine is.
for _ in $(seq 1 150); do grep -qs "participant status=ok" "$r3/logs/tandem-ground-station.log" && break; sleep 0.1; done
sleep 0.5
kill -INT "$lp"
set +e; wait "$lp"; s=$?; set -e
check "Ctrl-C returns 130 (got $s)" [ "$s" = 130 ]
check "nothing left running after Ctrl-C" nothing_left
check "Ctrl-C run still has its logs" test -s "$r3/logs/tandem-ground-station.log"

# 4. no shared filesystem: every "host" gets its own folder, inputs pushed and results fetched with tar
r4="$work/run4"
awk -v w="$work" '!/^#/ && NF { print $0, "dir=" w "/remote-" $2 }' "$hosts" >"$work/hosts4"
set +e; "${launch[@]/$hosts/$work/hosts4}" --no-shared-fs --out "$r4" >"$work/l4.log" 2>&1; s=$?; set -e
check "no-shared-fs run returns 0 (got $s)" [ "$s" = 0 ]
check "no-shared-fs: logs fetched from every host" \
  bash -c "ls '$r4/logs/'tandem-{base-uav,tool-uav,cable-sim,ground-station}.log >/dev/null"
check "no-shared-fs: each host got only its own inputs" \
  bash -c "ls '$work/remote-$(netns_host 3)/runs/'*/profiles/base_uav.xml >/dev/null"
check "nothing left running (no-shared-fs)" nothing_left

# 5. discovery server
r5="$work/run5"
set +e; "${launch[@]}" --profile discovery_server --out "$r5" >"$work/l5.log" 2>&1; s=$?; set -e
check "discovery-server run returns 0 (got $s)" [ "$s" = 0 ]
check "discovery server was started and stopped" grep -q "^discovery_server " "$r5/status.txt"
check "nothing left running (discovery server)" nothing_left

# 6. two discovery_server lines: refused before anything starts, naming the line (the launcher starts one server)
hosts2="$work/hosts2"
netns_hosts_file "$hosts2" "2 3" 11811
set +e
"$repo/deploy/launch_hosts.sh" --hosts "$hosts2" --scenario "$repo/deploy/scenarios/paper.yaml" --profile discovery_server \
  --out "$work/run6" >"$work/l6.log" 2>&1
s=$?; set -e
check "two discovery_server lines are refused (got $s)" [ "$s" != 0 ]
check "the refusal names the second line" grep -q "hosts2:6: a second discovery_server line" "$work/l6.log"
check "nothing started for it" nothing_left

if [ $fails -gt 0 ]; then
  echo "test_launcher: $fails check(s) failed; launcher output:"
  for f in "$work"/l*.log; do echo "== $f"; cat "$f"; done
  exit 1
fi
echo "test_launcher: all checks passed"
