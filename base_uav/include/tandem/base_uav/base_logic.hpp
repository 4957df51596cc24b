#pragma once
/// @file base_logic.hpp
/// The base UAV as a pure component (no DDS, no wall clock). Two modes (BaseUavParams::mode, scenario.base.mode):
/// - kinematic (the paper's): p(t) = hover + d(t), d the commanded position disturbance;
/// - dynamic: a planar UAV (eq. 2 with the base's own M, I) whose hover controller cancels the catenary
///   force computed from the tool position, with the disturbance acting as an external force [N].
#include <array>
#include <memory>

#include "tandem/core/component_params.hpp"
#include "tandem/core/controller.hpp"
#include "tandem/core/samples.hpp"

namespace tandem::base_uav {

class BaseUavLogic {
 public:
  /// Validates `params` (std::invalid_argument naming the scenario key). Starts at step 0 with the params'
  /// disturbances active.
  explicit BaseUavLogic(const core::BaseUavParams& params);

  /// State at the current step k.
  core::VehicleSample sample() const;

  /// Checks the command (core::check_command, the rule the DDS node applies too), then replaces the
  /// disturbance of one axis from max(now, its start time) on (in simulation time), the one before acting until
  /// then. A kinematic base goes over to it in core::kDisturbanceBlendS along a blend that keeps its position,
  /// velocity and acceleration continuous (core::SwitchedAxis); a dynamic base's force switches at once.
  core::CommandResult apply(const core::DisturbanceCommand& cmd);

  /// Advances k -> k+1 with the cable force of step k held. The tool sample of step k is used by the
  /// dynamic mode's catenary cancellation only.
  void advance(const core::CableSample& cable_k, const core::VehicleSample& tool_k);

  std::int64_t step() const { return step_; }
  /// The newest disturbance accepted per axis (the scenario's until a command replaces it).
  core::PlanarDisturbance disturbance() const;
  const core::BaseUavParams& params() const { return params_; }

 private:
  core::Vec2 disturbance_value(double t_s) const;
  core::Vec2 disturbance_rate(double t_s) const;
  core::BaseUavParams params_;
  // Derived from params_ once: the plant's parameters, the catenary, the command limits.
  core::PlanarUavParams body_;
  core::CatenaryParams catenary_;
  core::CommandLimits limits_;
  std::array<core::SwitchedAxis, 2> axes_;
  std::int64_t step_{0};
  core::PlanarUavState state_{};
  std::unique_ptr<core::Controller> hover_;  // dynamic mode
};

}  // namespace tandem::base_uav
