#include "tandem/cable_sim/cable_logic.hpp"

#include <stdexcept>

namespace tandem::cable_sim {

CableSimLogic::CableSimLogic(const core::CableSimParams& params)
    : params_(core::validated(params)), cable_(params_.model()) {
  const core::CableStatus st = cable_.init_static(params_.initial_base_position_m, params_.initial_tool_position_m);
  if (st != core::CableStatus::kOk) {
    throw std::invalid_argument(std::string("cable: no static equilibrium between the initial positions (") +
                                core::to_string(st) + ")");
  }
}

core::CableSample CableSimLogic::step(const core::VehicleSample& base_k, const core::VehicleSample& tool_k) {
  const core::CableEnds ends{base_k.p_m, base_k.v_mps, tool_k.p_m, tool_k.v_mps};
  core::CableSample out;
  out.step = step_;
  out.t_s = params_.clock.t_of(step_);
  out.nodes_m = cable_.nodes_m();  // shape at t_k, before the step
  out.nodes_m.front() = base_k.p_m;
  out.nodes_m.back() = tool_k.p_m;
  const core::CableOutput f = cable_.step(ends, params_.clock.dt_s);
  out.force_on_base_n = f.force_on_base_n;
  out.force_on_tool_n = f.force_on_tool_n;
  out.status = f.status;
  ++step_;
  return out;
}

}  // namespace tandem::cable_sim
