#!/usr/bin/env bash
# A dimension: 3 scenario at start-up, before any participant joins a run (no DDS traffic: a participant that got
# as far as joining would wait for its peers and hit the guard timeout below), exit 2 with one line naming the
# option or the scenario:
#  - tandem-ground-station refuses it (its 3-D recorder is not there yet): "the distributed 3-D run is not
#    available yet";
#  - tandem-tool-uav, tandem-base-uav and tandem-cable-sim run it in lockstep only: --mode realtime is refused.
# Usage: test_participants_3d.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
BIN=${1:?bin dir}; SRC=${2:?source dir}; WORK=${3:?work dir}
fail() { echo "FAIL: $*" >&2; exit 1; }
rm -rf "$WORK"; mkdir -p "$WORK"
scenario="$SRC/deploy/scenarios/paper3d.yaml"
gs_want="the scenario is 3-D (dimension: 3) and the distributed 3-D run is not available yet (tandem-sim runs it)"
rt_want="--mode realtime: $scenario is 3-D (dimension: 3) and the distributed 3-D run is lockstep only"
for p in tandem-tool-uav tandem-base-uav tandem-cable-sim tandem-ground-station; do
  [ -x "$BIN/$p" ] || fail "$BIN/$p not built"
  extra=(--mode realtime)
  want=$rt_want
  if [ "$p" = tandem-ground-station ]; then
    extra=(--no-stdin --out "$WORK/$p-out")
    want=$gs_want
  fi
  timeout 60 "$BIN/$p" --scenario "$scenario" --domain 231 --log-dir "$WORK/$p-logs" "${extra[@]}" \
    </dev/null >"$WORK/$p.out" 2>&1
  status=$?
  [ $status -eq 2 ] || fail "$p exited $status on a 3-D scenario, want 2: $(cat "$WORK/$p.out")"
  n=$(grep -c -F -- "$want" "$WORK/$p.out")
  [ "$n" = 1 ] || fail "$p: the refusal line appears $n times, want once: $(cat "$WORK/$p.out")"
  grep -q -F "$scenario" "$WORK/$p.out" || fail "$p: the refusal does not name the file: $(cat "$WORK/$p.out")"
  # Refused before joining: no participant was created, nothing of a run was written.
  ! grep -q -F "DDS participant" "$WORK/$p.out" || fail "$p created its participant: $(cat "$WORK/$p.out")"
  [ ! -e "$WORK/$p-out/tool.csv" ] || fail "$p wrote a run folder"
done
echo "ok: the ground station refuses a 3-D scenario, the vehicles and the cable a 3-D real-time run, before joining"
