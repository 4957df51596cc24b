#pragma once
/// @file tool_node3d.hpp
/// tandem-tool-uav on a dimension: 3 scenario: ToolUav3dLogic with its DDS ports in a SteppingShell
/// (tandem/dds/stepping_shell.hpp), lockstep only. Reads CableState3 and the base's VehicleState3; writes its
/// VehicleState3 (tandem/vehicle_state3/tool_uav) and ToolTelemetry3; the step itself is ToolStep3d's
/// (tool_step3d.hpp: what sim::run_in_process3d gives the logic). The 3-D logic has no command interface: this
/// node takes no TrajectoryCommand.
#include <cstdint>
#include <memory>

#include <spdlog/logger.h>

#include "tandem/dds/dds_link.hpp"
#include "tandem/dds/reader_checks.hpp"
#include "tandem/dds/step_ports.hpp"
#include "tandem/dds/stepping_shell.hpp"
#include "tool_step3d.hpp"

namespace tandem::tool_uav {

class ToolNode3d final : public dds::StepNode {
 public:
  /// Creates the participant and endpoints. Throws std::runtime_error / std::invalid_argument (a scenario the
  /// 3-D logic refuses). Precondition: scenario.dimension == 3, lockstep (app::check_3d_scope).
  ToolNode3d(const dds::NodeConfig& opts, const core::Scenario& scenario, core::ControllerKind kind,
             dds::NodeSync& sync, spdlog::logger& log);
  ~ToolNode3d() override;

 private:
  // StepProcess
  void open_step(std::int64_t k) override;
  std::string step(std::int64_t k) override;
  void close_step(std::int64_t k) override;

  ToolStep3d step_;
  dds::Input<core::CableSample3>& cable_in_;
  dds::Input<core::VehicleSample3>& base_in_;
  dds::StepWriter<msg::VehicleState3PubSubType, core::VehicleSample3> out_;
  dds::FirstRefusal cable_refusal_{"CableState3"}, base_refusal_{"VehicleState3 of the base"};
  msg::ToolTelemetry3 telemetry_msg_;  // the stepping thread's (one at a time)

  std::unique_ptr<dds::Writer<msg::ToolTelemetry3PubSubType>> telemetry_writer_;
  std::unique_ptr<dds::Reader<msg::VehicleState3PubSubType>> vehicle_reader_;
  std::unique_ptr<dds::Reader<msg::CableState3PubSubType>> cable_reader_;
};

}  // namespace tandem::tool_uav
