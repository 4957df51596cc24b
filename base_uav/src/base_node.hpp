#pragma once
/// @file base_node.hpp
/// tandem-base-uav's DDS adapter around BaseUavLogic: read -> validate -> convert -> advance -> convert -> write.
/// Reads CableState and the tool's VehicleState, DisturbanceCommand; writes its VehicleState and CommandAck.
#include <deque>
#include <memory>
#include <optional>

#include <spdlog/logger.h>

#include "tandem/base_uav/base_logic.hpp"
#include "tandem/dds/stepping_node.hpp"

namespace tandem::base_uav {

class BaseNode : private dds::SteppingNode {
 public:
  /// Creates the participant and endpoints. Throws std::runtime_error / std::invalid_argument.
  BaseNode(const dds::NodeConfig& opts, const core::Scenario& scenario, dds::NodeSync& sync, spdlog::logger& log);
  ~BaseNode() override;
  /// Runs until the end of the run; returns the exit status (0 ok, 1 failed).
  int run();

 private:
  void on_vehicle(const msg::VehicleState& m);
  void on_cable(const msg::CableState& m);
  void on_command(const msg::DisturbanceCommand& m);
  bool endpoints_matched() const override;
  bool ready_locked() const override;
  std::string missing_inputs_locked() const override;
  void step_locked(std::unique_lock<std::mutex>& lk) override;
  void resend_latest() override;
  core::VehicleSample tool_input_locked(std::int64_t k) const;
  void publish_state(const core::VehicleSample& s, msg::VehicleState& m);
  void apply_commands(std::int64_t step);
  /// Lock held on entry and return (released while the acknowledgements are written).
  void apply_commands_locked(std::unique_lock<std::mutex>& lk, std::int64_t step);
  int run_lockstep();
  int run_realtime();

  BaseUavLogic logic_;
  const bool needs_tool_;  // dynamic mode only: the kinematic base ignores the tool's state

  // Guarded by sync_.mu:
  dds::StepRing<core::VehicleSample> tool_in_, out_;
  dds::StepRing<core::CableSample> cable_in_;
  std::optional<core::VehicleSample> latest_tool_;  // real time
  std::optional<core::CableSample> latest_cable_;   // real time
  std::deque<dds::PendingCommand<core::DisturbanceCommand>> commands_;

  msg::VehicleState out_msg_;     // the stepping thread's (one at a time: gate_)
  msg::VehicleState resend_msg_;  // the node's own thread's (resends)
  std::unique_ptr<dds::Writer<msg::VehicleStatePubSubType>> state_writer_;
  std::unique_ptr<dds::CommandAcks> acks_;
  std::unique_ptr<dds::Reader<msg::VehicleStatePubSubType>> vehicle_reader_;
  std::unique_ptr<dds::Reader<msg::CableStatePubSubType>> cable_reader_;
  std::unique_ptr<dds::Reader<msg::DisturbanceCommandPubSubType>> command_reader_;
};

}  // namespace tandem::base_uav
