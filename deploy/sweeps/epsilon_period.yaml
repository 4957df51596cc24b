# The EHGO's epsilon (0.1 s down to 1 ms, log) against the control period (2, 1 and 0.5 ms): how the
# sampled closed loop's limit in epsilon moves with the control rate (heat map; docs/MODEL.md, "Studies").
#   build/bin/tandem-sweep deploy/sweeps/epsilon_period.yaml --out runs/sweep-epsilon-period
# 30 s rather than the paper's 10 s: near the limit the unstable mode grows slowly (e-folding in seconds) and
# a 10 s run can end before its error leaves the 1 m bound (epsilon = 2.66 ms at 1 kHz reaches it at 14 s).
scenario: ../scenarios/paper.yaml
set:
  duration_s: 30
name: epsilon x control period (paper.yaml over 30 s, EHGO)
grid:
  tool.ehgo.epsilon_s: {from: 0.1, to: 0.001, steps: 81, scale: log}
  control_period_s: {values: [0.002, 0.001, 0.0005], scale: log}
controllers: [ehgo]
