#!/usr/bin/env bash
# Disturbance commands in a distributed 3-D lockstep run (paper3d.yaml, 10 s; its kinematic base displaced by
# 0.1 sin t on x, y and z), from a commands file: 'disturb z sin 0.2 3 0.5 2' (0.2 sin(3 (t - 2) + 0.5) from 2 s)
# switches z over to a new sinusoid, 'disturb x off 7' switches x off from 7 s. Both are acknowledged by
# tandem-base-uav; each acts from max(its start, the time of the step the base applied it: its CommandAck's step).
# base.csv is checked against the truth computed here independently of the code: per axis, the scenario's sinusoid
# until the switch, then the new disturbance after a 1 s blend (core::kDisturbanceBlendS: the quintic whose value,
# rate and acceleration equal the old minus the new disturbance at the switch and 0 one second later, solved by
# Cramer's rule); y stays the scenario's; the base never jumps. Before the first switch the records are
# tandem-sim's of the scenario (commands absent, the run is today's), byte for byte. A z disturbance beyond the
# cable's length is refused by the station, naming the key and the limit.
source "$(dirname "$0")/lib.sh"
P3="$SRC/deploy/scenarios/paper3d.yaml"
cp "$P3" "$WORK/paper3d.yaml"
printf '%s\n' "disturb z sin 0.2 3 0.5 2" "disturb x off 7" "disturb z step 20" >"$WORK/commands.txt"
"$BIN/tandem-sim" "$WORK/paper3d.yaml" --out "$WORK/sim" >"$WORK/sim.out" 2>&1 || fail "tandem-sim failed: $(cat "$WORK/sim.out")"
TANDEM_BIN_DIR="$BIN" timeout 150 "$SRC/deploy/launch.sh" "$WORK/paper3d.yaml" --domain "$DOMAIN" "${TOLERANT[@]}" \
  --out "$WORK/run" --commands "$WORK/commands.txt" </dev/null >"$WORK/launch.out" 2>&1
status=$?
[ $status -eq 0 ] || fail "launch.sh exited $status: $(tail -20 "$WORK/launch.out")"
for id in 1 2; do
  grep -Eq "ack $id: accepted by tandem-base-uav at step [0-9]+" "$WORK/launch.out" ||
    fail "no acceptance of command $id: $(grep -E 'ack|error|command' "$WORK/launch.out")"
done
grep -qF "error: disturb: disturbance.z.amplitude_m = 20: |A| must be < cable.length_m = 10 m (peak displacement)" \
  "$WORK/launch.out" || fail "the z step beyond the cable's length was not refused: $(grep -E 'ack|error' "$WORK/launch.out")"
! grep -q "ack 3:\|command 3 sent" "$WORK/launch.out" || fail "a command refused by the station was sent"
grep -qF "10000 of 10000 steps" "$WORK/launch.out" || fail "the run did not complete: $(tail -5 "$WORK/launch.out")"
python3 - "$WORK/run" "$WORK/sim" <<'PY' || fail "base.csv does not follow the commanded disturbances (above)"
import csv, json, math, sys
run, sim = sys.argv[1], sys.argv[2]
T, dt = 1.0, 1e-3
acks = {c["id"]: c["ack"] for c in json.load(open(f"{run}/summary.json"))["commands"]}
assert len(acks) == 2 and all(a["accepted"] and a["by"] == "tandem-base-uav" for a in acks.values()), acks
k1, k2 = acks[1]["step"], acks[2]["step"]
assert 0 <= k1 < 10000 and 0 <= k2 < 10000, (k1, k2)

def sinus(a, w, phi, t0):  # value, rate, acceleration of a sin(w (t - t0) + phi)
    return lambda t: (a * math.sin(w * (t - t0) + phi), a * w * math.cos(w * (t - t0) + phi),
                      -a * w * w * math.sin(w * (t - t0) + phi))
off = lambda t: (0.0, 0.0, 0.0)

def quintic(m):  # coefficients of q on [0, T]: q, q', q'' = m at 0, 0 at T
    a0, a1, a2 = m[0], m[1], m[2] / 2
    A = [[T**3, T**4, T**5], [3*T**2, 4*T**3, 5*T**4], [6*T, 12*T**2, 20*T**3]]
    b = [-(a0 + a1*T + a2*T**2), -(a1 + 2*a2*T), -(2*a2)]
    det = lambda M: (M[0][0]*(M[1][1]*M[2][2]-M[1][2]*M[2][1]) - M[0][1]*(M[1][0]*M[2][2]-M[1][2]*M[2][0])
                     + M[0][2]*(M[1][0]*M[2][1]-M[1][1]*M[2][0]))
    D = det(A)
    rest = [det([[b[i] if c == j else A[i][c] for c in range(3)] for i in range(3)]) / D for j in range(3)]
    return [a0, a1, a2] + rest

def poly(c, tau):  # value, rate, acceleration
    return (sum(ci * tau**i for i, ci in enumerate(c)), sum(i * ci * tau**(i-1) for i, ci in enumerate(c) if i),
            sum(i * (i-1) * ci * tau**(i-2) for i, ci in enumerate(c) if i > 1))

class Axis:  # the scenario's 0.1 sin t, then one switch at max(now, start) blended over T
    def __init__(self):
        self.old, self.new, self.begin, self.c = sinus(0.1, 1.0, 0.0, 0.0), None, math.inf, None
    def at(self, t):
        if t < self.begin: return self.old(t)
        v = self.new(t)
        if t >= self.begin + T: return v
        q = poly(self.c, t - self.begin)
        return tuple(v[i] + q[i] for i in range(3))
    def switch(self, f, now, start):
        self.begin, self.new = max(now, start), f
        was, will = self.old(self.begin), f(self.begin)
        self.c = quintic([was[i] - will[i] for i in range(3)])
        return round(self.begin / dt)
x, y, z = Axis(), Axis(), Axis()
k_on = z.switch(sinus(0.2, 3.0, 0.5, 2.0), k1 * dt, 2.0)
k_off = x.switch(off, k2 * dt, 7.0)

base = list(csv.DictReader(open(f"{run}/base.csv")))
assert len(base) == 10000, len(base)
worst = jump = 0.0
prev = None
for r in base:
    k, t = int(r["step"]), float(r["t_s"])
    for name, axis in (("x", x), ("y", y), ("z", z)):
        p, v = float(r[f"{name}_m"]), float(r[f"v{name}_mps"])
        want = axis.at(t)
        worst = max(worst, abs(p - want[0]), abs(v - want[1]))
        assert abs(p - want[0]) < 1e-9 and abs(v - want[1]) < 1e-9, (name, k, t, p, v, want)
    if k < k_on:  # the scenario's, as tandem-sim computes it
        assert abs(float(r["z_m"]) - 0.1 * math.sin(t)) < 1e-12, ("z before the switch", k, r["z_m"])
    if t >= k_off * dt + T:
        assert float(r["x_m"]) == 0.0 and float(r["vx_mps"]) == 0.0, ("x off", k, r["x_m"], r["vx_mps"])
    here = (float(r["x_m"]), float(r["z_m"]))
    if prev is not None: jump = max(jump, abs(here[0] - prev[0]), abs(here[1] - prev[1]))
    prev = here
assert jump < 1.5e-3, f"the base moved {jump:.4f} m in one step"
first = min(k_on, k_off)
for name in ("tool.csv", "base.csv", "cable.csv"):
    a, b = open(f"{run}/{name}").read().splitlines(), open(f"{sim}/{name}").read().splitlines()
    assert a[:first + 1] == b[:first + 1], f"{name}: rows before step {first} differ from tandem-sim's"
    assert a != b, f"{name}: the commands changed nothing"
print(f"commands applied at steps {k1} and {k2}, switching z at step {k_on} and x at step {k_off}: base.csv within "
      f"{worst:.1e} of the truth; largest move in one step {jump:.2e} m; rows 0..{first - 1} equal tandem-sim's")
PY
pass "3-D disturb z sin and x off from --commands: acknowledged by the base, flown from their steps (blend, new sinusoid, off); the run equals tandem-sim's until then; a z step beyond L refused"
