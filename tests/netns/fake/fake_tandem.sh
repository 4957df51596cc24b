#!/usr/bin/env bash
# A stand-in for the four Tandem executables, for testing deploy/launch_hosts.sh before (or without)
# them: called through a link named tandem-<proc>, it takes the same command line
#   --scenario FILE --domain N --mode M --dds-profile XML --log-dir DIR [--security-dir DIR] [--out DIR] ...
# and becomes (exec) a tandem-netns-probe that publishes and subscribes the topics of that role.
#   ground station: stops once it has FAKE_GS_SAMPLES (default 50) samples of every stream it reads, exit 0;
#                   exits 5 if a peer is lost first (as the real one must), 4 if it times out (FAKE_GS_TIMEOUT_S).
#   the others:     run until stopped (SIGTERM: clean exit 0).
# FAKE_FAIL_ROLE=ROLE makes that role exit with status 3 after FAKE_FAIL_AFTER_S seconds (default 2).
# The probe: $TANDEM_PROBE, else tandem-netns-probe next to this script's link target or on PATH.
set -euo pipefail
exe=$(basename "$0")
role=${exe#tandem-}; role=${role//-/_}
probe=${TANDEM_PROBE:-$(command -v tandem-netns-probe || true)}
[ -x "$probe" ] || { echo "$exe (fake): no probe (set TANDEM_PROBE)" >&2; exit 2; }

profile="" domain=0 log_dir=. security=() out=""
while [ $# -gt 0 ]; do
  case "$1" in
    --dds-profile) profile=$2; shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    --log-dir) log_dir=$2; shift 2 ;;
    --security-dir) security=(--security-dir "$2"); shift 2 ;;
    --out) out=$2; shift 2 ;;
    --scenario|--mode|--controller) shift 2 ;;
    --no-stdin) shift ;;
    *) echo "$exe (fake): unknown argument $1" >&2; exit 2 ;;
  esac
done
mkdir -p "$log_dir"
[ -z "$out" ] || mkdir -p "$out"

t=tandem
case "$role" in
  base_uav) topics=(--pub "$t"/vehicle_state/base_uav --pub "$t"/run_control/base_uav --pub "$t"/command_ack
                    --sub "$t"/disturbance_command --sub "$t"/cable_state) ;;
  tool_uav) topics=(--pub "$t"/vehicle_state/tool_uav --pub "$t"/tool_telemetry
                    --sub "$t"/trajectory_command --sub "$t"/vehicle_state/base_uav) ;;
  cable_sim) topics=(--pub "$t"/cable_state --sub "$t"/vehicle_state/base_uav --sub "$t"/vehicle_state/tool_uav) ;;
  ground_station) topics=(--pub "$t"/disturbance_command --pub "$t"/trajectory_command --pub "$t"/run_control/ground_station
                          --sub "$t"/vehicle_state/base_uav --sub "$t"/vehicle_state/tool_uav --sub "$t"/cable_state
                          --sub "$t"/tool_telemetry --sub "$t"/command_ack) ;;
  *) echo "$exe (fake): unknown role $role" >&2; exit 2 ;;
esac

run=(--duration 600)
if [ "$role" = ground_station ]; then
  run=(--until-recv "${FAKE_GS_SAMPLES:-50}" --duration "${FAKE_GS_TIMEOUT_S:-30}" --exit-on-lost --linger 0.2)
fi
if [ "${FAKE_FAIL_ROLE:-}" = "$role" ]; then
  # Fail like a crashed process would, after a while.
  "$probe" --name "$exe" --role "$role" --dds-profile "$profile" --domain "$domain" "${security[@]}" \
    "${topics[@]}" --duration "${FAKE_FAIL_AFTER_S:-2}" >>"$log_dir/$exe.log" 2>&1 || true
  echo "$exe (fake): failing on purpose" >&2
  exit 3
fi
exec "$probe" --name "$exe" --role "$role" --dds-profile "$profile" --domain "$domain" "${security[@]}" \
  "${topics[@]}" "${run[@]}" >>"$log_dir/$exe.log" 2>&1
