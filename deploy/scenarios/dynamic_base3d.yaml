# paper3d.yaml with the dynamic base UAV (docs/MODEL.md, "Three dimensions"): a rigid-body multirotor with its
# own hover law, the 3-D state feedback that cancels the catenary force of the cable on it, instead of the
# paper's kinematic base; the disturbance is a force on it per axis rather than a displacement: 2 N sinusoids
# in x, y and z, the force that moves the 4 kg base by the paper's 0.1 m (the hover law's closed loop,
# |F| / (M |K1 - w^2 + i K2 w|) = 2 / (4 * 5) m at w = 1 rad/s; dynamic_base.yaml's in the plane). Everything
# else is paper3d.yaml's.
name: dynamic_base3d
dimension: 3
duration_s: 10.0
control_period_s: 0.001
g_mps2: 9.81

cable:
  length_m: 10.0
  lambda_kgpm: 0.5
  segments: 10
  axial_stiffness_n: 1.0e5
  damping_ratio: 0.5

guard:
  max_distance_m: 9.5         # L* < L
  tilt_margin_rad: 0.2        # delta: the thrust axis's tilt must stay below pi/2 - delta

tool:
  mass_kg: 1.5
  inertia_kgm2: [0.03, 0.03, 0.05]   # J_yy = the planar I; the yaw axis heavier
  max_thrust_n: 60.0
  max_torque_nm: 2.0
  initial_position_m: [5.0, 0.0, 0.0]
  initial_yaw_rad: 0.0
  controller: ehgo
  gains: {k1_per_s2: 4.0, k2_per_s: 4.0, k3_per_s2: 400.0, k4_per_s: 40.0}   # attitude: k_R = K3 J, k_Omega = K4 J
  ehgo:
    epsilon_s: 0.01
    rho1: 3.0
    rho2: 3.0
    rho3: 1.0
    max_velocity_error_mps: 10.0
    max_sigma_mps2: 30.0
    max_beta_rate_error_radps: 20.0   # in 3-D: bound the attitude chains of each body axis
    max_sigma_beta_radps2: 2000.0
  waypoints:
    - {position_m: [7.0, 1.5, 2.0], duration_s: 5.0, yaw_rad: 0.0}

base:
  mode: dynamic
  hover_position_m: [0.0, 0.0, 0.0]
  hover_yaw_rad: 0.0                 # the yaw its hover law holds, about z
  mass_kg: 4.0
  inertia_kgm2: [0.15, 0.15, 0.25]
  max_thrust_n: 150.0
  max_torque_nm: 10.0
  gains: {k1_per_s2: 4.0, k2_per_s: 4.0, k3_per_s2: 400.0, k4_per_s: 40.0}   # attitude: k_R = K3 J, k_Omega = K4 J
  disturbance:
    x: {kind: sinusoid, amplitude_n: 2.0, angular_frequency_radps: 1.0, phase_rad: 0.0, start_s: 0.0}
    y: {kind: sinusoid, amplitude_n: 2.0, angular_frequency_radps: 1.0, phase_rad: 0.0, start_s: 0.0}
    z: {kind: sinusoid, amplitude_n: 2.0, angular_frequency_radps: 1.0, phase_rad: 0.0, start_s: 0.0}

metrics:
  window_s: [5.0, 10.0]
