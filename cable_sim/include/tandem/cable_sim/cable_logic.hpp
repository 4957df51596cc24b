#pragma once
/// @file cable_logic.hpp
/// The cable simulator as a pure component: the lumped-mass cable driven by the two vehicles' states.
#include "tandem/core/cable.hpp"
#include "tandem/core/component_params.hpp"
#include "tandem/core/samples.hpp"

namespace tandem::cable_sim {

class CableSimLogic {
 public:
  /// Validates `params` (std::invalid_argument naming the scenario key), then places the cable at rest in its
  /// discrete static equilibrium between the vehicles' initial positions. Throws std::invalid_argument if no
  /// equilibrium exists there.
  explicit CableSimLogic(const core::CableSimParams& params);

  /// Step k: the forces for the states of step k (held by the vehicles over the period), then the
  /// cable advances to k+1 with the ends moving at the given velocities. Preconditions: base_k.step ==
  /// tool_k.step == step().
  core::CableSample step(const core::VehicleSample& base_k, const core::VehicleSample& tool_k);

  std::int64_t step() const { return step_; }
  const core::LumpedMassCable& cable() const { return cable_; }
  const core::CableSimParams& params() const { return params_; }

 private:
  core::CableSimParams params_;
  core::LumpedMassCable cable_;
  std::int64_t step_{0};
};

}  // namespace tandem::cable_sim
