#pragma once
/// @file cable_node3d.hpp
/// tandem-cable-sim on a dimension: 3 scenario: CableSim3dLogic with its DDS ports in a SteppingShell
/// (tandem/dds/stepping_shell.hpp), the replier of the lockstep barrier, lockstep only. Reads both vehicles'
/// VehicleState3; once it holds both for step k it steps the cable (CableStep3d, cable_step3d.hpp) and writes
/// CableState3 k (the forces of step k, the nodes after the step), as sim::run_in_process3d does.
#include <cstdint>
#include <memory>

#include <spdlog/logger.h>

#include "tandem/dds/dds_link.hpp"
#include "tandem/dds/reader_checks.hpp"
#include "tandem/dds/step_ports.hpp"
#include "tandem/dds/stepping_shell.hpp"
#include "cable_step3d.hpp"

namespace tandem::cable_sim {

class CableNode3d final : public dds::StepNode {
 public:
  /// Creates the participant and endpoints (the scenario's segments fit CableState3: validate(Scenario) checks
  /// them against the IDL's bound). Throws std::runtime_error / std::invalid_argument (no static equilibrium).
  /// Precondition: scenario.dimension == 3, lockstep (app::check_3d_scope).
  CableNode3d(const dds::NodeConfig& opts, const core::Scenario& scenario, dds::NodeSync& sync, spdlog::logger& log);
  ~CableNode3d() override;

 private:
  // StepProcess
  std::string step(std::int64_t k) override;
  void close_step(std::int64_t k) override;

  CableStep3d step_;
  dds::Input<core::VehicleSample3>& base_in_;
  dds::Input<core::VehicleSample3>& tool_in_;
  dds::StepWriter<msg::CableState3PubSubType, core::CableSample3, 4> out_;
  dds::FirstRefusal base_refusal_{"VehicleState3 of the base"}, tool_refusal_{"VehicleState3 of the tool"};

  std::unique_ptr<dds::Reader<msg::VehicleState3PubSubType>> vehicle_reader_;       // tandem/vehicle_state3/base_uav
  std::unique_ptr<dds::Reader<msg::VehicleState3PubSubType>> tool_vehicle_reader_;  // tandem/vehicle_state3/tool_uav
};

}  // namespace tandem::cable_sim
