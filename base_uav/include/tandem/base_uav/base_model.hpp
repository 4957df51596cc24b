#pragma once
/// @file base_model.hpp
/// The base UAV's physics of each dimension, behind the one interface BaseLogic<D> (base_logic.hpp) steps: where
/// the dimension really differs. Two modes in both (scenario.base.mode):
/// - kinematic (the paper's): p(t) = hover + d(t), d the commanded position disturbance; the cable's pull does not
///   move it;
/// - dynamic: a UAV with the base's own mass and inertia (planar: eq. 2; 3-D: a rigid body on SO(3), base3d.hpp)
///   whose hover law cancels the catenary force computed from the tool position, the disturbance acting as an
///   external force [N].
#include <array>
#include <cstdint>
#include <memory>
#include <optional>

#include "tandem/core/base3d.hpp"
#include "tandem/core/base_telemetry.hpp"
#include "tandem/core/component_params.hpp"
#include "tandem/core/controller.hpp"
#include "tandem/core/dimension.hpp"
#include "tandem/core/scenario.hpp"

namespace tandem::base_uav {

template <class D>
class BaseModel;

/// The planar base (the paper's system).
template <>
class BaseModel<core::Planar> {
 public:
  using Params = core::BaseUavParams;
  static Params params(const core::Scenario& s) { return core::base_uav_params(s); }

  /// Validates `params` (std::invalid_argument naming the scenario key). At step 0 with the params' disturbances
  /// active; the dynamic base level in trim against the catenary to params.initial_tool_position_m.
  explicit BaseModel(const Params& params);

  /// The state at step k (the model's current step).
  core::VehicleSample sample(std::int64_t k) const;
  /// Checks the command (core::check_command, the rule the DDS node applies too), then replaces the disturbance of
  /// one axis from max(t_s, its start time) on, the one before acting until then. A kinematic base goes over to it
  /// in core::kDisturbanceBlendS along a blend that keeps its position, velocity and acceleration continuous
  /// (core::SwitchedAxis); a dynamic base's force switches at once.
  core::CommandResult apply(const core::DisturbanceCommand& cmd, double t_s);
  /// Step k -> k+1 with the cable force of step k held; the tool's position of step k is used by the dynamic
  /// mode's catenary cancellation only.
  void advance(std::int64_t k, const core::CableSample& cable_k, const core::VehicleSample& tool_k);

  bool dynamic() const { return params_.mode == core::BaseMode::kDynamic; }
  /// The newest disturbance accepted per axis (the scenario's until a command replaces it).
  core::PlanarDisturbance disturbance() const;
  const Params& params() const { return params_; }
  /// What the last advance() computed (core::BaseTelemetry of that step; zero for the kinematic base).
  const core::BaseTelemetry& telemetry() const { return telemetry_; }

 private:
  core::Vec2 disturbance_value(double t_s) const;
  core::Vec2 disturbance_rate(double t_s) const;
  Params params_;
  // Derived from params_ once: the plant's parameters, the catenary, the command limits.
  core::PlanarUavParams body_;
  core::CatenaryParams catenary_;
  core::CommandLimits limits_;
  core::SwitchedDisturbances<2> disturbance_;
  core::PlanarUavState state_{};
  std::unique_ptr<core::Controller> hover_;  // dynamic mode
  core::BaseTelemetry telemetry_{};
};

/// The 3-D base (core::KinematicBase3d, core::DynamicBase3d).
template <>
class BaseModel<core::Spatial> {
 public:
  using Params = core::SpaceRunParams;
  static Params params(const core::Scenario& s) { return core::space_run_params(s); }

  /// Validates `params` (std::invalid_argument naming the scenario key). The dynamic base starts at the hover
  /// point in trim against the catenary to params.initial_tool_position_m.
  explicit BaseModel(const Params& params);

  /// The state at step k (kinematic: hover + d(t_k), velocity d'(t_k), level).
  core::VehicleSample3 sample(std::int64_t k) const;
  /// As the planar base's, on x, y and z: checks the command (core::check_command, the rule the DDS node applies
  /// too), then replaces the disturbance of one axis from max(t_s, its start time) on; the kinematic base goes over
  /// to it in core::kDisturbanceBlendS with position, velocity and acceleration continuous, the dynamic base's
  /// force switches at once.
  core::CommandResult apply(const core::DisturbanceCommand& cmd, double t_s);
  /// Step k -> k+1, as the planar base: the dynamic base's hover law at t_k from its state and the catenary to
  /// the tool at step k, then its plant over the period under cable k's force on the base and the disturbance at
  /// t_k. The kinematic base has nothing to integrate (its telemetry is zero).
  void advance(std::int64_t k, const core::CableSample3& cable_k, const core::VehicleSample3& tool_k);

  bool dynamic() const { return dynamic_.has_value(); }
  /// The newest disturbance accepted per axis (the scenario's until a command replaces it).
  core::SpatialDisturbance disturbance() const;
  /// What the hover law computed in the last advance() (BaseTelemetry3 of that step; zero for the kinematic base).
  const core::BaseTelemetry3& telemetry() const { return telemetry_; }
  /// Everything the hover law computed in the last advance() (zero for the kinematic base).
  const core::ControlOutput3& last_control() const;

 private:
  core::RigidBodyState state(std::int64_t k) const;
  core::SimClock clock_;
  core::CommandLimits limits_;
  std::optional<core::KinematicBase3d> kinematic_;
  std::optional<core::DynamicBase3d> dynamic_;
  core::BaseTelemetry3 telemetry_{};
};

}  // namespace tandem::base_uav
