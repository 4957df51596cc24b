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
      out_(shell_, "CableState") {
  td::Participant& p = open_link(opts, sync);
  out_.open(p, td::kCableStateTopic);
  // One topic per vehicle (security grants are per topic); a sample whose id disagrees with its topic is dropped.
  vehicle_reader_ = td::vehicle_reader(p, td::kVehicleStateBaseTopic, core::VehicleId::kBase, limits_, shell_, base_in_);
  tool_vehicle_reader_ =
      td::vehicle_reader(p, td::kVehicleStateToolTopic, core::VehicleId::kTool, limits_, shell_, tool_in_);
}

CableNode::~CableNode() {
  tool_vehicle_reader_.reset();
  vehicle_reader_.reset();
  out_.close();
  close_link();
}

bool CableNode::endpoints_matched() const {
  return out_.matched() >= 3 && vehicle_reader_->matched() >= 1 && tool_vehicle_reader_->matched() >= 1;
}

std::string CableNode::step(std::int64_t k) {
  result_ = logic_.step(base_in_.sample(), tool_in_.sample());
  out_.keep(result_);
  if (result_.status != core::CableStatus::kOk)
    return std::string("cable: ") + core::to_string(result_.status) + " at step " + std::to_string(k);
  return "";
}

void CableNode::close_step(std::int64_t) { out_.publish(result_, log_); }

void CableNode::resend_latest() {
  // The latest two (tandem/dds/lockstep.hpp): CableState k - 1 is the newest.
  out_.resend({-2, -1}, log_);
}

}  // namespace tandem::cable_sim
