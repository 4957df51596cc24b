#include "tandem/cable_sim/cable_logic.hpp"

#include <stdexcept>
#include <string>

namespace tandem::cable_sim {

template <class D>
CableLogic<D>::CableLogic(const CableLogicParams<D>& params)
    : clock_(core::validated(params).clock), cable_(CableDimension<D>::model(params)) {
  const core::CableStatus st =
      cable_.init_static(CableDimension<D>::initial_base_position_m(params), params.initial_tool_position_m);
  if (st != core::CableStatus::kOk)
    throw std::invalid_argument(std::string("scenario.tool.initial_position_m: the cable has no static equilibrium "
                                            "to the base (") + core::to_string(st) + ")");
}

template <class D>
typename D::CableSample CableLogic<D>::step(const VehicleSample& base_k, const VehicleSample& tool_k) {
  CableSample out;
  out.step = step_;
  out.t_s = clock_.t_of(step_);
  if constexpr (CableDimension<D>::kNodesBeforeStep) {
    out.nodes_m = cable_.nodes_m();
    out.nodes_m.front() = base_k.p_m;
    out.nodes_m.back() = tool_k.p_m;
  }
  const auto f = cable_.step({base_k.p_m, base_k.v_mps, tool_k.p_m, tool_k.v_mps}, clock_.dt_s);
  out.force_on_base_n = f.force_on_base_n;
  out.force_on_tool_n = f.force_on_tool_n;
  out.status = f.status;
  if constexpr (!CableDimension<D>::kNodesBeforeStep) out.nodes_m = cable_.nodes_m();
  ++step_;
  return out;
}

template class CableLogic<core::Planar>;
template class CableLogic<core::Spatial>;

}  // namespace tandem::cable_sim
