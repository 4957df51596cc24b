# The EHGO's epsilon from 0.1 s down to 1 ms (log), both controllers, on the paper's scenario (1 kHz).
# Where the sampled closed loop stops being stable is in docs/MODEL.md, "Studies".
#   build/bin/tandem-sweep deploy/sweeps/epsilon.yaml --out runs/sweep-epsilon
# 30 s rather than the paper's 10 s: near the limit the unstable mode grows slowly (e-folding in seconds) and
# a 10 s run can end before its error leaves the 1 m bound (epsilon = 2.66 ms at 1 kHz reaches it at 14 s).
scenario: ../scenarios/paper.yaml
set:
  duration_s: 30
name: epsilon (paper.yaml over 30 s, T = 1 ms)
grid:
  tool.ehgo.epsilon_s: {from: 0.1, to: 0.001, steps: 81, scale: log}
controllers: [sf, ehgo]
