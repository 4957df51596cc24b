#pragma once
/// @file tool_logic3d.hpp
/// The tool UAV of a dimension: 3 run as a pure component: its rigid body (rigid_body.hpp), its plan through the
/// 3-D domain guard (guard3d.hpp), its 3-D SF or EHGO controller (controller3d.hpp) and the catenary it cancels.
/// The controller and the guard compute with what the tool believes (params.controller_model: mass, the
/// catenary's cable; the inertia is the plant's), the plant with the true values and the cable's force.
#include <cstdint>
#include <memory>

#include "tandem/core/component_params.hpp"
#include "tandem/core/controller3d.hpp"
#include "tandem/core/samples3d.hpp"

namespace tandem::tool_uav {

class ToolUav3dLogic {
 public:
  /// Validates `params` (std::invalid_argument naming the scenario key). Starts at rest at
  /// params.initial_tool_position_m in trim: the attitude the controller commands in the initial configuration
  /// (the base at params.initial_base_position_m()). The params' waypoints go through the 3-D domain guard;
  /// refusal throws std::invalid_argument with the reason.
  ToolUav3dLogic(const core::SpaceRunParams& params, core::ControllerKind kind);

  /// The state at the current step k.
  const core::RigidBodyState& state() const { return state_; }
  /// The state at step k as the peers receive it.
  core::VehicleSample3 sample() const;

  /// Step k: control at t_k from the tool's state and the base position of step k (the catenary it cancels),
  /// then the plant advances to k+1 under cable k's force on the tool, held over the period. Returns what the
  /// controller computed at k with sigma_true_mps2 against that force (docs/MODEL.md, "Model error", in 3-D).
  core::ToolTelemetry3 advance(const core::Vec3& base_position_m, const core::Vec3& force_on_tool_n);

  /// Everything the controller computed in the last advance() (the telemetry carries a part of it).
  const core::ControlOutput3& last_control() const { return last_; }

  std::int64_t step() const { return step_; }
  core::ControllerKind kind() const { return controller_->kind(); }
  const core::SpaceRunParams& params() const { return params_; }

 private:
  core::ControlInput3 control_input(const core::Vec3& base_position_m, core::CatenaryStatus* status);

  core::SpaceRunParams params_;
  // Derived from params_ once.
  core::Controller3dParams cparams_;
  core::CatenaryParams model_catenary_;  // the believed cable: T^c of the controller
  std::unique_ptr<core::Controller3d> controller_;
  core::Trajectory3 plan_{core::Vec3::Zero()};
  core::RigidBodyState state_{};
  core::Vec3 tension_n_{core::Vec3::Zero()};  // the last valid T^c (held while the catenary is taut)
  core::ControlOutput3 last_{};
  std::int64_t step_{0};
};

}  // namespace tandem::tool_uav
