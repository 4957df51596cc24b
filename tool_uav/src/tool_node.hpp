#pragma once
/// @file tool_node.hpp
/// tandem-tool-uav: ToolUavLogic with its DDS ports in a SteppingShell (tandem/dds/stepping_shell.hpp).
/// Reads CableState, the base's VehicleState and TrajectoryCommand; writes its VehicleState, ToolTelemetry and
/// CommandAck. The controller sees the base only through the base's VehicleState; the plant sees the cable
/// only through CableState (in real time, while that stream has stopped, through the catenary estimate).
#include <cstdint>
#include <memory>

#include <spdlog/logger.h>

#include "tandem/dds/dds_link.hpp"
#include "tandem/dds/step_ports.hpp"
#include "tandem/dds/stepping_shell.hpp"
#include "tandem/tool_uav/tool_logic.hpp"

namespace tandem::tool_uav {

class ToolNode final : public dds::StepNode {
 public:
  /// Creates the participant and endpoints. Throws std::runtime_error / std::invalid_argument.
  ToolNode(const dds::NodeConfig& opts, const core::Scenario& scenario, core::ControllerKind kind, dds::NodeSync& sync,
           spdlog::logger& log);
  ~ToolNode() override;

 private:
  // StepProcess
  void open_step(std::int64_t k) override;
  std::string step(std::int64_t k) override;
  void close_step(std::int64_t k) override;
  void log_end(spdlog::logger& log, const dds::NodeStats& stats) override;

  ToolUavLogic logic_;
  dds::Input<core::CableSample>& cable_in_;
  dds::Input<core::VehicleSample>& base_in_;
  dds::StepWriter<msg::VehicleStatePubSubType, core::VehicleSample> out_;
  dds::CommandQueue<core::TrajectoryCommand> commands_;
  // The stepping thread's (one at a time):
  core::ToolTelemetry telemetry_;  // of the step that ran last
  std::int64_t estimated_steps_{0};
  msg::ToolTelemetry telemetry_msg_;

  std::unique_ptr<dds::CommandAcks> acks_;
  std::unique_ptr<dds::Writer<msg::ToolTelemetryPubSubType>> telemetry_writer_;
  std::unique_ptr<dds::Reader<msg::VehicleStatePubSubType>> vehicle_reader_;
  std::unique_ptr<dds::Reader<msg::CableStatePubSubType>> cable_reader_;
  std::unique_ptr<dds::Reader<msg::TrajectoryCommandPubSubType>> command_reader_;
};

}  // namespace tandem::tool_uav
