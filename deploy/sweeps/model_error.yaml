# 500 runs with +-20 % error of the controllers' model of the tool's mass and inertia and of the cable's
# density (uniform, independent), both controllers meeting the same 500 draws. The plant keeps paper.yaml's
# values; the controller's feed-forward and feedback linearisation use the drawn ones (docs/MODEL.md,
# "Model error" and "Studies").
#   build/bin/tandem-sweep deploy/sweeps/model_error.yaml --out runs/sweep-model-error
# The divergence bound is 5 m, not the default 1 m: under model error SF's error stays bounded but passes 1 m
# in about a third of the draws (a steady sag of (M - M^) g / (M^ k1), 0.6 m at M^ = 1.2 kg, on top of its
# 0.36 m peak with an exact model), and the study measures it rather than cutting it off.
scenario: ../scenarios/paper.yaml
name: controller model error +-20 % (paper.yaml)
controllers: [sf, ehgo]
limits: {max_error_m: 5.0}
monte_carlo:
  runs: 500
  seed: 2026
  vary:
    tool.controller_model.mass_kg: {uniform: [1.2, 1.8]}            # 1.5 kg +-20 %
    tool.controller_model.inertia_kgm2: {uniform: [0.024, 0.036]}   # 0.03 kg m^2 +-20 %
    tool.controller_model.cable_lambda_kgpm: {uniform: [0.4, 0.6]}  # 0.5 kg/m +-20 %
