#pragma once
/// @file lockstep.hpp
/// The in-process reference run: base, tool and cable wired by direct calls in exactly the order of the
/// distributed lockstep exchange:
///   vehicle samples at step k -> cable.step -> cable sample k -> tool.advance, base.advance -> k+1.
#include <functional>

#include "tandem/base_uav/base_logic.hpp"
#include "tandem/cable_sim/cable_logic.hpp"
#include "tandem/core/limits.hpp"
#include "tandem/core/samples.hpp"
#include "tandem/core/scenario.hpp"
#include "tandem/tool_uav/tool_logic.hpp"

namespace tandem::sim {

/// Called once per completed step with everything about it. May be empty.
using StepSink = std::function<void(const core::StepRecord&)>;

struct RunResult {
  std::int64_t steps{0};
  bool ok{true};
  std::string error;  ///< why the run stopped early (non-finite state, taut cable), empty when ok
};

/// The participants' refusal of a state (core::check_state's verdict c on the sample of IDL type `type` of step
/// `step` on `input`), as their shell words it: "refused VehicleState from tandem-base-uav at step 3:
/// VehicleState.v_mps.x = 3001: beyond +-1000"; "" when c is ok. The in-process runners stop with it.
std::string refused_state(const char* input, std::int64_t step, const char* type, const core::StateCheck& c);

/// Runs the whole scenario with the given controller. Scheduled disturbances are the scenario's. Every step's
/// states go through core::check_state first: a run that leaves the states' ranges stops at the step the
/// distributed run stops at, with the same refusal.
RunResult run_in_process(const core::Scenario& scenario, core::ControllerKind kind, const StepSink& sink);

}  // namespace tandem::sim
