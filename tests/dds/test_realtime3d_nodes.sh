#!/usr/bin/env bash
# A 3-D scenario in real time, at the level that runs it today: the participants written once over the dimension
# (tandem-cable-sim, tandem-base-uav) accept --mode realtime on a dimension: 3 scenario, where they refused it at start-up ('the
# distributed 3-D run is lockstep only'), create their participant and wait for their peers on the 3-D topics; a
# lone one names its 3-D endpoints still unmatched when it gives up. A complete 3-D real-time run is dds.realtime3d
# (and its faults dds.realtime3d_kill_*); the real-time step itself is SteppingRealtime.*
# (tests/dds/test_stepping_realtime.cpp).
source "$(dirname "$0")/lib.sh"
SCENARIO3="$SRC/deploy/scenarios/paper3d.yaml"
# participant|the endpoints its error names
cases=(
  "tandem-cable-sim|tandem/cable_state3: 0 of 3 readers|tandem/vehicle_state3/base_uav: 0 of 1 writers|tandem/vehicle_state3/tool_uav: 0 of 1 writers"
  "tandem-base-uav|tandem/vehicle_state3/base_uav: 0 of 3 readers|tandem/base_telemetry3: 0 of 1 readers|tandem/cable_state3: 0 of 1 writers|tandem/disturbance_command: 0 of 1 writers"
)
for c in "${cases[@]}"; do
  IFS='|' read -r -a f <<<"$c"
  p=${f[0]}
  SPAWNED=()
  spawn "$p" $(node_cmd "$p" --scenario "$SCENARIO3" --mode realtime --join-timeout-s 2); pid=$LAST_PID
  wait_pid "$pid" 30; status=$?
  [ $status -eq 1 ] || fail "a lone $p on a 3-D real-time scenario exited $status, want 1 (waited, then gave up): $(tail -3 "$WORK/$p.out")"
  ! grep -q "lockstep only" "$WORK/$p.out" || fail "$p still refuses a 3-D real-time run: $(tail -3 "$WORK/$p.out")"
  grep -q "DDS participant" "$WORK/$p.out" || fail "$p did not create its participant: $(tail -3 "$WORK/$p.out")"
  for want in "${f[@]:1}"; do
    grep "peers not all matched within" "$WORK/$p.out" | grep -qF "$want" ||
      fail "$p's error does not name '$want': $(tail -3 "$WORK/$p.out")"
  done
  echo "$p: $(grep -o 'peers not all matched.*' "$WORK/$p.out")"
done
pass "the participants written once over the dimension accept a 3-D real-time run and wait on the 3-D topics"
