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
      out_(shell_, Wire::kVehicleType, td::kVehicleResends), commands_(shell_),
      cable_refusal_(Wire::kCableType), tool_refusal_(std::string(Wire::kVehicleType) + " of the tool") {
  td::Participant& p = open_link(opts, sync);
  // Readers of our state: tool, cable, ground station; of our telemetry and acks: the ground station.
  open_step_stream(out_, p, Wire::vehicle_topic(core::VehicleId::kBase), 3);
  if constexpr (kTelemetry) {
    telemetry_.writer = &keep_writer(
        std::make_unique<td::Writer<typename Wire::BaseTelemetryMsg>>(p, Wire::kBaseTelemetry, td::step_writer_qos()), 1);
  }
  if (step_.reads_tool()) {
    tool_in_ = &shell_.template add_input<VehicleSample>(base_tool_input<D>());
    // The tool's topic carries vehicle id 1 only: anything else is dropped as a wrong id.
    keep_reader(td::vehicle_reader<D>(p, core::VehicleId::kTool, limits_, shell_, *tool_in_, tool_refusal_, log_), 1);
  }
  keep_reader(td::cable_reader<D>(p, limits_, shell_, cable_in_, cable_refusal_, log_), 1);
  open_commands(commands_, p, td::kDisturbanceCommandTopic);
}

template <class D>
BaseNode<D>::~BaseNode() {
  close_link();
}

template <class D>
void BaseNode<D>::open_step(std::int64_t) {
  out_.keep_and_publish(step_.open(), log_);
}

template <class D>
std::string BaseNode<D>::step(std::int64_t k) {
  // A command takes effect at the next step this node processes.
  commands_.apply(
      k, log_, [this](const core::DisturbanceCommand& c) { return step_.apply(c); },
      [](const core::DisturbanceCommand& c) { return "disturbance on axis " + std::to_string(c.axis); });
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
