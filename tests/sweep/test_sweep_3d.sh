#!/usr/bin/env bash
# A 3-D study: a sweep on paper3d.yaml with a grid over tool.ehgo.epsilon_s, both controllers and a Monte Carlo
# over the believed mass and inertia (the inertia vector scaled by one drawn factor) gives the same results.csv,
# byte for byte, with --jobs 1, --jobs 2 and as two shards merged; a kept run is tandem-sim's run of the scenario
# file with that run's values written in (tool.csv, base.csv, cable.csv byte-identical; metrics equal
# summary.json's); and the SF runs obey the geometric SF law's closed-loop error equation with the believed mass
# drawn (docs/MODEL.md, Model error), integrated over 5-10 s.
# Usage: test_sweep_3d.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
. "$(dirname "$0")/lib.sh"
short_scenario paper3d 2 >/dev/null
cat >"$WORK/mc3d.yaml" <<'YAML'
scenario: paper3d_2.yaml
grid:
  tool.ehgo.epsilon_s: {values: [0.01, 0.005], scale: log}
controllers: [sf, ehgo]
monte_carlo:
  runs: 3
  seed: 21
  vary:
    tool.controller_model.mass_kg: {normal: {mean: 1.5, std: 0.15, min: 1.2, max: 1.8}}
    tool.controller_model.inertia_kgm2: {scale: {uniform: [0.8, 1.2]}, of: [0.03, 0.03, 0.05]}
limits: {max_error_m: 2.0}
YAML
run() { "$SWEEP" "$WORK/mc3d.yaml" --out "$WORK/$1" "${@:2}" >"$WORK/$1.out" 2>&1 || fail "sweep $*: $(cat "$WORK/$1.out")"; }
run j1 --jobs 1
run j2 --jobs 2 --keep-runs
run s1 --shard 1/2 --jobs 1
run s2 --shard 2/2 --jobs 2
"$SWEEP" merge "$WORK/s1" "$WORK/s2" --out "$WORK/merged" >"$WORK/merge.out" 2>&1 || fail "merge: $(cat "$WORK/merge.out")"
[ "$(wc -l <"$WORK/j1/results.csv")" -eq 13 ] || fail "want 12 rows: $(cat "$WORK/j1/results.csv")"
cmp "$WORK/j1/results.csv" "$WORK/j2/results.csv" || fail "--jobs 1 and --jobs 2 differ"
cmp "$WORK/j1/results.csv" "$WORK/merged/results.csv" || fail "the merged shards differ from --jobs 1"
python3 - "$WORK/j1/results.csv" <<'PY' || fail "results.csv"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
for r in rows:
    assert r["status"] == "ok", r
    j = [float(x) for x in r["tool.controller_model.inertia_kgm2"].strip("[]").split(",")]
    f = j[0] / 0.03  # one factor for the three moments: the ratios are the plant's
    assert 0.8 <= f <= 1.2 and abs(j[1] / 0.03 - f) < 1e-15 and abs(j[2] / 0.05 - f) < 1e-15, j
    assert 0.0 < float(r["peak_tilt_rad"]) < 1.37 and float(r["peak_tension_n"]) > 0 and float(r["peak_thrust_n"]) > 0, r
# Draw j is the same at every grid point (paired draws); the three draws differ.
by_draw = {}
for i, r in enumerate(rows):
    by_draw.setdefault(i % 3, set()).add((r["tool.controller_model.mass_kg"], r["tool.controller_model.inertia_kgm2"]))
assert all(len(v) == 1 for v in by_draw.values()) and len({next(iter(v)) for v in by_draw.values()}) == 3, by_draw
PY

# Run 7 (epsilon 0.005, sf, draw 1) against tandem-sim on the scenario file with its values written in.
python3 - "$WORK/j1/results.csv" "$WORK/paper3d_2.yaml" "$WORK/run7.yaml" <<'PY' || fail "writing run 7's scenario"
import csv, sys, yaml
r = list(csv.DictReader(open(sys.argv[1])))[7]
s = yaml.safe_load(open(sys.argv[2]))
t = s["tool"]
t["ehgo"]["epsilon_s"] = float(r["tool.ehgo.epsilon_s"])
t["controller"] = r["tool.controller"]
t["controller_model"] = {"mass_kg": float(r["tool.controller_model.mass_kg"]),
                         "inertia_kgm2": [float(x) for x in r["tool.controller_model.inertia_kgm2"].strip("[]").split(",")]}
yaml.safe_dump(s, open(sys.argv[3], "w"))
PY
"$BIN/tandem-sim" "$WORK/run7.yaml" --out "$WORK/sim7" >"$WORK/sim7.out" 2>&1 || fail "tandem-sim: $(cat "$WORK/sim7.out")"
for f in tool.csv base.csv cable.csv; do
  cmp "$WORK/j2/runs/7/$f" "$WORK/sim7/$f" || fail "run 7's $f differs from tandem-sim's"
done
python3 - "$WORK/j1/results.csv" "$WORK/sim7/summary.json" "$WORK/j2/runs/7/summary.json" <<'PY' || fail "run 7's metrics"
import csv, json, sys
r = list(csv.DictReader(open(sys.argv[1])))[7]
sim = json.load(open(sys.argv[2]))["controllers"][r["tool.controller"]]
kept = json.load(open(sys.argv[3]))
for key in ("rms_error_m", "max_error_m", "final_error_m"):
    assert float(r[key]) == sim[key], (key, r[key], sim[key])
assert r["rms_error_5_10_m"] == "" and sim["rms_error_5_10_m"] is None  # 2 s: no step in the 5-10 s window
assert kept["saturation"]["thrust_steps"] == 0 and kept["saturation"]["tilt_clamped_steps"] == 0, kept["saturation"]
PY

# The SF runs obey the closed-loop error equation of the geometric SF law with the believed mass M^ (not the
# plant's M): with F = M^ (q1d'' + k1 e + k2 e' + g e_z) + T^c, e = q1^d - q1, and the plant M q1'' = F - M g e_z - T,
#   M e'' + M^ k2 e' + M^ k1 e = (M - M^) g e_z + T - T^c        (T = -force on the tool; q1d'' = 0 after 5 s)
# integrated over 5-10 s on each axis: M [e']_5^10 + M^ k2 [e]_5^10 + M^ k1 int e dt = int ((M - M^) g e_z + T - T^c) dt,
# e' by central differences. Without the base's disturbance, SF (no estimate of sigma), 10 s, three draws of the
# believed mass and inertia. Tolerance 2e-3 N s + 1e-3 of the right side: the thrust axis follows R_d through the
# attitude loop (K3, K4) rather than at once, and the differences are of 1 ms steps (measured: at most 9e-4 N s
# on x, y; 2e-4 on z). The plant's M in the law's place would be off by (M^ - M) k1 int e dt, 0.6-1.3 N s on z here.
short_scenario paper3d 10 >/dev/null
cat >"$WORK/rest.yaml" <<'YAML'
scenario: paper3d_10.yaml
set:
  tool.controller: sf
  base.disturbance.x.amplitude_m: 0
  base.disturbance.y.amplitude_m: 0
  base.disturbance.z.amplitude_m: 0
grid:
  tool.ehgo.epsilon_s: [0.01]
monte_carlo:
  runs: 3
  seed: 4
  vary:
    tool.controller_model.mass_kg: {uniform: [1.2, 1.8]}
    tool.controller_model.inertia_kgm2: {scale: {uniform: [0.8, 1.2]}, of: [0.03, 0.03, 0.05]}
YAML
"$SWEEP" "$WORK/rest.yaml" --out "$WORK/rest" --keep-runs >"$WORK/rest.out" 2>&1 || fail "rest sweep: $(cat "$WORK/rest.out")"
python3 - "$WORK/rest" <<'PY' || fail "the SF runs do not obey the error equation with the believed mass"
import csv, sys
M, g, k1, k2, dt = 1.5, 9.81, 4.0, 4.0, 0.001
rows = list(csv.DictReader(open(sys.argv[1] + "/results.csv")))
assert len(rows) == 3 and all(r["status"] == "ok" for r in rows), rows
for i, r in enumerate(rows):
    Mh = float(r["tool.controller_model.mass_kg"])
    tl = list(csv.DictReader(open(f"{sys.argv[1]}/runs/{i}/tool.csv")))
    assert len(tl) == 10000 and abs(float(tl[5000]["t_s"]) - 5.0) < 1e-9
    e = [[float(t[a + "d_m"]) - float(t[a + "_m"]) for a in "xyz"] for t in tl]
    rhs = [[-float(t[f"cable_f{a}_on_tool_n"]) - float(t[f"catenary_t{a}_n"]) + (M - Mh) * g * (a == "z") for a in "xyz"]
           for t in tl]
    a, b = 5000, len(tl) - 2
    for ax in range(3):
        de = lambda k: (e[k + 1][ax] - e[k - 1][ax]) / (2 * dt)
        lhs = M * (de(b) - de(a)) + Mh * k2 * (e[b][ax] - e[a][ax]) + Mh * k1 * sum(e[k][ax] for k in range(a, b)) * dt
        right = sum(rhs[k][ax] for k in range(a, b)) * dt
        print(f"M^ = {Mh:.4f} kg, {'xyz'[ax]}: {lhs:.6f} = {right:.6f} N s ({lhs - right:.1e})")
        assert abs(lhs - right) <= 2e-3 + 1e-3 * abs(right), (i, ax, lhs, right)
PY
echo "PASS: a 3-D sweep's results.csv is the same with --jobs 1, --jobs 2 and two shards merged; its run is tandem-sim's; SF obeys its error equation with the believed mass"
