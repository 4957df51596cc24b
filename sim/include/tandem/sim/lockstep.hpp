#pragma once
/// @file lockstep.hpp
/// The in-process reference run, once for both dimensions (D = core::Planar or core::Spatial): base, tool and
/// cable logic wired by direct calls in exactly the order of the distributed lockstep exchange:
///   vehicle samples at step k -> cable.step -> cable sample k -> tool.advance, base.advance -> k+1
/// (the tool's control at k and its plant over the period under cable k's force; the base to k+1: kinematic, its
/// disturbed hover point; dynamic, its hover law at k against the catenary to the tool at k, its plant under cable
/// k's force).
#include <cstdint>
#include <functional>
#include <string>

#include "tandem/core/controller_kind.hpp"
#include "tandem/core/dimension.hpp"
#include "tandem/core/limits.hpp"
#include "tandem/core/scenario.hpp"

namespace tandem::sim {

/// Called once per completed step with everything about it (D::StepRecord). May be empty.
template <class D>
using StepSinkOf = std::function<void(const typename D::StepRecord&)>;

struct RunResult {
  std::int64_t steps{0};
  bool ok{true};
  std::string error;  ///< why the run stopped early (non-finite state, taut cable), empty when ok
};

/// The participants' refusal of a state (core::check_state's verdict c on the sample of IDL type `type` of step
/// `step` on `input`), as their shell words it: "refused VehicleState from tandem-base-uav at step 3:
/// VehicleState.v_mps.x = 3001: beyond +-1000"; "" when c is ok. The in-process runner stops with it.
std::string refused_state(const char* input, std::int64_t step, const char* type, const core::StateCheck& c);

/// Runs the whole scenario of dimension D (validated; scenario.dimension == D::kDimension) with the given
/// controller. Scheduled disturbances are the scenario's. Every step's states go through core::check_state first:
/// a run that leaves the states' ranges stops at the step the distributed run stops at, with the same refusal.
/// Throws std::invalid_argument for a scenario of the other dimension, or one a logic refuses (no static
/// equilibrium between the initial ends).
template <class D>
RunResult run_in_process(const core::Scenario& scenario, core::ControllerKind kind, const StepSinkOf<D>& sink);

extern template RunResult run_in_process<core::Planar>(const core::Scenario&, core::ControllerKind,
                                                       const StepSinkOf<core::Planar>&);
extern template RunResult run_in_process<core::Spatial>(const core::Scenario&, core::ControllerKind,
                                                        const StepSinkOf<core::Spatial>&);

}  // namespace tandem::sim
