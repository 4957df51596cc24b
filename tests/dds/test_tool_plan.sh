#!/usr/bin/env bash
# The plan the tool flies, read from its plan topic (tandem/tool_plan, in 3-D tandem/tool_plan3): a distributed
# lockstep run (paper.yaml, or paper3d.yaml with TOOL_PLAN_DIMENSION=3, 7 s) gets operator commands on the ground
# station's standard input once it has started (a pipe): a waypoint appended after the scenario's (and, in 3-D, a
# hold after it). The tool writes its plan before the run (the scenario's, command 0) and at each step it applies
# an accepted command; the station records each one in summary.json "plans" (the step the tool took it on, the
# command, the path drawn) and draws it. Checked against what the tool did, from its own records: each plan's step
# is its command's acknowledgement step, and its path is the scenario's start and waypoints with the command's
# (the hold: without it again, the waypoint's segment not started); tool.csv's desired point becomes the
# waypoint's only where the plan holds it. Planar: run.mcap's scene draws the scenario's path, then the new one,
# never before the tool's step (read with tests/live/scene_paths.mjs).
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
DIM=${TOOL_PLAN_DIMENSION:-2}
if [ "$DIM" = 3 ]; then
  PAPER="$SRC/deploy/scenarios/paper3d.yaml"
  COMMANDS=("waypoint 6 1 1 1.5 0.4" "hold")
else
  COMMANDS=("waypoint 6 1 1.5")
fi
scenario_with_duration 7.0 "$WORK/scenario.yaml"
S="$WORK/scenario.yaml"
spawn cable $(node_cmd tandem-cable-sim --scenario "$S")
spawn base $(node_cmd tandem-base-uav --scenario "$S")
spawn tool $(node_cmd tandem-tool-uav --scenario "$S")
mkfifo "$WORK/stdin"
# shellcheck disable=SC2046  # node_cmd's words are the command line
$(node_cmd tandem-ground-station --scenario "$S" --out "$WORK/run") <"$WORK/stdin" >"$WORK/gs.out" 2>&1 &
gs_pid=$!
SPAWNED+=("$gs_pid")
exec 3>"$WORK/stdin"  # the station's standard input stays open until the commands are written
wait_for_line "$WORK/gs.out" "starting run" 60 || fail "the run did not start: $(tail -5 "$WORK/gs.out")"
printf '%s\n' "${COMMANDS[@]}" >&3
exec 3>&-
wait_pid "$gs_pid" 90; status=$?
[ $status -eq 0 ] || fail "ground station exited $status: $(tail -20 "$WORK/gs.out")"
grep -qF "7000 of 7000 steps" "$WORK/gs.out" || fail "the run did not complete: $(tail -5 "$WORK/gs.out")"
python3 - "$WORK/gs.out" "$WORK/run" "$DIM" <<'PY' || fail "the station's plans are not the tool's (above)"
import csv, json, re, sys
out, run, dim = open(sys.argv[1]).read(), sys.argv[2], int(sys.argv[3])
acks = {int(i): int(k) for i, k in re.findall(r"ack (\d+): accepted by tandem-tool-uav at step (\d+)", out)}
plans = json.load(open(f"{run}/summary.json"))["plans"]
if dim == 3:
    start, own, wp = [5.0, 0.0, 0.0], [7.0, 1.5, 2.0], [6.0, 1.0, 1.0]
    assert sorted(acks) == [1, 2], (acks, out[-2000:])
    want = [(0, 0, [start, own]), (acks[1], 1, [start, own, wp]), (acks[2], 2, [start, own])]
else:
    start, own, wp = [5.0, 0.0], [7.0, 2.0], [6.0, 1.0]
    assert sorted(acks) == [1], (acks, out[-2000:])
    want = [(0, 0, [start, own]), (acks[1], 1, [start, own, wp])]
got = [(p["step"], p["command_id"], p["path_m"]) for p in plans]
assert got == want, f"plans {got}\nwant  {want}"
for p in plans:
    assert abs(p["t_s"] - p["step"] * 0.001) < 1e-12, p
print("plans:", got)
# What the tool flew: after the scenario's segment (5 s) the waypoint's point, reached 1.5 s later and held; in
# 3-D the hold dropped that segment before it started, so the scenario's waypoint is held instead.
rows = list(csv.DictReader(open(f"{run}/tool.csv")))
keys = ("xd_m", "yd_m", "zd_m")[:dim]
held = wp if dim == 2 else own
late = [r for r in rows if float(r["t_s"]) >= 6.5 + 1e-9]
assert late and all([float(r[k]) for k in keys] == held for r in late), [[r[k] for k in keys] for r in late[:1]]
print("tool.csv: desired point", held, "from t = 6.5 s on")
PY
if [ "$DIM" = 2 ]; then
  command -v node >/dev/null && [ -d "$SRC/web/node_modules/@mcap/core" ] ||
    fail "node or web/node_modules/@mcap/core missing: cd web && npm ci --ignore-scripts"
  node "$SRC/tests/live/scene_paths.mjs" "$SRC/web" "$WORK/run/run.mcap" >"$WORK/mcap_paths.json" ||
    fail "cannot read the scene of $WORK/run/run.mcap"
  python3 - "$WORK/mcap_paths.json" "$WORK/run/summary.json" <<'PY' || fail "run.mcap does not draw the tool's plan"
import json, sys
changes = [(int(t), p) for t, p in json.load(open(sys.argv[1]))]
plans = json.load(open(sys.argv[2]))["plans"]
assert [p for _, p in changes] == [plans[0]["path_m"], plans[1]["path_m"]], changes
assert changes[1][0] >= plans[1]["step"] * 1_000_000, (changes, plans[1]["step"])  # never before the tool's step
print("run.mcap's desired path:", changes)
PY
fi
pass "dimension $DIM: the tool's plans (the scenario's, then each accepted command's from the step it applied it) are what the station records and draws"
