#include "base_node3d.hpp"

#include "tandem/dds/convert.hpp"
#include "tandem/dds/qos.hpp"

namespace tandem::base_uav {

namespace td = tandem::dds;

BaseNode3d::BaseNode3d(const td::NodeConfig& opts, const core::Scenario& scenario, td::NodeSync& sync,
                       spdlog::logger& log)
    : log_(log), limits_(td::sample_limits(scenario)),
      shell_(td::shell_config(td::Role::kBase, opts, scenario.steps(), scenario.control_period_s), sync, log),
      step_(core::space_run_params(scenario), scenario.steps()),
      cable_in_(shell_.add_input<core::CableSample3>({"CableState3 from tandem-cable-sim", td::Role::kCable})),
      out_(shell_.mutex()), link_(std::make_unique<td::DdsLink>(td::Role::kBase, opts, sync, log)) {
  td::Participant& p = link_->participant();
  state_writer_ = std::make_unique<td::Writer<msg::VehicleState3PubSubType>>(p, td::kVehicleState3BaseTopic,
                                                                             td::step_writer_qos());
  telemetry_writer_ = std::make_unique<td::Writer<msg::BaseTelemetry3PubSubType>>(p, td::kBaseTelemetry3Topic,
                                                                                 td::step_writer_qos());
  if (step_.reads_tool()) {
    tool_in_ = &shell_.add_input<core::VehicleSample3>({"VehicleState3 from tandem-tool-uav", td::Role::kTool});
    vehicle_reader_ = std::make_unique<td::Reader<msg::VehicleState3PubSubType>>(
        p, td::kVehicleState3ToolTopic, td::step_reader_qos(false), [this](const msg::VehicleState3& m) {
          const core::VehicleSample3 s = td::from_msg(m);
          std::string why;
          const td::Verdict v = td::check_received(m, s, core::VehicleId::kTool, limits_, &why);
          tool_refusal_.note(v, why, log_);
          shell_.accept(*tool_in_, v, s);
        });
  }
  cable_reader_ = std::make_unique<td::Reader<msg::CableState3PubSubType>>(
      p, td::kCableState3Topic, td::step_reader_qos(false), [this](const msg::CableState3& m) {
        core::CableSample3 s;
        td::from_msg(m, s);
        std::string why;
        const td::Verdict v = td::check(s, limits_, &why);
        cable_refusal_.note(v, why, log_);
        shell_.accept(cable_in_, v, std::move(s));
      });
  log_.info("3-D run ({} base): lockstep; disturbance commands are not taken (the scenario's disturbance acts)",
            step_.logic().dynamic() ? "dynamic" : "kinematic");
}

BaseNode3d::~BaseNode3d() {
  // Readers first: their callbacks use this object.
  cable_reader_.reset();
  vehicle_reader_.reset();
  telemetry_writer_.reset();
  state_writer_.reset();
  link_.reset();
}

bool BaseNode3d::endpoints_matched() const {
  // Readers of our state (tandem/vehicle_state3/base_uav): tool, cable, ground station; of our telemetry: the
  // ground station; the dynamic base also reads the tool's state (one writer).
  const bool vehicles = state_writer_->matched() >= 3 && (!vehicle_reader_ || vehicle_reader_->matched() >= 1);
  return vehicles && cable_reader_->matched() >= 1 && telemetry_writer_->matched() >= 1;
}

void BaseNode3d::open_step(std::int64_t) {
  const core::VehicleSample3 s = step_.open();
  out_.keep(s);
  publish_state(s, out_msg_);
}

std::string BaseNode3d::step(std::int64_t k) {
  return step_.step(k, cable_in_.sample(), tool_in_ ? &tool_in_->sample() : nullptr);
}

void BaseNode3d::close_step(std::int64_t) {
  td::to_msg(step_.telemetry(), telemetry_msg_);
  if (!telemetry_writer_->write(telemetry_msg_)) log_.warn("BaseTelemetry3 {}: write timed out", step_.telemetry().step);
}

void BaseNode3d::publish_state(const core::VehicleSample3& s, msg::VehicleState3& m) {
  td::to_msg(s, m);
  if (!state_writer_->write(m)) log_.warn("VehicleState3 {}: write timed out (recorder not keeping up?)", s.step);
}

void BaseNode3d::resend_latest() {
  // The latest two (tandem/dds/lockstep.hpp): the kinematic base can be one step ahead of a tool that lost
  // our previous state.
  for (const auto& s : shell_.resends(out_, {-1, 0})) publish_state(s, resend_msg_);
}

}  // namespace tandem::base_uav
