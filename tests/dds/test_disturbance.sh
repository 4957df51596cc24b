#!/usr/bin/env bash
# (2) Disturbances injected from the ground station move the base as commanded and are recorded: base.csv
# is checked against the commanded sinusoid (x) and step (y), computed here independently of the code.
source "$(dirname "$0")/lib.sh"
cat >"$WORK/commands.txt" <<'CMDS'
# axis x: 0.3 sin(3 (t - 2) + 0.5) from t = 2 s; axis y: -0.2 from t = 4 s
disturb x sin 0.3 3.0 0.5 2.0
disturb y step -0.2 4.0
CMDS
TANDEM_BIN_DIR="$BIN" timeout 120 "$SRC/deploy/launch.sh" "$PAPER" --domain "$DOMAIN" "${TOLERANT[@]}" --out "$WORK/run" \
  --commands "$WORK/commands.txt" </dev/null >"$WORK/launch.out" 2>&1
status=$?
[ $status -eq 0 ] || fail "launch.sh exited $status: $(tail -20 "$WORK/launch.out")"
grep -q "ack 1: accepted by tandem-base-uav" "$WORK/launch.out" || fail "no acceptance of command 1: $(grep ack "$WORK/launch.out")"
grep -q "ack 2: accepted by tandem-base-uav" "$WORK/launch.out" || fail "no acceptance of command 2"
python3 - "$WORK/run/base.csv" "$WORK/run/summary.json" <<'PY' || fail "base.csv does not follow the commanded disturbance"
import csv, json, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
hover_x, hover_y = 0.0, 0.0  # paper.yaml base.hover_position_m
checked = 0
for r in rows:
    t = float(r["t_s"])
    if t >= 2.0:
        want = hover_x + 0.3 * math.sin(3.0 * (t - 2.0) + 0.5)
        assert abs(float(r["x_m"]) - want) < 1e-9, (t, r["x_m"], want)
        checked += 1
    if t >= 4.0:
        assert abs(float(r["y_m"]) - (hover_y - 0.2)) < 1e-12, (t, r["y_m"])
        assert abs(float(r["vy_mps"])) < 1e-12, (t, r["vy_mps"])
assert checked > 7000, checked
acks = [c["ack"] for c in json.load(open(sys.argv[2]))["commands"]]
assert len(acks) == 2 and all(a["accepted"] for a in acks), acks
print("checked", checked, "rows")
PY
pass "base follows the commanded sinusoid and step; acks recorded in summary.json"
