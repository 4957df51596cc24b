#include "tool_node.hpp"

#include "tandem/dds/convert.hpp"
#include "tandem/dds/qos.hpp"

namespace tandem::tool_uav {

namespace td = tandem::dds;

ToolNode::ToolNode(const td::NodeConfig& opts, const core::Scenario& scenario, core::ControllerKind kind,
                   td::NodeSync& sync, spdlog::logger& log)
    : td::StepNode(td::Role::kTool, opts, scenario, sync, log),
      logic_(core::tool_uav_params(scenario), kind),
      // Without CableState the plant holds the quasi-static catenary force (the model the controller cancels);
      // without the base's state the controller keeps the last base position it received.
      cable_in_(shell_.add_input<core::CableSample>({"CableState from tandem-cable-sim", td::Role::kCable,
                                                     td::OnStale::kEstimate, ": the plant holds the catenary estimate",
                                                     "; the plant uses the cable simulator again"})),
      // Real time: a new CableState wakes the shell's thread, the base's state does not.
      base_in_(shell_.add_input<core::VehicleSample>({"VehicleState from tandem-base-uav", td::Role::kBase,
                                                      td::OnStale::kKeepLast,
                                                      ": the controller keeps the last base position", "", false})),
      out_(shell_, "VehicleState", td::kVehicleResends), commands_(shell_.mutex()) {
  td::Participant& p = open_link(opts, sync, core::to_string(kind));
  out_.open(p, td::kVehicleStateToolTopic);
  acks_ = std::make_unique<td::CommandAcks>(p, td::Role::kTool);
  telemetry_writer_ = std::make_unique<td::Writer<msg::ToolTelemetryPubSubType>>(p, td::kToolTelemetryTopic,
                                                                                td::step_writer_qos());
  vehicle_reader_ = td::vehicle_reader(p, td::kVehicleStateBaseTopic, core::VehicleId::kBase, limits_, shell_, base_in_);
  cable_reader_ = td::cable_reader(p, limits_, shell_, cable_in_);
  // Readers of our state: cable, ground station (+ the base in dynamic mode); of our telemetry and acks: the
  // ground station.
  need_readers(out_, scenario.base.mode == core::BaseMode::kDynamic ? 3 : 2);
  need_readers(*telemetry_writer_, 1);
  need_readers(*acks_, 1);
  need_writers(*vehicle_reader_, 1);
  need_writers(*cable_reader_, 1);
  resend_while_waiting(out_);
  command_reader_ = std::make_unique<td::Reader<msg::TrajectoryCommandPubSubType>>(
      p, td::kTrajectoryCommandTopic, td::command_reader_qos(), [this](const msg::TrajectoryCommand& m) {
        td::PendingCommand<core::TrajectoryCommand> c{m.command_id(), td::from_msg(m), ""};
        if (std::string why = td::check(*c.cmd, limits_); !why.empty()) {
          c.reason = why;
          c.cmd.reset();
        }
        commands_.push(std::move(c));
      },
      td::Samples::kAll);
  need_writers(*command_reader_, 1);
}

ToolNode::~ToolNode() {
  // Readers first: their callbacks use this object.
  command_reader_.reset();
  cable_reader_.reset();
  vehicle_reader_.reset();
  telemetry_writer_.reset();
  acks_.reset();
  out_.close();
  close_link();
}

void ToolNode::open_step(std::int64_t) {
  const core::VehicleSample s = logic_.sample();
  out_.keep(s);
  out_.publish(s, log_);
}

std::string ToolNode::step(std::int64_t k) {
  const core::VehicleSample& base = base_in_.sample();
  const core::CableSample* cable = &cable_in_.sample();
  core::CableSample estimate;
  if (cable_in_.on_estimate()) {
    estimate = logic_.catenary_cable(base.p_m);
    cable = &estimate;
    ++estimated_steps_;
  }
  // A command takes effect at the next step this node processes.
  commands_.apply(
      k, log_, [&](const core::TrajectoryCommand& c) { return logic_.apply(c, base.p_m); },
      [](const core::TrajectoryCommand& c) {
        return c.hold ? std::string("hold") : std::to_string(c.waypoints.size()) + " waypoint(s)";
      },
      [&](std::uint64_t id, const core::CommandResult& r) { acks_->send(id, k, shell_.t_of(k), r, log_); });
  telemetry_ = logic_.advance(base, *cable);
  telemetry_.cable_estimated = cable_in_.on_estimate();
  const core::VehicleSample next = logic_.sample();
  if (k + 1 < shell_.config().steps && (!next.p_m.allFinite() || !next.v_mps.allFinite()))
    return "non-finite tool state at step " + std::to_string(k + 1);
  return "";
}

void ToolNode::close_step(std::int64_t) {
  td::write_step(*telemetry_writer_, telemetry_, telemetry_msg_, log_, "ToolTelemetry");
}

void ToolNode::log_end(spdlog::logger& log, const td::NodeStats& stats) {
  if (estimated_steps_ > 0)
    log.warn("flew {} of {} steps on the catenary estimate (no CableState)", estimated_steps_, stats.steps);
}

}  // namespace tandem::tool_uav
