#include "base_node.hpp"

#include "tandem/dds/convert.hpp"
#include "tandem/dds/qos.hpp"

namespace tandem::base_uav {

namespace td = tandem::dds;

BaseNode::BaseNode(const td::NodeConfig& opts, const core::Scenario& scenario, td::NodeSync& sync, spdlog::logger& log)
    : td::StepNode(td::Role::kBase, opts, scenario, sync, log), catenary_(scenario.catenary()),
      logic_(core::base_uav_params(scenario)),
      // Without CableState the dynamic base holds the quasi-static catenary force (the kinematic base ignores the
      // cable).
      cable_in_(shell_.add_input<core::CableSample>(
          {"CableState from tandem-cable-sim", td::Role::kCable, td::OnStale::kEstimate,
           scenario.base.mode == core::BaseMode::kDynamic ? ": the plant holds the catenary estimate" : ""})),
      out_(shell_, "VehicleState", td::kVehicleResends), commands_(shell_.mutex()) {
  td::Participant& p = open_link(opts, sync);
  out_.open(p, td::kVehicleStateBaseTopic);
  acks_ = std::make_unique<td::CommandAcks>(p, td::Role::kBase);
  // Readers of our state: tool, cable, ground station; of our acks: the ground station.
  need_readers(out_, 3);
  need_readers(*acks_, 1);
  resend_while_waiting(out_);
  if (scenario.base.mode == core::BaseMode::kDynamic) {
    // Real time: a new CableState wakes the shell's thread, the tool's state does not.
    tool_in_ = &shell_.add_input<core::VehicleSample>(
        {"VehicleState from tandem-tool-uav", td::Role::kTool, td::OnStale::kKeepLast, "", "", false});
    // tandem/vehicle_state/tool_uav carries vehicle id 1 only: anything else is dropped as a wrong id.
    vehicle_reader_ =
        td::vehicle_reader(p, td::kVehicleStateToolTopic, core::VehicleId::kTool, limits_, shell_, *tool_in_);
    need_writers(*vehicle_reader_, 1);
  }
  cable_reader_ = td::cable_reader(p, limits_, shell_, cable_in_);
  need_writers(*cable_reader_, 1);
  command_reader_ = std::make_unique<td::Reader<msg::DisturbanceCommandPubSubType>>(
      p, td::kDisturbanceCommandTopic, td::command_reader_qos(), [this](const msg::DisturbanceCommand& m) {
        td::PendingCommand<core::DisturbanceCommand> c{m.command_id(), core::DisturbanceCommand{}, ""};
        if (!td::from_msg(m, *c.cmd, &c.reason)) {
          c.cmd.reset();
        } else if (std::string why = td::check(*c.cmd, limits_); !why.empty()) {
          c.reason = why;
          c.cmd.reset();
        }
        commands_.push(std::move(c));
      },
      td::Samples::kAll);
  need_writers(*command_reader_, 1);
}

BaseNode::~BaseNode() {
  // Readers first: their callbacks use this object.
  command_reader_.reset();
  cable_reader_.reset();
  vehicle_reader_.reset();
  acks_.reset();
  out_.close();
  close_link();
}

void BaseNode::open_step(std::int64_t) {
  const core::VehicleSample s = logic_.sample();
  out_.keep(s);
  out_.publish(s, log_);
}

std::string BaseNode::step(std::int64_t k) {
  core::VehicleSample tool;  // ignored by the kinematic base
  tool.step = k;
  if (tool_in_) tool = tool_in_->sample();
  const core::CableSample* cable = &cable_in_.sample();
  core::CableSample estimate;
  if (cable_in_.on_estimate()) {
    estimate = *cable;
    const core::CatenaryResult2 cat = core::solve_catenary(logic_.sample().p_m, tool.p_m, catenary_);
    if (cat.status == core::CatenaryStatus::kOk) estimate.force_on_base_n = cat.force_on_base_n;  // else: the last one
    estimate.step = k;
    cable = &estimate;
  }
  // A command takes effect at the next step this node processes.
  commands_.apply(
      k, log_, [this](const core::DisturbanceCommand& c) { return logic_.apply(c); },
      [](const core::DisturbanceCommand& c) { return "disturbance on axis " + std::to_string(c.axis); },
      [&](std::uint64_t id, const core::CommandResult& r) { acks_->send(id, k, shell_.t_of(k), r, log_); });
  logic_.advance(*cable, tool);
  const core::VehicleSample next = logic_.sample();
  if (k + 1 < shell_.config().steps && (!next.p_m.allFinite() || !next.v_mps.allFinite()))
    return "non-finite base state at step " + std::to_string(k + 1);
  return "";
}

}  // namespace tandem::base_uav
