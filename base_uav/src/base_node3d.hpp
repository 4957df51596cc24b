#pragma once
/// @file base_node3d.hpp
/// tandem-base-uav on a dimension: 3 scenario: BaseUav3dLogic with its DDS ports in a SteppingShell
/// (tandem/dds/stepping_shell.hpp), lockstep only. Reads CableState3 and the tool's VehicleState3 (the dynamic
/// base only); writes its VehicleState3 (tandem/vehicle_state3/base_uav) and a BaseTelemetry3 every step (zero
/// for the kinematic base: the ground station records the dynamic base's hover law from it); the step itself is
/// BaseStep3d's (base_step3d.hpp: what sim::run_in_process3d gives the logic). The 3-D logic has no command interface: this node takes no DisturbanceCommand (the scenario's disturbance acts).
#include <cstdint>
#include <memory>

#include <spdlog/logger.h>

#include "tandem/dds/dds_link.hpp"
#include "tandem/dds/reader_checks.hpp"
#include "tandem/dds/step_ports.hpp"
#include "tandem/dds/stepping_shell.hpp"
#include "base_step3d.hpp"

namespace tandem::base_uav {

class BaseNode3d final : public dds::StepNode {
 public:
  /// Creates the participant and endpoints. Throws std::runtime_error / std::invalid_argument (a scenario the
  /// 3-D logic refuses). Precondition: scenario.dimension == 3, lockstep (app::check_3d_scope).
  BaseNode3d(const dds::NodeConfig& opts, const core::Scenario& scenario, dds::NodeSync& sync, spdlog::logger& log);
  ~BaseNode3d() override;

 private:
  // StepProcess
  void open_step(std::int64_t k) override;
  std::string step(std::int64_t k) override;
  void close_step(std::int64_t k) override;

  BaseStep3d step_;
  dds::Input<core::CableSample3>& cable_in_;
  /// The dynamic base only (its hover law cancels the catenary to the tool); the kinematic base ignores the tool's
  /// position and does not subscribe to it, which takes one delivery per step off the lockstep exchange.
  dds::Input<core::VehicleSample3>* tool_in_{nullptr};
  dds::StepWriter<msg::VehicleState3PubSubType, core::VehicleSample3> out_;
  dds::FirstRefusal cable_refusal_{"CableState3"}, tool_refusal_{"VehicleState3 of the tool"};
  msg::BaseTelemetry3 telemetry_msg_;  // the stepping thread's (one at a time)

  std::unique_ptr<dds::Writer<msg::BaseTelemetry3PubSubType>> telemetry_writer_;
  std::unique_ptr<dds::Reader<msg::VehicleState3PubSubType>> vehicle_reader_;
  std::unique_ptr<dds::Reader<msg::CableState3PubSubType>> cable_reader_;
};

}  // namespace tandem::base_uav
