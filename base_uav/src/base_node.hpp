#pragma once
/// @file base_node.hpp
/// tandem-base-uav: BaseUavLogic with its DDS ports in a SteppingShell (tandem/dds/stepping_shell.hpp).
/// Reads CableState, the tool's VehicleState (the dynamic base only) and DisturbanceCommand; writes its
/// VehicleState and CommandAck.
#include <cstdint>
#include <memory>

#include <spdlog/logger.h>

#include "tandem/base_uav/base_logic.hpp"
#include "tandem/core/catenary.hpp"
#include "tandem/dds/dds_link.hpp"
#include "tandem/dds/step_ports.hpp"
#include "tandem/dds/stepping_shell.hpp"

namespace tandem::base_uav {

class BaseNode final : public dds::StepNode {
 public:
  /// Creates the participant and endpoints. Throws std::runtime_error / std::invalid_argument.
  BaseNode(const dds::NodeConfig& opts, const core::Scenario& scenario, dds::NodeSync& sync, spdlog::logger& log);
  ~BaseNode() override;

 private:
  // StepProcess
  void open_step(std::int64_t k) override;
  std::string step(std::int64_t k) override;

  core::CatenaryParams catenary_;  // real time: the force on the base while CableState has stopped
  BaseUavLogic logic_;
  dds::Input<core::CableSample>& cable_in_;
  /// The dynamic base only (catenary cancellation); the kinematic (paper) base ignores the tool's state and does
  /// not subscribe to it, which takes one delivery per step off the lockstep exchange.
  dds::Input<core::VehicleSample>* tool_in_{nullptr};
  dds::StepWriter<msg::VehicleStatePubSubType, core::VehicleSample> out_;
  dds::CommandQueue<core::DisturbanceCommand> commands_;

  std::unique_ptr<dds::CommandAcks> acks_;
  std::unique_ptr<dds::Reader<msg::VehicleStatePubSubType>> vehicle_reader_;
  std::unique_ptr<dds::Reader<msg::CableStatePubSubType>> cable_reader_;
  std::unique_ptr<dds::Reader<msg::DisturbanceCommandPubSubType>> command_reader_;
};

}  // namespace tandem::base_uav
