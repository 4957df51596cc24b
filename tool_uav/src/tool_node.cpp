#include "tool_node.hpp"

#include "tandem/dds/convert.hpp"
#include "tandem/dds/qos.hpp"

namespace tandem::tool_uav {

namespace td = tandem::dds;

namespace {
/// "CableState3 from tandem-cable-sim": an input's name in timeouts and stale-stream logs.
std::string input_name(const char* type, td::Role from) { return std::string(type) + " from " + td::participant_name(from); }
}  // namespace

template <class D>
ToolNode<D>::ToolNode(const td::NodeConfig& opts, const core::Scenario& scenario, td::NodeSync& sync,
                      spdlog::logger& log)
    : td::StepNode(td::Role::kTool, opts, scenario, sync, log),
      step_(ToolDimension<D>::params(scenario), scenario.tool.controller, scenario.steps()),
      // Without the cable's state the plant holds the quasi-static catenary force (the model the controller
      // cancels); without the base's state the controller keeps the last base position it received.
      cable_in_(shell_.template add_input<CableSample>({input_name(Wire::kCableType, td::Role::kCable), td::Role::kCable,
                                                        td::OnStale::kEstimate, ": the plant holds the catenary estimate",
                                                        "; the plant uses the cable simulator again"})),
      // Real time: a new cable state wakes the shell's thread, the base's state does not.
      base_in_(shell_.template add_input<VehicleSample>({input_name(Wire::kVehicleType, td::Role::kBase),
                                                         td::Role::kBase, td::OnStale::kKeepLast,
                                                         ": the controller keeps the last base position", "", false})),
      out_(shell_, Wire::kVehicleType, td::kVehicleResends), commands_(shell_),
      cable_refusal_(Wire::kCableType), base_refusal_(std::string(Wire::kVehicleType) + " of the base") {
  td::Participant& p = open_link(opts, sync, core::to_string(step_.logic().kind()));
  // Readers of our state: cable, ground station (+ the base in dynamic mode); of our telemetry, plan and acks:
  // the ground station.
  open_step_stream(out_, p, Wire::vehicle_topic(core::VehicleId::kTool),
                   scenario.base.mode == core::BaseMode::kDynamic ? 3 : 2);
  telemetry_writer_ = &keep_writer(
      std::make_unique<td::Writer<typename Wire::ToolTelemetryMsg>>(p, Wire::kToolTelemetry, td::step_writer_qos()), 1);
  plan_writer_ = &keep_writer(
      std::make_unique<td::Writer<typename Wire::ToolPlanMsg>>(p, Wire::kToolPlan, td::plan_writer_qos()), 1);
  publish_plan(0, 0);  // the scenario's plan; transient local: the ground station gets it whenever it matches
  keep_reader(td::vehicle_reader<D>(p, core::VehicleId::kBase, limits_, shell_, base_in_, base_refusal_, log_), 1);
  keep_reader(td::cable_reader<D>(p, limits_, shell_, cable_in_, cable_refusal_, log_), 1);
  open_commands(commands_, p, Wire::kTrajectoryCommand);
}

template <class D>
ToolNode<D>::~ToolNode() {
  close_link();
}

template <class D>
void ToolNode<D>::open_step(std::int64_t) {
  out_.keep_and_publish(step_.open(), log_);
}

template <class D>
std::string ToolNode<D>::step(std::int64_t k) {
  const VehicleSample& base = base_in_.sample();
  const CableSample* cable = &cable_in_.sample();
  CableSample estimate;
  if (cable_in_.on_estimate()) {
    estimate = step_.logic().catenary_cable(base.p_m);
    cable = &estimate;
    ++estimated_steps_;
  }
  // A command takes effect at the next step this node processes.
  commands_.apply(
      k, log_, [&](const TrajectoryCommand& c) { return step_.apply(c, base.p_m); },
      [](const TrajectoryCommand& c) {
        return c.hold ? std::string("hold") : std::to_string(c.waypoints.size()) + " waypoint(s)";
      },
      [&](std::uint64_t id, const core::CommandResult& r) {
        if (r.accepted) publish_plan(k, id);  // the plan flown from this step on
      });
  return step_.step(k, base, *cable, cable_in_.on_estimate());
}

template <class D>
void ToolNode<D>::close_step(std::int64_t) {
  td::write_step(*telemetry_writer_, step_.telemetry(), telemetry_msg_, log_, Wire::kToolTelemetryType);
}

template <class D>
void ToolNode<D>::publish_plan(std::int64_t k, std::uint64_t command_id) {
  typename Wire::ToolPlanMsg::type m;
  td::to_msg(core::plan_of(step_.logic().trajectory(), k, shell_.t_of(k), command_id), m);
  if (!plan_writer_->write(m)) log_.warn("plan of command {} at step {} not written", command_id, k);
}

template <class D>
void ToolNode<D>::log_end(spdlog::logger& log, const td::NodeStats& stats) {
  if (estimated_steps_ > 0)
    log.warn("flew {} of {} steps on the catenary estimate (no {})", estimated_steps_, stats.steps, Wire::kCableType);
}

template class ToolNode<core::Planar>;
template class ToolNode<core::Spatial>;

}  // namespace tandem::tool_uav
