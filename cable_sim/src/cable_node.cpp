#include "cable_node.hpp"

#include <string>

#include "tandem/dds/convert.hpp"
#include "tandem/dds/qos.hpp"

namespace tandem::cable_sim {

namespace td = tandem::dds;

template <class D>
CableNode<D>::CableNode(const td::NodeConfig& opts, const core::Scenario& scenario, td::NodeSync& sync,
                        spdlog::logger& log)
    : td::StepNode(td::Role::kCable, opts, scenario, sync, log),
      step_(CableDimension<D>::params(scenario)),
      base_in_(shell_.template add_input<VehicleSample>(cable_vehicle_input<D>(td::Role::kBase))),
      tool_in_(shell_.template add_input<VehicleSample>(cable_vehicle_input<D>(td::Role::kTool))),
      out_(shell_, td::Wire<D>::kCableType, td::kCableResends),
      base_refusal_(std::string(td::Wire<D>::kVehicleType) + " of the base"),
      tool_refusal_(std::string(td::Wire<D>::kVehicleType) + " of the tool") {
  td::Participant& p = open_link(opts, sync);
  // Readers of the cable's state: tool, base, ground station.
  open_step_stream(out_, p, td::Wire<D>::kCableTopic, 3);
  // One topic per vehicle (security grants are per topic); a sample whose id disagrees with its topic is dropped.
  keep_reader(td::vehicle_reader<D>(p, core::VehicleId::kBase, limits_, shell_, base_in_, base_refusal_, log_), 1);
  keep_reader(td::vehicle_reader<D>(p, core::VehicleId::kTool, limits_, shell_, tool_in_, tool_refusal_, log_), 1);
}

template <class D>
CableNode<D>::~CableNode() {
  close_link();
}

template <class D>
std::string CableNode<D>::step(std::int64_t k) {
  std::string error = step_.step(k, base_in_.sample(), tool_in_.sample());
  out_.keep(step_.result());
  return error;
}

template <class D>
void CableNode<D>::close_step(std::int64_t) {
  out_.publish(step_.result(), log_);
}

template class CableNode<core::Planar>;
template class CableNode<core::Spatial>;

}  // namespace tandem::cable_sim
