#include "tandem/cable_sim/cable_logic3d.hpp"

#include <stdexcept>

namespace tandem::cable_sim {

CableSim3dLogic::CableSim3dLogic(const core::SpaceRunParams& params)
    : clock_(core::validated(params).clock), cable_(params.cable_model()) {
  if (cable_.init_static(params.initial_base_position_m(), params.initial_tool_position_m) != core::CableStatus::kOk)
    throw std::invalid_argument("scenario.tool.initial_position_m: the cable has no static equilibrium to the base");
}

core::CableSample3 CableSim3dLogic::step(const core::VehicleSample3& base_k, const core::VehicleSample3& tool_k) {
  const core::CableOutput3 f = cable_.step(core::CableEnds3{base_k.p_m, base_k.v_mps, tool_k.p_m, tool_k.v_mps},
                                           clock_.dt_s);
  core::CableSample3 out;
  out.step = step_;
  out.t_s = clock_.t_of(step_);
  out.force_on_base_n = f.force_on_base_n;
  out.force_on_tool_n = f.force_on_tool_n;
  out.status = f.status;
  out.nodes_m = cable_.nodes_m();
  ++step_;
  return out;
}

}  // namespace tandem::cable_sim
