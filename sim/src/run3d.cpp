#include "tandem/sim/run3d.hpp"

#include <stdexcept>
#include <string>
#include <utility>

#include "tandem/base_uav/base_logic.hpp"
#include "tandem/cable_sim/cable_logic.hpp"
#include "tandem/core/limits.hpp"
#include "tandem/tool_uav/tool_logic.hpp"

namespace tandem::sim {

RunResult run_in_process3d(const core::Scenario& scenario, core::ControllerKind kind, const StepSink3& sink) {
  if (scenario.dimension != 3) throw std::invalid_argument("run_in_process3d: scenario.dimension = " +
                                                           std::to_string(scenario.dimension) + ": must be 3");
  // Each logic gets the run's params, as the participants will build them.
  const core::SpaceRunParams p = core::space_run_params(scenario);
  base_uav::BaseLogic<core::Spatial> base(p);
  cable_sim::CableLogic<core::Spatial> cable(p);
  tool_uav::ToolLogic<core::Spatial> tool(p, kind);

  const core::StateLimits valid;  // the participants' (dds::SampleLimits)
  RunResult result;
  const auto refuse = [&](std::string why) {  // true when the state was refused (the run stops)
    if (why.empty()) return false;
    result.ok = false;
    result.error = std::move(why);
    return true;
  };
  const long long n = scenario.steps();
  for (long long k = 0; k < n; ++k) {
    // What each process receives at step k: the cable both ends' states; the tool the base's position and the
    // cable's force on it; the base the cable's force on it and the tool's position. The record is made of these
    // samples only, as the ground station makes it from the same samples received.
    const core::VehicleSample3 base_k = base.sample();
    const core::VehicleSample3 tool_k = tool.sample();
    // A state the participants would refuse stops the run at this step, unrecorded, as it stops theirs.
    if (refuse(refused_state("VehicleState3 from tandem-base-uav", k, "VehicleState3", core::check_state(base_k, valid))) ||
        refuse(refused_state("VehicleState3 from tandem-tool-uav", k, "VehicleState3", core::check_state(tool_k, valid))))
      break;
    core::CableSample3 c = cable.step(base_k, tool_k);
    if (refuse(refused_state("CableState3 from tandem-cable-sim", k, "CableState3", core::check_state(c, valid))))
      break;
    const core::ToolTelemetry3 tel = tool.advance(base_k, c);
    base.advance(c, tool_k);
    const core::BaseTelemetry3& btel = base.model().telemetry();
    const core::CableStatus status = c.status;
    const core::StepRecord3 rec = core::record_of(tool_k, base_k, std::move(c), tel, btel, base.dynamic());
    if (sink) sink(rec);
    ++result.steps;
    if (status != core::CableStatus::kOk) {
      result.ok = false;
      result.error = std::string("cable: ") + core::to_string(status) + " at step " + std::to_string(k);
      break;
    }
    if (!tool.state().p_m.allFinite() || !rec.base.p_m.allFinite()) {
      result.ok = false;
      result.error = "non-finite vehicle state at step " + std::to_string(k);
      break;
    }
  }
  return result;
}

}  // namespace tandem::sim
