#pragma once
/// @file cable_logic3d.hpp
/// The cable simulator of a dimension: 3 run as a pure component: the 3-D lumped-mass cable
/// (core::LumpedMassCable3) driven by the two vehicles' states.
#include <cstdint>

#include "tandem/core/cable.hpp"
#include "tandem/core/component_params.hpp"
#include "tandem/core/samples3d.hpp"

namespace tandem::cable_sim {

class CableSim3dLogic {
 public:
  /// Validates `params` (std::invalid_argument naming the scenario key), then places the cable at rest in its
  /// discrete static equilibrium between the base's and the tool's initial positions. Throws
  /// std::invalid_argument if no equilibrium exists there.
  explicit CableSim3dLogic(const core::SpaceRunParams& params);

  /// Step k: the forces for the ends' positions and velocities of step k (held by the vehicles over the
  /// period), the cable advancing to k+1. The nodes returned are the cable's after the step (what the 3-D
  /// recorder writes for step k). Preconditions: base_k.step == tool_k.step == step().
  core::CableSample3 step(const core::VehicleSample3& base_k, const core::VehicleSample3& tool_k);

  std::int64_t step() const { return step_; }
  const core::LumpedMassCable3& cable() const { return cable_; }

 private:
  core::SimClock clock_;
  core::LumpedMassCable3 cable_;
  std::int64_t step_{0};
};

}  // namespace tandem::cable_sim
