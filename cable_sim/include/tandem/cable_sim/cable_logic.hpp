#pragma once
/// @file cable_logic.hpp
/// The cable simulator as a pure component, once for both dimensions (D = core::Planar or core::Spatial,
/// tandem/core/dimension.hpp): the lumped-mass cable (core::LumpedMassCableT<D::Vec>) driven by the two vehicles'
/// states.
#include <cstdint>

#include "tandem/core/cable.hpp"
#include "tandem/core/component_params.hpp"
#include "tandem/core/dimension.hpp"
#include "tandem/core/scenario.hpp"

namespace tandem::cable_sim {

/// What the cable of dimension D is built from, and the one thing its two dimensions record differently.
template <class D>
struct CableDimension;

template <>
struct CableDimension<core::Planar> {
  using Params = core::CableSimParams;
  static Params params(const core::Scenario& s) { return core::cable_sim_params(s); }
  static core::CableParams model(const Params& p) { return p.model(); }
  static core::Vec2 initial_base_position_m(const Params& p) { return p.initial_base_position_m; }
  /// CableState k carries the shape at t_k (before the step), its ends at the vehicles' positions of step k.
  static constexpr bool kNodesBeforeStep = true;
};

template <>
struct CableDimension<core::Spatial> {
  using Params = core::SpaceRunParams;
  static Params params(const core::Scenario& s) { return core::space_run_params(s); }
  static core::CableParams model(const Params& p) { return p.cable_model(); }
  static core::Vec3 initial_base_position_m(const Params& p) { return p.initial_base_position_m(); }
  /// CableState3 k carries the shape after the step (what the 3-D recorder writes for step k).
  static constexpr bool kNodesBeforeStep = false;
};

/// The params of a cable of dimension D (core::CableSimParams, core::SpaceRunParams).
template <class D>
using CableLogicParams = typename CableDimension<D>::Params;

template <class D>
class CableLogic {
 public:
  using VehicleSample = typename D::VehicleSample;
  using CableSample = typename D::CableSample;
  using Cable = core::LumpedMassCableT<typename D::Vec>;

  /// Validates `params` (std::invalid_argument naming the scenario key), then places the cable at rest in its
  /// discrete static equilibrium between the base's and the tool's initial positions. Throws
  /// std::invalid_argument naming scenario.tool.initial_position_m if no equilibrium exists there.
  explicit CableLogic(const CableLogicParams<D>& params);

  /// Step k: the forces for the ends' positions and velocities of step k (held by the vehicles over the period),
  /// then the cable advances to k+1. Preconditions: base_k.step == tool_k.step == step().
  CableSample step(const VehicleSample& base_k, const VehicleSample& tool_k);

  std::int64_t step() const { return step_; }
  const Cable& cable() const { return cable_; }

 private:
  core::SimClock clock_;
  Cable cable_;
  std::int64_t step_{0};
};

extern template class CableLogic<core::Planar>;
extern template class CableLogic<core::Spatial>;

}  // namespace tandem::cable_sim
