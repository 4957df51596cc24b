#include "tool_node3d.hpp"

#include "tandem/dds/convert.hpp"
#include "tandem/dds/qos.hpp"

namespace tandem::tool_uav {

namespace td = tandem::dds;

ToolNode3d::ToolNode3d(const td::NodeConfig& opts, const core::Scenario& scenario, core::ControllerKind kind,
                       td::NodeSync& sync, spdlog::logger& log)
    : td::StepNode(td::Role::kTool, opts, scenario, sync, log),
      dynamic_base_(scenario.base.mode == core::BaseMode::kDynamic),
      step_(core::space_run_params(scenario), kind, scenario.steps()),
      cable_in_(shell_.add_input<core::CableSample3>({"CableState3 from tandem-cable-sim", td::Role::kCable})),
      base_in_(shell_.add_input<core::VehicleSample3>({"VehicleState3 from tandem-base-uav", td::Role::kBase})),
      out_(shell_, "VehicleState3") {
  td::Participant& p = open_link(opts, sync, core::to_string(kind));
  out_.open(p, td::kVehicleState3ToolTopic);
  telemetry_writer_ = std::make_unique<td::Writer<msg::ToolTelemetry3PubSubType>>(p, td::kToolTelemetry3Topic,
                                                                                 td::step_writer_qos());
  vehicle_reader_ = td::vehicle3_reader(p, td::kVehicleState3BaseTopic, core::VehicleId::kBase, limits_, shell_,
                                        base_in_, base_refusal_, log_);
  cable_reader_ = td::cable3_reader(p, limits_, shell_, cable_in_, cable_refusal_, log_);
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

bool ToolNode3d::endpoints_matched() const {
  // Readers of our state (tandem/vehicle_state3/tool_uav): cable, ground station (+ the base in dynamic mode);
  // of our telemetry: the ground station.
  const int readers = dynamic_base_ ? 3 : 2;
  return out_.matched() >= readers && vehicle_reader_->matched() >= 1 && cable_reader_->matched() >= 1 &&
         telemetry_writer_->matched() >= 1;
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

void ToolNode3d::resend_latest() {
  out_.resend({-1, 0}, log_);
}

}  // namespace tandem::tool_uav
