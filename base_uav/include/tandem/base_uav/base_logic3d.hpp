#pragma once
/// @file base_logic3d.hpp
/// The base UAV of a dimension: 3 run as a pure component, the two modes of the planar base (base3d.hpp):
/// - kinematic (the paper's): p(t) = hover + d(t), level; the cable's pull does not move it;
/// - dynamic: a rigid-body multirotor whose hover law cancels the catenary force computed from the tool's
///   position, with the disturbance acting as an external force [N].
#include <cstdint>
#include <optional>

#include "tandem/core/base3d.hpp"
#include "tandem/core/component_params.hpp"
#include "tandem/core/samples3d.hpp"

namespace tandem::base_uav {

class BaseUav3dLogic {
 public:
  /// Validates `params` (std::invalid_argument naming the scenario key). Starts at step 0; the dynamic base at
  /// the hover point in trim against the catenary to params.initial_tool_position_m.
  explicit BaseUav3dLogic(const core::SpaceRunParams& params);

  /// The state at the current step k (kinematic: hover + d(t_k), velocity d'(t_k), level).
  core::RigidBodyState state() const;
  /// The state at step k as the peers receive it.
  core::VehicleSample3 sample() const;

  /// k -> k+1, as the planar BaseUavLogic::advance: the dynamic base's hover law at t_k from its state and the
  /// catenary to the tool at step k, then its plant over the period under cable k's force on the base and the
  /// disturbance at t_k. The kinematic base has nothing to integrate (its telemetry is zero).
  core::BaseTelemetry3 advance(const core::Vec3& force_on_base_n, const core::Vec3& tool_position_m);

  /// Everything the hover law computed in the last advance() (zero for the kinematic base).
  const core::ControlOutput3& last_control() const;

  bool dynamic() const { return dynamic_.has_value(); }
  std::int64_t step() const { return step_; }

 private:
  core::SimClock clock_;
  std::optional<core::KinematicBase3d> kinematic_;
  std::optional<core::DynamicBase3d> dynamic_;
  std::int64_t step_{0};
};

}  // namespace tandem::base_uav
