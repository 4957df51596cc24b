#include "base_node3d.hpp"

#include "tandem/dds/convert.hpp"
#include "tandem/dds/qos.hpp"

namespace tandem::base_uav {

namespace td = tandem::dds;

BaseNode3d::BaseNode3d(const td::NodeConfig& opts, const core::Scenario& scenario, td::NodeSync& sync,
                       spdlog::logger& log)
    : td::StepNode(td::Role::kBase, opts, scenario, sync, log),
      step_(core::space_run_params(scenario), scenario.steps()),
      cable_in_(shell_.add_input<core::CableSample3>({"CableState3 from tandem-cable-sim", td::Role::kCable})),
      out_(shell_, "VehicleState3", td::kVehicleResends) {
  td::Participant& p = open_link(opts, sync);
  out_.open(p, td::kVehicleState3BaseTopic);
  telemetry_writer_ = std::make_unique<td::Writer<msg::BaseTelemetry3PubSubType>>(p, td::kBaseTelemetry3Topic,
                                                                                 td::step_writer_qos());
  // Readers of our state: tool, cable, ground station; of our telemetry: the ground station.
  need_readers(out_, 3);
  need_readers(*telemetry_writer_, 1);
  resend_while_waiting(out_);
  if (step_.reads_tool()) {
    tool_in_ = &shell_.add_input<core::VehicleSample3>({"VehicleState3 from tandem-tool-uav", td::Role::kTool});
    vehicle_reader_ = td::vehicle3_reader(p, td::kVehicleState3ToolTopic, core::VehicleId::kTool, limits_, shell_,
                                          *tool_in_, tool_refusal_, log_);
    need_writers(*vehicle_reader_, 1);
  }
  cable_reader_ = td::cable3_reader(p, limits_, shell_, cable_in_, cable_refusal_, log_);
  need_writers(*cable_reader_, 1);
  log_.info("3-D run ({} base): lockstep; disturbance commands are not taken (the scenario's disturbance acts)",
            step_.logic().dynamic() ? "dynamic" : "kinematic");
}

BaseNode3d::~BaseNode3d() {
  // Readers first: their callbacks use this object.
  cable_reader_.reset();
  vehicle_reader_.reset();
  telemetry_writer_.reset();
  out_.close();
  close_link();
}

void BaseNode3d::open_step(std::int64_t) {
  const core::VehicleSample3 s = step_.open();
  out_.keep(s);
  out_.publish(s, log_);
}

std::string BaseNode3d::step(std::int64_t k) {
  return step_.step(k, cable_in_.sample(), tool_in_ ? &tool_in_->sample() : nullptr);
}

void BaseNode3d::close_step(std::int64_t) {
  td::write_step(*telemetry_writer_, step_.telemetry(), telemetry_msg_, log_, "BaseTelemetry3");
}

}  // namespace tandem::base_uav
