#pragma once
/// @file scenario.hpp
/// Every parameter of a run. Loaded from YAML by tandem_io (common/io) and validated here once:
/// validate() throws std::invalid_argument with the key path and value, e.g.
/// "scenario.cable.length_m = -1: must be > 0".
#include <string>
#include <vector>

#include "tandem/core/cable.hpp"
#include "tandem/core/catenary.hpp"
#include "tandem/core/controller.hpp"
#include "tandem/core/disturbance.hpp"
#include "tandem/core/trajectory.hpp"
#include "tandem/core/uav.hpp"

namespace tandem::core {

enum class BaseMode {
  kKinematic,  ///< the paper's: hovers at a point, the disturbance displaces its position
  kDynamic,    ///< planar UAV with a catenary-cancelling hover controller; disturbance is a force
};
const char* to_string(BaseMode m);  ///< "kinematic" / "dynamic"

struct GuardParams {
  double max_distance_m{9.0};   ///< L*: a goal whose distance to the base reaches this is refused (< L)
  double tilt_margin_rad{0.2};  ///< delta: a goal whose commanded |beta^c| reaches pi/2 - delta is refused
};

struct ToolScenario {
  PlanarUavParams body{};
  Vec2 initial_position_m{5.0, 0.0};
  ControllerKind controller{ControllerKind::kEhgo};
  TrackingGains gains{};
  EhgoParams ehgo{};
  std::vector<Waypoint> waypoints{};  ///< absolute world positions
};

struct BaseScenario {
  BaseMode mode{BaseMode::kKinematic};
  Vec2 hover_position_m{0.0, 0.0};
  PlanarUavParams body{4.0, 0.15, 9.81};  ///< dynamic mode only
  TrackingGains gains{4.0, 4.0, 400.0, 40.0};  ///< dynamic mode only
  PlanarDisturbance disturbance{};
};

/// What a run's record measures, beside the whole run (recording only: no model reads it).
struct MetricsScenario {
  double window_start_s{5.0};  ///< the paper's window for the tracking RMS: 5 s <= t <= 10 s
  double window_end_s{10.0};
};

struct Scenario {
  std::string name{"unnamed"};
  double duration_s{10.0};
  double control_period_s{0.001};
  double g_mps2{9.81};
  CableParams cable{};
  GuardParams guard{};
  ToolScenario tool{};
  BaseScenario base{};
  MetricsScenario metrics{};
  /// Key paths the scenario file omitted, whose defaults were used ("scenario.cable.damping_ratio").
  /// A record of where the values came from, not a parameter: not part of the scenario's hash.
  std::vector<std::string> defaults_used{};

  /// Number of control steps: round(duration / period).
  long long steps() const;
  /// Controller parameters of the tool as derived from the scenario.
  ControllerParams tool_controller_params() const;
  /// The catenary parameters matching the cable.
  CatenaryParams catenary() const;
};

/// Throws std::invalid_argument "scenario.<path> = <value>: <rule>" for the first bad field.
void validate(const Scenario& s);

/// Where the base is at t = 0: the hover point, displaced by the kinematic disturbance at t = 0.
Vec2 initial_base_position(const Scenario& s);

}  // namespace tandem::core
