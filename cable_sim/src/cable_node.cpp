#include "cable_node.hpp"

#include "tandem/dds/convert.hpp"
#include "tandem/dds/qos.hpp"

namespace tandem::cable_sim {

namespace td = tandem::dds;

CableNode::CableNode(const td::NodeConfig& opts, const core::Scenario& scenario, td::NodeSync& sync, spdlog::logger& log)
    : limits_(td::sample_limits(scenario)),
      shell_(td::shell_config(td::Role::kCable, opts, scenario.steps(), scenario.control_period_s), sync, log),
      logic_(core::cable_sim_params(scenario)),
      // A stopped vehicle stream does not end a real-time run: the cable keeps its end where it was last seen.
      base_in_(shell_.add_input<core::VehicleSample>(
          {"VehicleState from tandem-base-uav", td::Role::kBase, td::OnStale::kKeepLast, ": its end stays where it was"})),
      tool_in_(shell_.add_input<core::VehicleSample>(
          {"VehicleState from tandem-tool-uav", td::Role::kTool, td::OnStale::kKeepLast, ": its end stays where it was"})),
      out_(shell_.mutex()), log_(log), link_(std::make_unique<td::DdsLink>(td::Role::kCable, opts, sync, log)) {
  td::Participant& p = link_->participant();
  cable_writer_ = std::make_unique<td::Writer<msg::CableStatePubSubType>>(p, td::kCableStateTopic, td::step_writer_qos());
  // One topic per vehicle (security grants are per topic); a sample whose id disagrees with its topic is dropped.
  const auto reader = [&](const char* topic, core::VehicleId vehicle, td::Input<core::VehicleSample>& in) {
    return std::make_unique<td::Reader<msg::VehicleStatePubSubType>>(
        p, topic, td::step_reader_qos(false), [this, vehicle, &in](const msg::VehicleState& m) {
          const core::VehicleSample s = td::from_msg(m);
          const td::Verdict v = m.vehicle_id() != static_cast<std::uint8_t>(vehicle) ? td::Verdict::kBadId
                                                                                    : td::check(s, vehicle, limits_);
          shell_.accept(in, v, s);
        });
  };
  vehicle_reader_ = reader(td::kVehicleStateBaseTopic, core::VehicleId::kBase, base_in_);
  tool_vehicle_reader_ = reader(td::kVehicleStateToolTopic, core::VehicleId::kTool, tool_in_);
}

CableNode::~CableNode() {
  tool_vehicle_reader_.reset();
  vehicle_reader_.reset();
  cable_writer_.reset();
  link_.reset();
}

bool CableNode::endpoints_matched() const {
  return cable_writer_->matched() >= 3 && vehicle_reader_->matched() >= 1 && tool_vehicle_reader_->matched() >= 1;
}

std::string CableNode::step(std::int64_t k) {
  result_ = logic_.step(base_in_.sample(), tool_in_.sample());
  out_.keep(result_);
  if (result_.status != core::CableStatus::kOk)
    return std::string("cable: ") + core::to_string(result_.status) + " at step " + std::to_string(k);
  return "";
}

void CableNode::close_step(std::int64_t) { publish(result_, out_msg_); }

void CableNode::publish(const core::CableSample& s, msg::CableState& m) {
  td::to_msg(s, m);
  if (!cable_writer_->write(m)) log_.warn("CableState {}: write timed out (recorder not keeping up?)", s.step);
}

void CableNode::resend_latest() {
  // The latest two (tandem/dds/lockstep.hpp): CableState k - 1 is the newest.
  for (const auto& s : shell_.resends(out_, {-2, -1})) publish(s, resend_msg_);
}

}  // namespace tandem::cable_sim
