#pragma once
/// @file scenario.hpp
/// Every parameter of a run, as the scenario file gives it: loaded from YAML by tandem_io (common/io) and
/// validated here once: validate() throws std::invalid_argument with the key path and value, e.g.
/// "scenario.cable.length_m = -1: must be > 0". The components never keep a Scenario: each gets its own
/// params, built from it in one place (tandem/core/component_params.hpp).
#include <optional>
#include <string>
#include <vector>

#include "tandem/core/catenary.hpp"
#include "tandem/core/component_params.hpp"
#include "tandem/core/controller.hpp"
#include "tandem/core/disturbance.hpp"
#include "tandem/core/sim_clock.hpp"
#include "tandem/core/trajectory.hpp"

namespace tandem::core {

/// scenario.tool.controller_model.*: what the tool's controller believes, each key the file omits being the
/// plant's value (an empty optional here; tool_controller_model() resolves them), so a scenario without the
/// section has no model error.
struct ControllerModelScenario {
  std::optional<double> mass_kg;            ///< default: tool.mass_kg
  std::optional<double> inertia_kgm2;       ///< default: tool.inertia_kgm2 (planar; 3-D: SpaceScenario's)
  std::optional<double> cable_lambda_kgpm;  ///< default: cable.lambda_kgpm
  std::optional<double> cable_length_m;     ///< default: cable.length_m
};

struct ToolScenario {
  BodyParams body{};  ///< scenario.tool.mass_kg, scenario.tool.inertia_kgm2 (the plant)
  ControllerModelScenario controller_model{};
  Vec2 initial_position_m{5.0, 0.0};
  ControllerKind controller{ControllerKind::kEhgo};
  TrackingGains gains{};
  EhgoParams ehgo{};
  std::vector<Waypoint> waypoints{};  ///< absolute world positions
};

struct BaseScenario {
  BaseMode mode{BaseMode::kKinematic};
  Vec2 hover_position_m{0.0, 0.0};
  BodyParams body{4.0, 0.15};  ///< dynamic mode only
  TrackingGains gains{4.0, 4.0, 400.0, 40.0};  ///< dynamic mode only
  PlanarDisturbance disturbance{};
};

/// dimension: 3 only (world x, y horizontal, z up): the keys whose planar form is a 2-vector or a scalar
/// inertia, in their 3-D form, and the keys only 3-D has. The planar sections above keep the rest (cable,
/// guard, gains, ehgo, controller_model's mass and cable, metrics), read by both dimensions.
struct SpaceScenario {
  Vec3 tool_initial_position_m{5.0, 0.0, 0.0};       ///< scenario.tool.initial_position_m
  double tool_initial_yaw_rad{0.0};                  ///< scenario.tool.initial_yaw_rad
  Vec3 tool_inertia_kgm2{0.03, 0.03, 0.05};          ///< scenario.tool.inertia_kgm2 [Ixx, Iyy, Izz]
  double tool_max_thrust_n{60.0};                    ///< scenario.tool.max_thrust_n
  double tool_max_torque_nm{2.0};                    ///< scenario.tool.max_torque_nm (each body axis)
  /// scenario.tool.controller_model.inertia_kgm2 [Ixx, Iyy, Izz]: the believed principal moments; the file
  /// omits it: the plant's (tool_inertia_kgm2)
  std::optional<Vec3> tool_believed_inertia_kgm2{};
  std::vector<YawWaypoint3> waypoints{};             ///< scenario.tool.waypoints, absolute world positions
  Vec3 base_hover_position_m{0.0, 0.0, 0.0};         ///< scenario.base.hover_position_m
  double base_hover_yaw_rad{0.0};                    ///< scenario.base.hover_yaw_rad (dynamic base; 3-D only)
  /// scenario.base.disturbance.{x, y, z}: [m] for the kinematic base, [N] for the dynamic one (as planar)
  SpatialDisturbance base_disturbance{};
  // The dynamic base's 3-D forms (its mass and gains are base.mass_kg and base.gains, as planar).
  Vec3 base_inertia_kgm2{0.15, 0.15, 0.25};          ///< scenario.base.inertia_kgm2 [Ixx, Iyy, Izz]
  double base_max_thrust_n{150.0};                   ///< scenario.base.max_thrust_n (3-D only)
  double base_max_torque_nm{10.0};                   ///< scenario.base.max_torque_nm (each body axis; 3-D only)
};

/// What a run's record measures, beside the whole run (recording only: no model reads it).
struct MetricsScenario {
  double window_start_s{5.0};  ///< the paper's window for the tracking RMS: 5 s <= t <= 10 s
  double window_end_s{10.0};
};

struct Scenario {
  std::string name{"unnamed"};
  int dimension{2};  ///< scenario.dimension: 2 (the paper's plane, x horizontal, y up) or 3 (space, below)
  double duration_s{10.0};
  double control_period_s{0.001};
  double gravity_mps2{9.81};  ///< scenario.g_mps2: the run's one gravity, copied into each component's params
  CableProperties cable{};
  GuardParams guard{};
  ToolScenario tool{};
  BaseScenario base{};
  MetricsScenario metrics{};
  SpaceScenario space{};  ///< dimension 3 only (its defaults otherwise, never read)
  /// Key paths the scenario file omitted, whose defaults were used ("scenario.cable.damping_ratio").
  /// A record of where the values came from, not a parameter: not part of the scenario's hash.
  std::vector<std::string> defaults_used{};

  /// Number of control steps: round(duration / period).
  long long steps() const;
  /// The run's clock: dt_s = control_period_s.
  SimClock clock() const { return SimClock{control_period_s}; }
  /// The catenary parameters matching the cable.
  CatenaryParams catenary() const;
};

/// Throws std::invalid_argument "scenario.<path> = <value>: <rule>" for the first bad field: the run-wide
/// keys, then base_uav_params(s), cable_sim_params(s) and tool_uav_params(s) through their validate() (dimension
/// 2), or space_run_params(s).validate() (dimension 3).
void validate(const Scenario& s);

}  // namespace tandem::core
