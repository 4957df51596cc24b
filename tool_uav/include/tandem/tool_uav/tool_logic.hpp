#pragma once
/// @file tool_logic.hpp
/// The tool UAV as a pure component, once for both dimensions (D = core::Planar or core::Spatial,
/// tandem/core/dimension.hpp): its plant, its plan (the trajectory, in 3-D with its yaw reference) with the domain
/// guards of Section IV-A, and its controller (SF or EHGO). Only the leaf models differ: the planar UAV of eq. 2
/// (uav.hpp) against the rigid body (rigid_body.hpp), the paper's law (controller.hpp) against the geometric one
/// (controller3d.hpp), the planar guard (check_guard, limits.hpp) against the 3-D one (guard3d.hpp, plan3.hpp).
/// The controller sees only the measured position and attitude, the base position it was sent, and (SF only) the
/// true rates; the plant alone sees the true cable force. The controller and the guard compute with what the tool
/// believes (params.controller_model: mass, inertia (planar), the catenary's cable), the plant with the true
/// values and the cable's force.
#include <cstdint>
#include <memory>
#include <vector>

#include "tandem/core/component_params.hpp"
#include "tandem/core/controller.hpp"
#include "tandem/core/controller3d.hpp"
#include "tandem/core/dimension.hpp"
#include "tandem/core/plan3.hpp"
#include "tandem/core/samples.hpp"
#include "tandem/core/samples3d.hpp"
#include "tandem/core/scenario.hpp"
#include "tandem/core/uav.hpp"

namespace tandem::tool_uav {

/// The tool's leaf models in dimension D and what it is built from.
template <class D>
struct ToolDimension;

template <>
struct ToolDimension<core::Planar> {
  using Params = core::ToolUavParams;
  using Body = core::PlanarUavParams;  ///< eq. 2
  using State = core::PlanarUavState;
  using ControllerParams = core::ControllerParams;
  using Controller = core::Controller;
  using ControlInput = core::ControlInput;
  using ControlOutput = core::ControlOutput;
  using Plan = core::Trajectory;
  using Waypoints = std::vector<core::Waypoint>;  ///< what a command appends
  static Params params(const core::Scenario& s) { return core::tool_uav_params(s); }
  static Body body(const Params& p) { return p.uav(); }
  static Plan plan(const Params& p) { return Plan(p.initial_position_m); }
  static const Waypoints& waypoints(const Params& p) { return p.waypoints; }
  static const core::Vec2& initial_position_m(const Params& p) { return p.initial_position_m; }
  static core::Vec2 initial_base_position_m(const Params& p) { return p.initial_base_position_m; }
  static std::unique_ptr<Controller> controller(core::ControllerKind kind, const ControllerParams& c) {
    return core::make_controller(kind, c);
  }
};

template <>
struct ToolDimension<core::Spatial> {
  using Params = core::SpaceRunParams;
  using Body = core::RigidBodyParams;
  using State = core::RigidBodyState;
  using ControllerParams = core::Controller3dParams;
  using Controller = core::Controller3d;
  using ControlInput = core::ControlInput3;
  using ControlOutput = core::ControlOutput3;
  using Plan = core::Plan3;  ///< the path and the yaw reference
  using Waypoints = std::vector<core::CommandWaypoint3>;
  static Params params(const core::Scenario& s) { return core::space_run_params(s); }
  static Body body(const Params& p) { return p.tool; }
  static Plan plan(const Params& p) { return Plan(p.initial_tool_position_m, p.initial_yaw_rad); }
  /// The scenario's waypoints, each with its yaw (the file's, or the previous one's: scenario_yaml).
  static Waypoints waypoints(const Params& p) {
    Waypoints w;
    for (const core::YawWaypoint3& y : p.waypoints) w.push_back({y.waypoint, y.yaw_rad});
    return w;
  }
  static const core::Vec3& initial_position_m(const Params& p) { return p.initial_tool_position_m; }
  static core::Vec3 initial_base_position_m(const Params& p) { return p.initial_base_position_m(); }
  static std::unique_ptr<Controller> controller(core::ControllerKind kind, const ControllerParams& c) {
    return core::make_controller3d(kind, c);
  }
};

/// The params of a tool of dimension D (core::ToolUavParams, core::SpaceRunParams).
template <class D>
using ToolLogicParams = typename ToolDimension<D>::Params;

template <class D>
class ToolLogic {
 public:
  using Model = ToolDimension<D>;
  using Vec = typename D::Vec;
  using VehicleSample = typename D::VehicleSample;
  using CableSample = typename D::CableSample;
  using ToolTelemetry = typename D::ToolTelemetry;
  using TrajectoryCommand = typename D::TrajectoryCommand;
  using Plan = typename Model::Plan;
  using State = typename Model::State;

  /// Validates `params` (std::invalid_argument naming the scenario key). Starts at rest at the params' initial
  /// position in trim (planar: beta = beta^c for the catenary at the initial base position; 3-D: the attitude the
  /// controller commands there). The params' waypoints are loaded through the same guard as live commands;
  /// refusal throws std::invalid_argument with the reason.
  ToolLogic(const ToolLogicParams<D>& params, core::ControllerKind kind);

  /// The state at step k as the peers receive it.
  VehicleSample sample() const;
  const State& state() const { return state_; }

  /// Checks the command (core::check_command, the rule the DDS node applies too), then guards (distance < L*
  /// to base_position_m along the new segments, predicted tilt < pi/2 - delta) and appends the waypoints (or, with
  /// hold, drops pending segments). A refused command leaves the current plan untouched.
  core::CommandResult apply(const TrajectoryCommand& cmd, const Vec& base_position_m);

  /// Step k: control from the measurements of step k and base_k's position; then the plant advances to k+1 with
  /// cable_k's force on the tool held over the period. Returns what the controller computed at k, and
  /// sigma_true_mps2, the lumped residual its observer estimates, against cable_k's force (docs/MODEL.md, "Model
  /// error").
  ToolTelemetry advance(const VehicleSample& base_k, const CableSample& cable_k);

  /// The quasi-static cable at step k with the base at base_position_m and the tool where it is: the true
  /// cable's catenary end forces (while it is taut, the last valid tension the controller used), status kOk,
  /// no nodes. Real time uses it in place of a stale cable state (the cable simulator stopped), so the tool
  /// flies on the quasi-static part of its true cable: the model its controller cancels when that is exact.
  CableSample catenary_cable(const Vec& base_position_m) const;

  std::int64_t step() const { return step_; }
  /// What the tool flies: planar its Trajectory, 3-D its Plan3 (path and yaw reference).
  const Plan& trajectory() const { return trajectory_; }
  /// Everything the controller computed in the last advance() (the telemetry carries a part of it).
  const typename Model::ControlOutput& last_control() const { return last_; }
  core::ControllerKind kind() const { return controller_->kind(); }
  const ToolLogicParams<D>& params() const { return params_; }

 private:
  /// The trim at t = 0 with the base at base0_m (the leaf's): the attitude, the controller's reset.
  void trim(const Vec& base0_m);
  /// The controller's input at step k (the leaf's): T^c of the believed catenary to base_position_m (the last
  /// valid one while it is taut; its status in *status when not null).
  typename Model::ControlInput control_input(const Vec& base_position_m, core::CatenaryStatus* status);
  core::CommandResult append(const typename Model::Waypoints& waypoints, const Vec& base_position_m);

  ToolLogicParams<D> params_;
  // The models' parameters, derived from params_ once.
  typename Model::Body body_;
  typename Model::ControllerParams cparams_;
  core::CatenaryParams plant_catenary_;  // the true cable's (catenary_cable)
  core::CatenaryParams model_catenary_;  // the believed one: T^c of the controller
  Plan trajectory_;
  std::unique_ptr<typename Model::Controller> controller_;
  State state_{};
  Vec last_catenary_tension_n_{Vec::Zero()};  // the last valid T^c (held while the catenary is taut)
  typename Model::ControlOutput last_{};
  std::int64_t step_{0};
};

// The leaf parts (tool_logic.cpp).
template <>
void ToolLogic<core::Planar>::trim(const core::Vec2& base0_m);
template <>
void ToolLogic<core::Spatial>::trim(const core::Vec3& base0_m);
template <>
core::ControlInput ToolLogic<core::Planar>::control_input(const core::Vec2& base_position_m,
                                                          core::CatenaryStatus* status);
template <>
core::ControlInput3 ToolLogic<core::Spatial>::control_input(const core::Vec3& base_position_m,
                                                            core::CatenaryStatus* status);
template <>
core::ToolTelemetry ToolLogic<core::Planar>::advance(const core::VehicleSample& base_k,
                                                     const core::CableSample& cable_k);
template <>
core::ToolTelemetry3 ToolLogic<core::Spatial>::advance(const core::VehicleSample3& base_k,
                                                       const core::CableSample3& cable_k);

extern template class ToolLogic<core::Planar>;
extern template class ToolLogic<core::Spatial>;

}  // namespace tandem::tool_uav
