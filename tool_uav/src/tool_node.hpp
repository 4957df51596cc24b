#pragma once
/// @file tool_node.hpp
/// tandem-tool-uav, once for both dimensions: ToolStep<D> (tool_step.hpp) with its DDS ports in a SteppingShell
/// (tandem/dds/stepping_shell.hpp). Reads D's CableState, the base's vehicle state (Wire<D>'s topics) and D's
/// TrajectoryCommand; writes its vehicle state, D's ToolTelemetry and CommandAck, and D's ToolPlan: the plan it flies,
/// once before the run (the scenario's) and at each step it applies an accepted trajectory command. The controller sees the base only
/// through the base's state; the plant sees the cable only through the cable's state (in real time, while that
/// stream has stopped, through the catenary estimate).
#include <cstdint>
#include <memory>
#include <string>

#include <spdlog/logger.h>

#include "tandem/dds/dds_link.hpp"
#include "tandem/dds/plan_wire.hpp"
#include "tandem/dds/reader_checks.hpp"
#include "tandem/dds/step_ports.hpp"
#include "tandem/dds/stepping_shell.hpp"
#include "tandem/dds/wire.hpp"
#include "tandem/tool_uav/tool_step.hpp"

namespace tandem::tool_uav {

template <class D>
class ToolNode final : public dds::StepNode {
 public:
  using VehicleSample = typename D::VehicleSample;
  using CableSample = typename D::CableSample;
  using TrajectoryCommand = typename D::TrajectoryCommand;
  using Wire = dds::Wire<D>;

  /// Creates the participant and endpoints; the controller is the run's (scenario.tool.controller, --controller
  /// applied). Throws std::runtime_error / std::invalid_argument (a scenario the logic refuses).
  ToolNode(const dds::NodeConfig& opts, const core::Scenario& scenario, dds::NodeSync& sync, spdlog::logger& log);
  ~ToolNode() override;

 private:
  // StepProcess
  void open_step(std::int64_t k) override;
  std::string step(std::int64_t k) override;
  void close_step(std::int64_t k) override;
  void log_end(spdlog::logger& log, const dds::NodeStats& stats) override;
  /// Writes the plan the logic flies from step k on, set by command `command_id` (0: the scenario's). Publishing
  /// reads the plan only: the physics does not see it.
  void publish_plan(std::int64_t k, std::uint64_t command_id);

  ToolStep<D> step_;
  dds::Input<CableSample>& cable_in_;
  dds::Input<VehicleSample>& base_in_;
  dds::StepWriter<typename Wire::VehicleMsg, VehicleSample> out_;
  dds::CommandPort<typename Wire::TrajectoryCommandMsg, TrajectoryCommand> commands_;
  dds::FirstRefusal cable_refusal_, base_refusal_;
  // The stepping thread's (one at a time):
  std::int64_t estimated_steps_{0};
  typename Wire::ToolTelemetryMsg::type telemetry_msg_;

  // Kept by StepNode until the destructor:
  dds::Writer<typename Wire::ToolTelemetryMsg>* telemetry_writer_{nullptr};
  dds::Writer<typename Wire::ToolPlanMsg>* plan_writer_{nullptr};
};

extern template class ToolNode<core::Planar>;
extern template class ToolNode<core::Spatial>;

}  // namespace tandem::tool_uav
