#include "tandem/sim/run3d.hpp"

#include <stdexcept>
#include <string>
#include <utility>

#include "tandem/base_uav/base_logic3d.hpp"
#include "tandem/cable_sim/cable_logic3d.hpp"
#include "tandem/tool_uav/tool_logic3d.hpp"

namespace tandem::sim {

RunResult run_in_process3d(const core::Scenario& scenario, core::ControllerKind kind, const StepSink3& sink) {
  if (scenario.dimension != 3) throw std::invalid_argument("run_in_process3d: scenario.dimension = " +
                                                           std::to_string(scenario.dimension) + ": must be 3");
  // Each logic gets the run's params, as the participants will build them.
  const core::SpaceRunParams p = core::space_run_params(scenario);
  base_uav::BaseUav3dLogic base(p);
  cable_sim::CableSim3dLogic cable(p);
  tool_uav::ToolUav3dLogic tool(p, kind);

  RunResult result;
  const long long n = scenario.steps();
  for (long long k = 0; k < n; ++k) {
    // What each process receives at step k: the cable both ends' states; the tool the base's position and the
    // cable's force on it; the base the cable's force on it and the tool's position. The record is made of these
    // samples only, as the ground station makes it from the same samples received.
    const core::VehicleSample3 base_k = base.sample();
    const core::VehicleSample3 tool_k = tool.sample();
    core::CableSample3 c = cable.step(base_k, tool_k);
    const core::ToolTelemetry3 tel = tool.advance(base_k.p_m, c.force_on_tool_n);
    const core::BaseTelemetry3 btel = base.advance(c.force_on_base_n, tool_k.p_m);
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
