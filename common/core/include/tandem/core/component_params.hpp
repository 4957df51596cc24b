#pragma once
/// @file component_params.hpp
/// What each process component needs of a run, and nothing more: BaseUavParams (BaseUavLogic), ToolUavParams
/// (ToolLogic<Planar>), CableSimParams (CableSimLogic). A logic keeps its params, never the whole Scenario.
///
/// - Built from a Scenario here, in one place (base_uav_params, tool_uav_params, cable_sim_params): each
///   scenario key is mapped to a component's field once, in component_params.cpp (space_run_params.cpp for a
///   dimension: 3 run's SpaceRunParams), by the rules of param_rules.hpp.
/// - Time: each carries the run's SimClock (dt_s = scenario.control_period_s); every t_k is clock.t_of(k).
/// - Gravity: each carries the scenario's single g_mps2 as gravity_mps2, once; the models' parameter structs
///   (PlanarUavParams, CatenaryParams, CableParams, ControllerParams) are derived from it by the accessors
///   below, so no component holds two gravities that could disagree.
/// - validate() checks one component's params on their own (each logic's constructor calls it) and throws
///   std::invalid_argument naming the scenario key the bad value came from, as the scenario file writes it:
///   "scenario.tool.mass_kg = -1: must be > 0 and finite". The rules are the scenario's: validate(Scenario)
///   checks the run-wide keys and then calls these three.
#include <vector>

#include "tandem/core/base3d.hpp"
#include "tandem/core/cable.hpp"
#include "tandem/core/catenary.hpp"
#include "tandem/core/controller.hpp"
#include "tandem/core/controller3d.hpp"
#include "tandem/core/guard3d.hpp"
#include "tandem/core/rigid_body.hpp"
#include "tandem/core/disturbance.hpp"
#include "tandem/core/limits.hpp"
#include "tandem/core/sim_clock.hpp"
#include "tandem/core/trajectory.hpp"
#include "tandem/core/types.hpp"
#include "tandem/core/uav.hpp"

namespace tandem::core {

struct Scenario;

enum class BaseMode {
  kKinematic,  ///< the paper's: hovers at a point, the disturbance displaces its position
  kDynamic,    ///< planar UAV with a catenary-cancelling hover controller; disturbance is a force
};
const char* to_string(BaseMode m);  ///< "kinematic" / "dynamic"

/// Mass properties of one vehicle (scenario.tool.*, scenario.base.*); its gravity is the run's. The mass within
/// [limits::kMinVehicleMassKg, limits::kMaxVehicleMassKg].
struct BodyParams {
  double mass_kg{1.5};
  double inertia_kgm2{0.03};
};

/// The cable (scenario.cable.*); its gravity is the run's.
struct CableProperties {
  double length_m{10.0};
  double lambda_kgpm{0.5};
  int segments{10};
  double axial_stiffness_n{1.0e5};  ///< EA
  double damping_ratio{0.05};       ///< zeta of one link's axial mode, >= 0
};

/// What a vehicle's controller believes of the plant it flies, apart from the plant's true values: the mass
/// properties its feedback linearisation uses ((3a), (3b); (10a), (10b)) and the cable whose quasi-static tension
/// T^c its feed-forward cancels (eq. 2). The tool's is scenario.tool.controller_model.*, every key defaulting to
/// the plant's value (tool_controller_model()), so by default the model is exact. Nothing in it is planar but
/// the scalar inertia: a 3-D controller (Controller3dParams) takes mass_kg and the cable from it as they are.
struct ControllerModel {
  double mass_kg{1.5};
  double inertia_kgm2{0.03};
  double cable_lambda_kgpm{0.5};
  double cable_length_m{10.0};

  /// The catenary the controller cancels, in the run's gravity.
  CatenaryParams catenary(double g_mps2) const;
};

/// Throws "<prefix>.mass_kg = -1: must be > 0 and finite" (each field: > 0 and finite).
void validate(const ControllerModel& m, const char* prefix);

/// The tool's domain guard (Section IV-A), scenario.guard.*.
struct GuardParams {
  double max_distance_m{9.0};   ///< L*: a goal whose distance to the base reaches this is refused (< L)
  double tilt_margin_rad{0.2};  ///< delta: a goal whose commanded |beta^c| reaches pi/2 - delta is refused
};

/// The |beta^c| bound of every controller, pi/2 - delta.
double max_tilt_rad(double tilt_margin_rad);

/// Throws "scenario.control_period_s = <v>: ..." unless 0 < dt_s <= 0.1 s.
void validate(const SimClock& clock);
/// Throws "scenario.g_mps2 = <v>: must be > 0 and finite", or beyond limits::kMaxGravityMps2.
void validate_gravity(double g_mps2);

/// The base UAV (BaseUavLogic): kinematic or dynamic, with its scheduled disturbances.
struct BaseUavParams {
  SimClock clock{};
  double gravity_mps2{9.81};
  BaseMode mode{BaseMode::kKinematic};
  Vec2 hover_position_m{0.0, 0.0};
  BodyParams body{4.0, 0.15};                  ///< dynamic mode only
  TrackingGains gains{4.0, 4.0, 400.0, 40.0};  ///< dynamic mode only: the hover controller's
  double tilt_margin_rad{0.2};                 ///< dynamic mode: the hover controller's |beta^c| < pi/2 - delta
  PlanarDisturbance disturbance{};             ///< from t = 0 on, in simulation time
  double cable_length_m{10.0};                 ///< catenary (dynamic mode) and the disturbance limits
  double cable_lambda_kgpm{0.5};
  Vec2 initial_tool_position_m{5.0, 0.0};      ///< dynamic mode: trim against the catenary at t = 0

  /// Names scenario keys: scenario.base.*, scenario.guard.tilt_margin_rad, scenario.cable.length_m, ...
  void validate() const;
  /// Where the base is at t = 0: the hover point, displaced by the kinematic disturbance at t = 0.
  Vec2 initial_position_m() const;
  PlanarUavParams uav() const;
  CatenaryParams catenary() const;
  ControllerParams hover_controller() const;
  /// What a disturbance (scenario or command) is checked against.
  CommandLimits command_limits() const;
};

/// The planar tool UAV (ToolLogic<Planar>): plant, controller, trajectory and its guard. The plant is body and the
/// cable (cable_length_m, cable_lambda_kgpm); the controller and the guard use controller_model, what the tool
/// believes of them.
struct ToolUavParams {
  SimClock clock{};
  double gravity_mps2{9.81};
  BodyParams body{};  ///< the plant's true mass properties
  Vec2 initial_position_m{5.0, 0.0};
  /// Where the base is at t = 0 (BaseUavParams::initial_position_m): the trim's catenary, and what the
  /// scenario's waypoints are guarded against.
  Vec2 initial_base_position_m{0.0, 0.0};
  double cable_length_m{10.0};  ///< the true cable (catenary_cable's quasi-static stand-in for it)
  double cable_lambda_kgpm{0.5};
  ControllerModel controller_model{};  ///< what the controller and the guard believe (the plant's by default)
  GuardParams guard{};
  TrackingGains gains{};
  EhgoParams ehgo{};
  std::vector<Waypoint> waypoints{};  ///< absolute world positions, appended at t = 0

  /// Names scenario keys: scenario.tool.* (controller_model included), scenario.guard.*, scenario.cable.*;
  /// the scenario's waypoints go through the domain guard (check_guard) with the base at initial_base_position_m.
  void validate() const;
  PlanarUavParams uav() const;           ///< the plant (true body)
  CatenaryParams catenary() const;       ///< the true cable's catenary
  /// The controller's params: the believed mass and inertia (controller_model).
  ControllerParams controller() const;
  /// The catenary the controller cancels and the guard predicts with (controller_model's cable).
  CatenaryParams controller_catenary() const;
  /// The domain guard's context with the base at base_m: the tool's believed mass and cable.
  GuardContext guard_context(const Vec2& base_m) const;
};

/// The lumped-mass cable (CableSimLogic), at rest in its static equilibrium between the initial ends.
struct CableSimParams {
  SimClock clock{};
  double gravity_mps2{9.81};
  CableProperties cable{};
  Vec2 initial_base_position_m{0.0, 0.0};  ///< BaseUavParams::initial_position_m
  Vec2 initial_tool_position_m{5.0, 0.0};

  /// Names scenario keys: scenario.cable.* (including the RK4 sub-step bound at this clock).
  void validate() const;
  CableParams model() const;
};

/// A 3-D waypoint with the yaw reference it brings (scenario.tool.waypoints[i] of a dimension: 3 scenario).
struct YawWaypoint3 {
  Waypoint3 waypoint{};
  double yaw_rad{0.0};  ///< reached at the waypoint's arrival, linearly in time over its segment
};

/// A dimension: 3 run (tandem-sim's 3-D runner): the tool as a rigid body with the 3-D SF or EHGO controller,
/// the 3-D lumped-mass cable and the base (base3d.hpp: kinematic, or dynamic: a rigid body with its hover law),
/// built from the scenario here once (space_run_params).
struct SpaceRunParams {
  SimClock clock{};
  double gravity_mps2{9.81};
  CableProperties cable{};
  RigidBodyParams tool{};              ///< the plant: mass, inertia, thrust and torque bounds, the run's gravity
  ControllerModel controller_model{};  ///< believed mass and cable (its scalar inertia is the planar one, unused)
  /// The believed principal moments (scenario.tool.controller_model.inertia_kgm2; the plant's by default): what
  /// the 3-D controller's attitude law and observer use for J (controller()).
  Vec3 controller_inertia_kgm2{0.03, 0.03, 0.05};
  GuardParams guard{};
  TrackingGains gains{};
  EhgoParams ehgo{};
  Vec3 initial_tool_position_m{5.0, 0.0, 0.0};
  double initial_yaw_rad{0.0};
  std::vector<YawWaypoint3> waypoints{};
  Vec3 hover_position_m{Vec3::Zero()};
  double hover_yaw_rad{0.0};  ///< the dynamic base's yaw reference (scenario.base.hover_yaw_rad)
  BaseMode base_mode{BaseMode::kKinematic};
  /// The dynamic base's plant and bounds (scenario.base.mass_kg, inertia_kgm2, max_thrust_n, max_torque_nm).
  RigidBodyParams base_body{4.0, Vec3(0.15, 0.15, 0.25), 9.81, 150.0, 10.0};
  TrackingGains base_gains{4.0, 4.0, 400.0, 40.0};  ///< the dynamic base's hover law (K3, K4 scale its J)
  /// Per axis: displaces the kinematic base [m], pushes the dynamic one [N].
  SpatialDisturbance base_disturbance{};

  /// Names scenario keys as the file writes them (the 3-D forms: "scenario.tool.inertia_kgm2[2]"); the
  /// waypoints go through the 3-D domain guard with the base where it is at t = 0.
  void validate() const;
  /// The hover point, displaced by the kinematic disturbance at t = 0 (the dynamic base starts on it).
  Vec3 initial_base_position_m() const;
  /// The dynamic base (base3d.hpp): its body, hover gains, the run's period, the tool's tilt bound pi/2 - delta
  /// (as the planar base's hover controller), the yaw hover_yaw_rad, the true cable's catenary and the
  /// disturbance forces.
  DynamicBase3dParams dynamic_base() const;
  /// What the base's disturbance commands are checked against: the planar base's rules on x, y and z.
  CommandLimits command_limits() const;
  CableParams cable_model() const;
  /// The tool's controller: the believed mass (controller_model) and principal moments (controller_inertia_kgm2).
  Controller3dParams controller() const;
  CatenaryParams catenary() const;             ///< the true cable's
  CatenaryParams controller_catenary() const;  ///< the controller's (controller_model)
  GuardContext3 guard_context(const Vec3& base_m) const;
  /// The yaw reference at t: initial_yaw_rad, then towards each waypoint's yaw linearly over its segment.
  double yaw_at(double t_s) const;
};

/// The one mapping of a vehicle's parameters to its controller's (the base's hover controller and the tool's).
ControllerParams controller_params(const BodyParams& body, double gravity_mps2, const SimClock& clock,
                                   double tilt_margin_rad, const TrackingGains& gains, const EhgoParams& ehgo = {});

/// What the tool's controller believes in scenario `s`: each scenario.tool.controller_model key the file gives,
/// the plant's value for each it omits (tool.mass_kg, tool.inertia_kgm2, cable.lambda_kgpm, cable.length_m).
ControllerModel tool_controller_model(const Scenario& s);

/// The components' params of scenario `s`, every value copied from it unchanged. `s` should have been
/// validated (validate(Scenario) calls the three validate()s on exactly these).
BaseUavParams base_uav_params(const Scenario& s);
ToolUavParams tool_uav_params(const Scenario& s);
CableSimParams cable_sim_params(const Scenario& s);
/// Dimension 3: the run's params (s.space and the shared sections).
SpaceRunParams space_run_params(const Scenario& s);

/// `p` after p.validate() (which throws naming the scenario key): for a logic's member initialiser list.
template <class Params>
const Params& validated(const Params& p) {
  p.validate();
  return p;
}

}  // namespace tandem::core
