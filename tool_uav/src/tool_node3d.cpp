#include "tool_node3d.hpp"

#include "tandem/dds/convert.hpp"
#include "tandem/dds/qos.hpp"

namespace tandem::tool_uav {

namespace td = tandem::dds;

ToolNode3d::ToolNode3d(const td::NodeConfig& opts, const core::Scenario& scenario, core::ControllerKind kind,
                       td::NodeSync& sync, spdlog::logger& log)
    : log_(log), limits_(td::sample_limits(scenario)), dynamic_base_(scenario.base.mode == core::BaseMode::kDynamic),
      shell_(td::shell_config(td::Role::kTool, opts, scenario.steps(), scenario.control_period_s), sync, log),
      step_(core::space_run_params(scenario), kind, scenario.steps()),
      cable_in_(shell_.add_input<core::CableSample3>({"CableState3 from tandem-cable-sim", td::Role::kCable})),
      base_in_(shell_.add_input<core::VehicleSample3>({"VehicleState3 from tandem-base-uav", td::Role::kBase})),
      out_(shell_.mutex()),
      link_(std::make_unique<td::DdsLink>(td::Role::kTool, opts, sync, log, core::to_string(kind))) {
  td::Participant& p = link_->participant();
  state_writer_ = std::make_unique<td::Writer<msg::VehicleState3PubSubType>>(p, td::kVehicleState3ToolTopic,
                                                                             td::step_writer_qos());
  telemetry_writer_ = std::make_unique<td::Writer<msg::ToolTelemetry3PubSubType>>(p, td::kToolTelemetry3Topic,
                                                                                 td::step_writer_qos());
  vehicle_reader_ = std::make_unique<td::Reader<msg::VehicleState3PubSubType>>(
      p, td::kVehicleState3BaseTopic, td::step_reader_qos(false), [this](const msg::VehicleState3& m) {
        const core::VehicleSample3 s = td::from_msg(m);
        std::string why;
        const td::Verdict v = td::check_received(m, s, core::VehicleId::kBase, limits_, &why);
        base_refusal_.note(v, why, log_);
        shell_.accept(base_in_, v, s);
      });
  cable_reader_ = std::make_unique<td::Reader<msg::CableState3PubSubType>>(
      p, td::kCableState3Topic, td::step_reader_qos(false), [this](const msg::CableState3& m) {
        core::CableSample3 s;
        td::from_msg(m, s);
        std::string why;
        const td::Verdict v = td::check(s, limits_, &why);
        cable_refusal_.note(v, why, log_);
        shell_.accept(cable_in_, v, std::move(s));
      });
  log_.info("3-D run ({} controller): lockstep; trajectory commands are not taken (the 3-D tool flies the "
            "scenario's waypoints)", core::to_string(kind));
}

ToolNode3d::~ToolNode3d() {
  // Readers first: their callbacks use this object.
  cable_reader_.reset();
  vehicle_reader_.reset();
  telemetry_writer_.reset();
  state_writer_.reset();
  link_.reset();
}

bool ToolNode3d::endpoints_matched() const {
  // Readers of our state (tandem/vehicle_state3/tool_uav): cable, ground station (+ the base in dynamic mode);
  // of our telemetry: the ground station.
  const int readers = dynamic_base_ ? 3 : 2;
  return state_writer_->matched() >= readers && vehicle_reader_->matched() >= 1 && cable_reader_->matched() >= 1 &&
         telemetry_writer_->matched() >= 1;
}

void ToolNode3d::open_step(std::int64_t) {
  const core::VehicleSample3 s = step_.open();
  out_.keep(s);
  publish_state(s, out_msg_);
}

std::string ToolNode3d::step(std::int64_t k) {
  return step_.step(k, base_in_.sample(), cable_in_.sample());
}

void ToolNode3d::close_step(std::int64_t) {
  td::to_msg(step_.telemetry(), telemetry_msg_);
  if (!telemetry_writer_->write(telemetry_msg_)) log_.warn("ToolTelemetry3 {}: write timed out", step_.telemetry().step);
}

void ToolNode3d::publish_state(const core::VehicleSample3& s, msg::VehicleState3& m) {
  td::to_msg(s, m);
  if (!state_writer_->write(m)) log_.warn("VehicleState3 {}: write timed out (recorder not keeping up?)", s.step);
}

void ToolNode3d::resend_latest() {
  for (const auto& s : shell_.resends(out_, {-1, 0})) publish_state(s, resend_msg_);
}

}  // namespace tandem::tool_uav
