#pragma once
/// @file tool_logic.hpp
/// The tool UAV as a pure component: its plant (eq. 2), its trajectory with the domain guards of
/// Section IV-A, and its controller (SF or EHGO). The controller sees only the measured position and
/// attitude, the base position it was sent, and (SF only) the true rates; the plant alone sees the true
/// cable force. The controller and the guard compute with what the tool believes (params.controller_model:
/// mass, inertia, the catenary's cable), the plant with the true values (params.body, the cable's force).
#include <memory>
#include <vector>

#include "tandem/core/component_params.hpp"
#include "tandem/core/controller.hpp"
#include "tandem/core/samples.hpp"

namespace tandem::tool_uav {

class ToolUavLogic {
 public:
  /// Validates `params` (std::invalid_argument naming the scenario key). Starts at rest at
  /// params.initial_position_m in trim (beta = beta^c for the catenary at the initial base position). The
  /// params' waypoints are loaded through the same guard as live commands; refusal throws
  /// std::invalid_argument with the reason.
  ToolUavLogic(const core::ToolUavParams& params, core::ControllerKind kind);

  core::VehicleSample sample() const;

  /// Checks the command (core::check_command, the rule the DDS node applies too), then guards (distance < L*
  /// to base_position_m along the new segments, predicted |beta^c| < pi/2 - delta) and appends the waypoints
  /// (or, with hold, drops pending segments). A refused command leaves the current plan untouched.
  core::CommandResult apply(const core::TrajectoryCommand& cmd, const core::Vec2& base_position_m);

  /// Step k: control from the measurements of step k and base_k; then the plant advances to k+1 with
  /// cable_k's force on the tool held over the period. Returns what the controller computed at k, and
  /// sigma_true_mps2, the lumped residual its observer estimates (lumped_residual) against cable_k's force.
  core::ToolTelemetry advance(const core::VehicleSample& base_k, const core::CableSample& cable_k);

  /// The quasi-static cable at step k with the base at base_position_m and the tool where it is: the true
  /// cable's catenary end forces (while it is taut, the last valid tension the controller used), status kOk,
  /// no nodes. Real time uses it in place of a stale CableState (the cable simulator stopped), so the tool
  /// flies on the quasi-static part of its true cable: the model its controller cancels when that is exact.
  core::CableSample catenary_cable(const core::Vec2& base_position_m) const;

  std::int64_t step() const { return step_; }
  const core::Trajectory& trajectory() const { return trajectory_; }
  core::ControllerKind kind() const { return controller_->kind(); }
  const core::ToolUavParams& params() const { return params_; }

 private:
  core::ControlInput control_input(const core::Vec2& base_position_m, core::CatenaryStatus* status);
  core::CommandResult append(const std::vector<core::Waypoint>& waypoints, const core::Vec2& base_position_m);
  /// sigma at step k (docs/MODEL.md, "Model error"): the believed model's acceleration for thrust_n at the
  /// measured attitude minus the plant's under the true cable tension T = -(cable force on the tool).
  core::Vec2 lumped_residual(const core::ControlInput& in, double thrust_n, const core::Vec2& true_tension_n) const;

  core::ToolUavParams params_;
  // The models' parameters, derived from params_ once.
  core::PlanarUavParams body_;
  core::ControllerParams cparams_;
  core::CatenaryParams plant_catenary_;  // the true cable's (catenary_cable)
  core::CatenaryParams model_catenary_;  // the believed one: T^c of the controller
  core::Trajectory trajectory_;
  std::unique_ptr<core::Controller> controller_;
  core::PlanarUavState state_{};
  core::Vec2 last_catenary_tension_n_{core::Vec2::Zero()};
  std::int64_t step_{0};
};

}  // namespace tandem::tool_uav
