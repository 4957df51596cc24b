# Cable length 6-14 m against the base's disturbance amplitude 0-0.3 m (x and y, 1 rad/s as in the paper),
# both controllers (heat maps; docs/MODEL.md, "Studies").
# The paper's goal (7, 2) is 7.3 m from the base, out of a 6 m cable's reach: the same +2 m, +2 m move starts
# at (3, 0) here, and the guard's L* is 5.6 m (< L for every length), so every length flies the same task.
#   build/bin/tandem-sweep deploy/sweeps/cable_disturbance.yaml --out runs/sweep-cable-disturbance
scenario: ../scenarios/paper.yaml
name: cable length x disturbance amplitude (move (3,0) -> (5,2))
set:
  tool.initial_position_m: [3.0, 0.0]
  tool.waypoints[0].position_m: [5.0, 2.0]
  guard.max_distance_m: 5.6
grid:
  cable.length_m: {from: 6, to: 14, steps: 9}
  disturbance_amplitude_m:
    keys: [base.disturbance.x.amplitude_m, base.disturbance.y.amplitude_m]
    from: 0
    to: 0.3
    steps: 7
controllers: [sf, ehgo]
