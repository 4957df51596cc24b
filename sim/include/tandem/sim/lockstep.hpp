#pragma once
/// @file lockstep.hpp
/// The in-process reference run: base, tool and cable wired by direct calls in exactly the order of the
/// distributed lockstep exchange:
///   vehicle samples at step k -> cable.step -> cable sample k -> tool.advance, base.advance -> k+1.
#include <functional>

#include "tandem/base_uav/base_logic.hpp"
#include "tandem/cable_sim/cable_logic.hpp"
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

/// Runs the whole scenario with the given controller. Scheduled disturbances are the scenario's.
RunResult run_in_process(const core::Scenario& scenario, core::ControllerKind kind, const StepSink& sink);

}  // namespace tandem::sim
