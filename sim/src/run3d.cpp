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
  const core::SimClock clock = scenario.clock();
  core::StepRecord3 rec;
  for (long long k = 0; k < n; ++k) {
    rec.step = k;
    rec.t_s = clock.t_of(k);
    rec.base = base.state();
    rec.tool = tool.state();
    // What each process receives at step k: the cable both ends' states; the tool the base's position and the
    // cable's force on it; the base the cable's force on it and the tool's position.
    const core::VehicleSample3 base_k = base.sample();
    const core::VehicleSample3 tool_k = tool.sample();
    core::CableSample3 c = cable.step(base_k, tool_k);
    rec.force_on_tool_n = c.force_on_tool_n;
    rec.force_on_base_n = c.force_on_base_n;
    rec.cable_status = c.status;
    rec.nodes_m = std::move(c.nodes_m);
    const core::ToolTelemetry3 tel = tool.advance(base_k.p_m, c.force_on_tool_n);
    rec.control = tool.last_control();
    rec.saturation = tel.actuation.saturation;
    rec.p_desired_m = tel.p_desired_m;
    rec.yaw_reference_rad = tel.yaw_reference_rad;
    rec.catenary_tension_n = tel.catenary_tension_n;
    rec.catenary_status = tel.catenary_status;
    rec.sigma_true_mps2 = tel.sigma_true_mps2;
    const core::BaseTelemetry3 btel = base.advance(c.force_on_base_n, tool_k.p_m);
    if (base.dynamic()) {
      rec.base_saturation = btel.actuation.saturation;
      rec.base_control = base.last_control();
    }
    if (sink) sink(rec);
    ++result.steps;
    if (c.status != core::CableStatus::kOk) {
      result.ok = false;
      result.error = std::string("cable: ") + core::to_string(c.status) + " at step " + std::to_string(k);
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
