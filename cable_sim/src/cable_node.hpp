#pragma once
/// @file cable_node.hpp
/// tandem-cable-sim: CableSimLogic with its DDS ports in a SteppingShell (tandem/dds/stepping_shell.hpp), the
/// replier of the lockstep barrier. Reads both vehicles' VehicleState; once it holds both for step k it computes
/// and writes CableState k.
#include <cstdint>
#include <memory>

#include <spdlog/logger.h>

#include "tandem/cable_sim/cable_logic.hpp"
#include "tandem/dds/dds_link.hpp"
#include "tandem/dds/step_ports.hpp"
#include "tandem/dds/stepping_shell.hpp"

namespace tandem::cable_sim {

class CableNode final : public dds::StepNode {
 public:
  /// Creates the participant and endpoints (the scenario's segments fit CableState: validate(Scenario) checks
  /// them against the IDL's bound). Throws std::runtime_error.
  CableNode(const dds::NodeConfig& opts, const core::Scenario& scenario, dds::NodeSync& sync, spdlog::logger& log);
  ~CableNode() override;

 private:
  // StepProcess
  std::string step(std::int64_t k) override;
  void close_step(std::int64_t k) override;

  CableSimLogic logic_;
  dds::Input<core::VehicleSample>& base_in_;
  dds::Input<core::VehicleSample>& tool_in_;
  dds::StepWriter<msg::CableStatePubSubType, core::CableSample, 4> out_;
  core::CableSample result_;  // the stepping thread's: the last step's

  std::unique_ptr<dds::Reader<msg::VehicleStatePubSubType>> vehicle_reader_;       // tandem/vehicle_state/base_uav
  std::unique_ptr<dds::Reader<msg::VehicleStatePubSubType>> tool_vehicle_reader_;  // tandem/vehicle_state/tool_uav
};

}  // namespace tandem::cable_sim
