#include "cable_node.hpp"

#include "tandem/dds/convert.hpp"
#include "tandem/dds/qos.hpp"

namespace tandem::cable_sim {

namespace td = tandem::dds;

CableNode::CableNode(const td::NodeConfig& opts, const core::Scenario& scenario, td::NodeSync& sync, spdlog::logger& log)
    : td::StepNode(td::Role::kCable, opts, scenario, sync, log),
      logic_(core::cable_sim_params(scenario)),
      // A stopped vehicle stream does not end a real-time run: the cable keeps its end where it was last seen.
      base_in_(shell_.add_input<core::VehicleSample>(
          {"VehicleState from tandem-base-uav", td::Role::kBase, td::OnStale::kKeepLast, ": its end stays where it was"})),
      tool_in_(shell_.add_input<core::VehicleSample>(
          {"VehicleState from tandem-tool-uav", td::Role::kTool, td::OnStale::kKeepLast, ": its end stays where it was"})),
      out_(shell_, "CableState", td::kCableResends) {
  td::Participant& p = open_link(opts, sync);
  out_.open(p, td::kCableStateTopic);
  // One topic per vehicle (security grants are per topic); a sample whose id disagrees with its topic is dropped.
  vehicle_reader_ = td::vehicle_reader(p, td::kVehicleStateBaseTopic, core::VehicleId::kBase, limits_, shell_, base_in_);
  tool_vehicle_reader_ =
      td::vehicle_reader(p, td::kVehicleStateToolTopic, core::VehicleId::kTool, limits_, shell_, tool_in_);
  // Readers of CableState: tool, base, ground station.
  need_readers(out_, 3);
  need_writers(*vehicle_reader_, 1);
  need_writers(*tool_vehicle_reader_, 1);
  resend_while_waiting(out_);
}

CableNode::~CableNode() {
  tool_vehicle_reader_.reset();
  vehicle_reader_.reset();
  out_.close();
  close_link();
}

std::string CableNode::step(std::int64_t k) {
  result_ = logic_.step(base_in_.sample(), tool_in_.sample());
  out_.keep(result_);
  if (result_.status != core::CableStatus::kOk)
    return std::string("cable: ") + core::to_string(result_.status) + " at step " + std::to_string(k);
  return "";
}

void CableNode::close_step(std::int64_t) { out_.publish(result_, log_); }

}  // namespace tandem::cable_sim
