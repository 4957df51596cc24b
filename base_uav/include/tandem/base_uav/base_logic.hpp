#pragma once
/// @file base_logic.hpp
/// The base UAV as a pure component (no DDS, no wall clock), once for both dimensions (D = core::Planar or
/// core::Spatial, tandem/core/dimension.hpp): the step k, the state the peers receive, the commands and the
/// advance to k+1, over the dimension's physics BaseModel<D> (base_model.hpp: kinematic or dynamic).
#include <cstdint>

#include "tandem/base_uav/base_model.hpp"
#include "tandem/core/dimension.hpp"
#include "tandem/core/samples.hpp"

namespace tandem::base_uav {

/// The params a base of dimension D is built from (core::BaseUavParams, core::SpaceRunParams).
template <class D>
using BaseLogicParams = typename BaseModel<D>::Params;

template <class D>
class BaseLogic {
 public:
  using VehicleSample = typename D::VehicleSample;
  using CableSample = typename D::CableSample;

  /// Validates `params` (std::invalid_argument naming the scenario key). Starts at step 0 with the params'
  /// disturbances active.
  explicit BaseLogic(const BaseLogicParams<D>& params) : model_(params) {}

  /// The state at the current step k, as the peers receive it.
  VehicleSample sample() const { return model_.sample(step_); }

  /// A disturbance command, taken from the current step's time on (BaseModel<D>::apply: checked, then applied or
  /// refused with the reason).
  core::CommandResult apply(const core::DisturbanceCommand& cmd) { return model_.apply(cmd, t_s()); }

  /// Advances k -> k+1 with cable k's force on the base held; the tool's state k is used by the dynamic base's
  /// catenary cancellation only (the kinematic base ignores it: any sample of step k will do).
  void advance(const CableSample& cable_k, const VehicleSample& tool_k) {
    model_.advance(step_, cable_k, tool_k);
    ++step_;
  }

  /// The dynamic base reads the tool's state; the kinematic one does not.
  bool dynamic() const { return model_.dynamic(); }
  std::int64_t step() const { return step_; }
  /// The dimension's physics (its own accessors: the planar disturbances, the 3-D hover law's telemetry).
  const BaseModel<D>& model() const { return model_; }

 private:
  double t_s() const { return sample().t_s; }

  BaseModel<D> model_;
  std::int64_t step_{0};
};

}  // namespace tandem::base_uav
