#!/usr/bin/env bash
# (2) Disturbances injected from the ground station move the base as commanded and are recorded: base.csv
# is checked against the scenario's sinusoid until each command's start and the commanded sinusoid (x) and
# step (y) after a 1 s blend, computed here independently of the code; the base never jumps.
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
# The scenario's disturbance (paper.yaml: 0.1 sin t on x and y) acts until each command's start; from there the
# base goes over to the command in T = 1 s (core::kDisturbanceBlendS) along the quintic q with q, q', q'' equal
# to the old minus the new disturbance at the start and 0 at start + T: solved here by Cramer's rule.
T = 1.0
def blend(d0, d1, d2, tau):
    if tau >= T: return 0.0
    a0, a1, a2 = d0, d1, d2 / 2
    # q(T) = q'(T) = q''(T) = 0 for a3, a4, a5.
    A = [[T**3, T**4, T**5], [3*T**2, 4*T**3, 5*T**4], [6*T, 12*T**2, 20*T**3]]
    b = [-(a0 + a1*T + a2*T**2), -(a1 + 2*a2*T), -(2*a2)]
    det = lambda m: (m[0][0]*(m[1][1]*m[2][2]-m[1][2]*m[2][1]) - m[0][1]*(m[1][0]*m[2][2]-m[1][2]*m[2][0])
                     + m[0][2]*(m[1][0]*m[2][1]-m[1][1]*m[2][0]))
    D = det(A)
    a = []
    for j in range(3):
        m = [row[:] for row in A]
        for i in range(3): m[i][j] = b[i]
        a.append(det(m) / D)
    return a0 + a1*tau + a2*tau**2 + a[0]*tau**3 + a[1]*tau**4 + a[2]*tau**5
def old(t): return 0.1 * math.sin(t), 0.1 * math.cos(t), -0.1 * math.sin(t)
def new_x(t):
    s, c = math.sin(3.0 * (t - 2.0) + 0.5), math.cos(3.0 * (t - 2.0) + 0.5)
    return 0.3 * s, 0.9 * c, -2.7 * s
o, n = old(2.0), new_x(2.0)
dx = [o[i] - n[i] for i in range(3)]
o = old(4.0)
dy = [o[0] + 0.2, o[1], o[2]]
rows = list(csv.DictReader(open(sys.argv[1])))
hover_x, hover_y = 0.0, 0.0  # paper.yaml base.hover_position_m
checked = 0
jump = 0.0
prev = None
for r in rows:
    t = float(r["t_s"])
    x, y = float(r["x_m"]), float(r["y_m"])
    want_x = hover_x + (old(t)[0] if t < 2.0 else new_x(t)[0] + blend(*dx, t - 2.0))
    want_y = hover_y + (old(t)[0] if t < 4.0 else -0.2 + blend(*dy, t - 4.0))
    assert abs(x - want_x) < 1e-9, ("x", t, x, want_x)
    assert abs(y - want_y) < 1e-9, ("y", t, y, want_y)
    if t >= 5.0:
        assert abs(y - (hover_y - 0.2)) < 1e-12 and abs(float(r["vy_mps"])) < 1e-12, (t, r["y_m"], r["vy_mps"])
    if prev is not None: jump = max(jump, abs(x - prev[0]), abs(y - prev[1]))
    prev = (x, y)
    checked += 1
assert checked > 9000, checked
assert jump < 1e-3, ("the base moved %.4f m in one step" % jump)
acks = [c["ack"] for c in json.load(open(sys.argv[2]))["commands"]]
assert len(acks) == 2 and all(a["accepted"] for a in acks), acks
print("checked", checked, "rows; largest move in one step %.2e m" % jump)
PY
pass "base follows the commanded sinusoid and step; acks recorded in summary.json"
