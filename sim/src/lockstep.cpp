#include "tandem/sim/lockstep.hpp"

namespace tandem::sim {

RunResult run_in_process(const core::Scenario& scenario, core::ControllerKind kind, const StepSink& sink) {
  // Each logic gets its own params, built from the scenario as the participants build them.
  base_uav::BaseUavLogic base(core::base_uav_params(scenario));
  tool_uav::ToolUavLogic tool(core::tool_uav_params(scenario), kind);
  cable_sim::CableSimLogic cable(core::cable_sim_params(scenario));
  RunResult result;
  const long long n = scenario.steps();
  core::StepRecord rec;
  for (long long k = 0; k < n; ++k) {
    rec.base = base.sample();
    rec.tool = tool.sample();
    rec.cable = cable.step(rec.base, rec.tool);
    rec.telemetry = tool.advance(rec.base, rec.cable);
    base.advance(rec.cable, rec.tool);
    if (sink) sink(rec);
    ++result.steps;
    if (rec.cable.status != core::CableStatus::kOk) {
      result.ok = false;
      result.error = std::string("cable: ") + core::to_string(rec.cable.status) + " at step " + std::to_string(k);
      break;
    }
    if (!rec.tool.p_m.allFinite() || !rec.base.p_m.allFinite()) {
      result.ok = false;
      result.error = "non-finite vehicle state at step " + std::to_string(k);
      break;
    }
  }
  return result;
}

}  // namespace tandem::sim
