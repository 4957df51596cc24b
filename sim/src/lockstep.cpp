#include "tandem/sim/lockstep.hpp"

#include "tandem/core/limits.hpp"

namespace tandem::sim {

std::string refused_state(const char* input, std::int64_t step, const char* type, const core::StateCheck& c) {
  if (c.ok()) return "";
  return std::string("refused ") + input + " at step " + std::to_string(step) + ": " + type + "." + c.why;
}

RunResult run_in_process(const core::Scenario& scenario, core::ControllerKind kind, const StepSink& sink) {
  // Each logic gets its own params, built from the scenario as the participants build them.
  base_uav::BaseLogic<core::Planar> base(core::base_uav_params(scenario));
  tool_uav::ToolLogic<core::Planar> tool(core::tool_uav_params(scenario), kind);
  cable_sim::CableLogic<core::Planar> cable(core::cable_sim_params(scenario));
  const core::StateLimits valid;  // the participants' (dds::SampleLimits)
  RunResult result;
  const long long n = scenario.steps();
  core::StepRecord rec;
  const auto refuse = [&](std::string why) {  // true when the state was refused (the run stops)
    if (why.empty()) return false;
    result.ok = false;
    result.error = std::move(why);
    return true;
  };
  for (long long k = 0; k < n; ++k) {
    rec.base = base.sample();
    rec.tool = tool.sample();
    // A state the participants would refuse stops the run at this step, unrecorded, as it stops theirs: the cable
    // and the tool refuse the base's state, the cable and the base the tool's.
    if (refuse(refused_state("VehicleState from tandem-base-uav", k, "VehicleState", core::check_state(rec.base, valid))) ||
        refuse(refused_state("VehicleState from tandem-tool-uav", k, "VehicleState", core::check_state(rec.tool, valid))))
      break;
    rec.cable = cable.step(rec.base, rec.tool);
    if (refuse(refused_state("CableState from tandem-cable-sim", k, "CableState", core::check_state(rec.cable, valid))))
      break;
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
