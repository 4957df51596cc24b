#include "base_node.hpp"

#include "tandem/dds/convert.hpp"
#include "tandem/dds/qos.hpp"

namespace tandem::base_uav {

namespace td = tandem::dds;

template <class D>
BaseNode<D>::BaseNode(const td::NodeConfig& opts, const core::Scenario& scenario, td::NodeSync& sync,
                      spdlog::logger& log)
    : td::StepNode(td::Role::kBase, opts, scenario, sync, log),
      step_(BaseModel<D>::params(scenario), scenario.catenary(), scenario.steps()),
      cable_in_(shell_.template add_input<CableSample>(base_cable_input<D>(step_.reads_tool()))),
      out_(shell_, Wire::kVehicleType, td::kVehicleResends), commands_(shell_.mutex()),
      cable_refusal_(Wire::kCableType), tool_refusal_(std::string(Wire::kVehicleType) + " of the tool") {
  td::Participant& p = open_link(opts, sync);
  out_.open(p, Wire::vehicle_topic(core::VehicleId::kBase));
  acks_ = std::make_unique<td::CommandAcks>(p, td::Role::kBase);
  // Readers of our state: tool, cable, ground station; of our acks and telemetry: the ground station.
  need_readers(out_, 3);
  need_readers(*acks_, 1);
  if constexpr (kTelemetry) {
    telemetry_.writer = std::make_unique<td::Writer<typename Wire::BaseTelemetryMsg>>(p, Wire::kBaseTelemetry,
                                                                                     td::step_writer_qos());
    need_readers(*telemetry_.writer, 1);
  }
  resend_while_waiting(out_);
  if (step_.reads_tool()) {
    tool_in_ = &shell_.template add_input<VehicleSample>(base_tool_input<D>());
    // The tool's topic carries vehicle id 1 only: anything else is dropped as a wrong id.
    tool_reader_ = td::vehicle_reader<D>(p, core::VehicleId::kTool, limits_, shell_, *tool_in_, tool_refusal_, log_);
    need_writers(*tool_reader_, 1);
  }
  cable_reader_ = td::cable_reader<D>(p, limits_, shell_, cable_in_, cable_refusal_, log_);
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

template <class D>
BaseNode<D>::~BaseNode() {
  // Readers first: their callbacks use this object.
  command_reader_.reset();
  cable_reader_.reset();
  tool_reader_.reset();
  if constexpr (kTelemetry) telemetry_.writer.reset();
  acks_.reset();
  out_.close();
  close_link();
}

template <class D>
void BaseNode<D>::open_step(std::int64_t) {
  const VehicleSample s = step_.open();
  out_.keep(s);
  out_.publish(s, log_);
}

template <class D>
std::string BaseNode<D>::step(std::int64_t k) {
  // A command takes effect at the next step this node processes.
  commands_.apply(
      k, log_, [this](const core::DisturbanceCommand& c) { return step_.apply(c); },
      [](const core::DisturbanceCommand& c) { return "disturbance on axis " + std::to_string(c.axis); },
      [&](std::uint64_t id, const core::CommandResult& r) { acks_->send(id, k, shell_.t_of(k), r, log_); });
  return step_.step(k, cable_in_.sample(), tool_in_ ? &tool_in_->sample() : nullptr, cable_in_.on_estimate());
}

template <class D>
void BaseNode<D>::close_step(std::int64_t) {
  if constexpr (kTelemetry)
    td::write_step(*telemetry_.writer, step_.logic().model().telemetry(), telemetry_.msg, log_,
                   Wire::kBaseTelemetryType);
}

template class BaseNode<core::Planar>;
template class BaseNode<core::Spatial>;

}  // namespace tandem::base_uav
