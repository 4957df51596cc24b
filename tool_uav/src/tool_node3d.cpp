#include "tool_node3d.hpp"

#include "tandem/dds/convert.hpp"
#include "tandem/dds/qos.hpp"

namespace tandem::tool_uav {

namespace td = tandem::dds;

ToolNode3d::ToolNode3d(const td::NodeConfig& opts, const core::Scenario& scenario, core::ControllerKind kind,
                       td::NodeSync& sync, spdlog::logger& log)
    : td::StepNode(td::Role::kTool, opts, scenario, sync, log),
      step_(core::space_run_params(scenario), kind, scenario.steps()),
      cable_in_(shell_.add_input<core::CableSample3>({"CableState3 from tandem-cable-sim", td::Role::kCable})),
      base_in_(shell_.add_input<core::VehicleSample3>({"VehicleState3 from tandem-base-uav", td::Role::kBase})),
      out_(shell_, "VehicleState3", td::kVehicleResends) {
  td::Participant& p = open_link(opts, sync, core::to_string(kind));
  out_.open(p, td::kVehicleState3ToolTopic);
  telemetry_writer_ = std::make_unique<td::Writer<msg::ToolTelemetry3PubSubType>>(p, td::kToolTelemetry3Topic,
                                                                                 td::step_writer_qos());
  vehicle_reader_ = td::vehicle3_reader(p, td::kVehicleState3BaseTopic, core::VehicleId::kBase, limits_, shell_,
                                        base_in_, base_refusal_, log_);
  cable_reader_ = td::cable3_reader(p, limits_, shell_, cable_in_, cable_refusal_, log_);
  // Readers of our state: cable, ground station (+ the base in dynamic mode); of our telemetry: the ground station.
  need_readers(out_, scenario.base.mode == core::BaseMode::kDynamic ? 3 : 2);
  need_readers(*telemetry_writer_, 1);
  need_writers(*vehicle_reader_, 1);
  need_writers(*cable_reader_, 1);
  resend_while_waiting(out_);
  log_.info("3-D run ({} controller): lockstep; trajectory commands are not taken (the 3-D tool flies the "
            "scenario's waypoints)", core::to_string(kind));
}

ToolNode3d::~ToolNode3d() {
  // Readers first: their callbacks use this object.
  cable_reader_.reset();
  vehicle_reader_.reset();
  telemetry_writer_.reset();
  out_.close();
  close_link();
}

void ToolNode3d::open_step(std::int64_t) {
  const core::VehicleSample3 s = step_.open();
  out_.keep(s);
  out_.publish(s, log_);
}

std::string ToolNode3d::step(std::int64_t k) {
  return step_.step(k, base_in_.sample(), cable_in_.sample());
}

void ToolNode3d::close_step(std::int64_t) {
  td::write_step(*telemetry_writer_, step_.telemetry(), telemetry_msg_, log_, "ToolTelemetry3");
}

}  // namespace tandem::tool_uav
