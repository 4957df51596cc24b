#!/usr/bin/env bash
# A dimension: 3 scenario at start-up, before any participant joins a run (no DDS traffic: a participant that got
# as far as joining would wait for its peers and hit the guard timeout below), exit 2 with one line naming the
# option and the scenario:
#  - the tool and the ground station run it in lockstep only: --mode realtime is refused (the cable simulator and
#    the base, one node over the dimension each, take it: dds.realtime3d_nodes);
#  - tandem-ground-station takes --live-port (the live server draws a 3-D run in 3-D, live.foxglove3d, live.page3d)
#    and --commands (the tool takes 3-D waypoints, dds.waypoint3d).
# Usage: test_participants_3d.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
BIN=${1:?bin dir}; SRC=${2:?source dir}; WORK=${3:?work dir}
fail() { echo "FAIL: $*" >&2; exit 1; }
rm -rf "$WORK"; mkdir -p "$WORK"
scenario="$SRC/deploy/scenarios/paper3d.yaml"
rt_want="--mode realtime: $scenario is 3-D (dimension: 3) and the distributed 3-D run is lockstep only"
# participant|its options|the refusal
cases=(
  "tandem-tool-uav|--mode realtime|$rt_want"
  "tandem-ground-station|--mode realtime|$rt_want"
)
i=0
for c in "${cases[@]}"; do
  i=$((i + 1))
  p=${c%%|*}
  rest=${c#*|}
  read -r -a extra <<<"${rest%%|*}"
  want=${rest#*|}
  [ -x "$BIN/$p" ] || fail "$BIN/$p not built"
  [ "$p" = tandem-ground-station ] && extra+=(--no-stdin --out "$WORK/$p-$i-out")
  out="$WORK/$p-$i.out"
  timeout 60 "$BIN/$p" --scenario "$scenario" --domain 231 --log-dir "$WORK/$p-$i-logs" "${extra[@]}" \
    </dev/null >"$out" 2>&1
  status=$?
  [ $status -eq 2 ] || fail "$p ${extra[*]} exited $status on a 3-D scenario, want 2: $(cat "$out")"
  n=$(grep -c -F -- "$want" "$out")
  [ "$n" = 1 ] || fail "$p: the refusal line appears $n times, want once: $(cat "$out")"
  grep -q -F "$scenario" "$out" || fail "$p: the refusal does not name the file: $(cat "$out")"
  # Refused before joining: no participant was created, nothing of a run was written.
  ! grep -q -F "DDS participant" "$out" || fail "$p created its participant: $(cat "$out")"
  [ ! -e "$WORK/$p-$i-out/tool.csv" ] || fail "$p wrote a run folder"
done
echo "ok: the tool and the ground station refuse a 3-D real-time run before joining"
