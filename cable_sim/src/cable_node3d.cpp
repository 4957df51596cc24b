#include "cable_node3d.hpp"

#include "tandem/dds/convert.hpp"
#include "tandem/dds/qos.hpp"

namespace tandem::cable_sim {

namespace td = tandem::dds;

CableNode3d::CableNode3d(const td::NodeConfig& opts, const core::Scenario& scenario, td::NodeSync& sync,
                         spdlog::logger& log)
    : limits_(td::sample_limits(scenario)),
      shell_(td::shell_config(td::Role::kCable, opts, scenario.steps(), scenario.control_period_s), sync, log),
      step_(core::space_run_params(scenario)),
      base_in_(shell_.add_input<core::VehicleSample3>({"VehicleState3 from tandem-base-uav", td::Role::kBase})),
      tool_in_(shell_.add_input<core::VehicleSample3>({"VehicleState3 from tandem-tool-uav", td::Role::kTool})),
      out_(shell_.mutex()), log_(log), link_(std::make_unique<td::DdsLink>(td::Role::kCable, opts, sync, log)) {
  td::Participant& p = link_->participant();
  cable_writer_ =
      std::make_unique<td::Writer<msg::CableState3PubSubType>>(p, td::kCableState3Topic, td::step_writer_qos());
  // One topic per vehicle (security grants are per topic); a sample whose id disagrees with its topic is dropped.
  const auto reader = [&](const char* topic, core::VehicleId vehicle, td::Input<core::VehicleSample3>& in,
                          td::FirstRefusal& refusal) {
    return std::make_unique<td::Reader<msg::VehicleState3PubSubType>>(
        p, topic, td::step_reader_qos(false), [this, vehicle, &in, &refusal](const msg::VehicleState3& m) {
          const core::VehicleSample3 s = td::from_msg(m);
          std::string why;
          const td::Verdict v = td::check_received(m, s, vehicle, limits_, &why);
          refusal.note(v, why, log_);
          shell_.accept(in, v, s);
        });
  };
  vehicle_reader_ = reader(td::kVehicleState3BaseTopic, core::VehicleId::kBase, base_in_, base_refusal_);
  tool_vehicle_reader_ = reader(td::kVehicleState3ToolTopic, core::VehicleId::kTool, tool_in_, tool_refusal_);
  log_.info("3-D run: lockstep");
}

CableNode3d::~CableNode3d() {
  tool_vehicle_reader_.reset();
  vehicle_reader_.reset();
  cable_writer_.reset();
  link_.reset();
}

bool CableNode3d::endpoints_matched() const {
  // Readers of CableState3: tool, base, ground station.
  return cable_writer_->matched() >= 3 && vehicle_reader_->matched() >= 1 && tool_vehicle_reader_->matched() >= 1;
}

std::string CableNode3d::step(std::int64_t k) {
  std::string error = step_.step(k, base_in_.sample(), tool_in_.sample());
  out_.keep(step_.result());
  return error;
}

void CableNode3d::close_step(std::int64_t) { publish(step_.result(), out_msg_); }

void CableNode3d::publish(const core::CableSample3& s, msg::CableState3& m) {
  td::to_msg(s, m);
  if (!cable_writer_->write(m)) log_.warn("CableState3 {}: write timed out (recorder not keeping up?)", s.step);
}

void CableNode3d::resend_latest() {
  // The latest two (tandem/dds/lockstep.hpp): CableState3 k - 1 is the newest.
  for (const auto& s : shell_.resends(out_, {-2, -1})) publish(s, resend_msg_);
}

}  // namespace tandem::cable_sim
