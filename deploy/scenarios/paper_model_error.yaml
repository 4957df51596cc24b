# paper.yaml with a controller whose model of the tool and the cable is wrong by 20 %: the plant is the paper's
# (1.5 kg, 0.03 kg m^2, 0.5 kg/m), the controller believes a lighter tool (1.2 kg), a larger inertia
# (0.036 kg m^2) and a heavier cable (0.6 kg/m). The EHGO's sigma takes up the difference; SF keeps an offset
# (docs/MODEL.md, "Model error").
name: paper_model_error
duration_s: 10.0
control_period_s: 0.001
g_mps2: 9.81

cable:
  length_m: 10.0
  lambda_kgpm: 0.5
  segments: 10
  axial_stiffness_n: 1.0e5    # EA of a light tether with a power/fluid core
  damping_ratio: 0.5          # per-link axial damping ratio (damps the discretisation's axial ringing)

guard:
  max_distance_m: 9.5         # L* < L
  tilt_margin_rad: 0.2        # delta: |beta^c| must stay below pi/2 - delta

tool:
  mass_kg: 1.5
  inertia_kgm2: 0.03
  # What the controller believes, where it differs from the plant above: its feedback linearisation divides by
  # 1.2 kg and 0.036 kg m^2, its catenary feed-forward cancels a 0.6 kg/m cable. Keys left out (here
  # cable_length_m) are the plant's values; without the section the model is exact.
  controller_model:
    mass_kg: 1.2              # -20 %
    inertia_kgm2: 0.036       # +20 %
    cable_lambda_kgpm: 0.6    # +20 % (the plant's cable.lambda_kgpm is 0.5)
  initial_position_m: [5.0, 0.0]
  controller: ehgo
  gains: {k1_per_s2: 4.0, k2_per_s: 4.0, k3_per_s2: 400.0, k4_per_s: 40.0}
  ehgo:
    epsilon_s: 0.01
    rho1: 3.0
    rho2: 3.0
    rho3: 1.0
    max_velocity_error_mps: 10.0
    max_sigma_mps2: 30.0
    max_beta_rate_error_radps: 20.0
    max_sigma_beta_radps2: 2000.0
  waypoints:
    - {position_m: [7.0, 2.0], duration_s: 5.0}

base:
  mode: kinematic
  hover_position_m: [0.0, 0.0]
  disturbance:
    x: {kind: sinusoid, amplitude_m: 0.1, angular_frequency_radps: 1.0, phase_rad: 0.0, start_s: 0.0}
    y: {kind: sinusoid, amplitude_m: 0.1, angular_frequency_radps: 1.0, phase_rad: 0.0, start_s: 0.0}

metrics:
  window_s: [5.0, 10.0]       # rms_error_5_10_m: the tracking RMS over 5 s <= t <= 10 s (the paper's window)
