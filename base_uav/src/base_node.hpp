#pragma once
/// @file base_node.hpp
/// tandem-base-uav's DDS adapter around BaseUavLogic: read -> validate -> convert -> advance -> convert -> write.
/// Reads CableState and the tool's VehicleState, DisturbanceCommand; writes its VehicleState and CommandAck.
#include <deque>
#include <memory>
#include <optional>
#include <vector>

#include <spdlog/logger.h>

#include "tandem/base_uav/base_logic.hpp"
#include "tandem/dds/lockstep.hpp"
#include "tandem/dds/node.hpp"
#include "tandem/dds/validate.hpp"

namespace tandem::base_uav {

class BaseNode {
 public:
  /// Creates the participant and endpoints. Throws std::runtime_error / std::invalid_argument.
  BaseNode(const dds::NodeOptions& opts, const core::Scenario& scenario, dds::NodeSync& sync, spdlog::logger& log);
  ~BaseNode();
  /// Runs until the end of the run; returns the exit status (0 ok, 1 failed).
  int run();

 private:
  struct Pending {
    std::uint64_t id;
    std::optional<core::DisturbanceCommand> cmd;  // empty: refused at conversion (reason)
    std::string reason;
  };
  void on_vehicle(const msg::VehicleState& m);
  void on_cable(const msg::CableState& m);
  void on_command(const msg::DisturbanceCommand& m);
  bool ready_locked() const;
  /// Lockstep: inputs in and the recorder's flow-control window open.
  bool may_step_locked() const;
  /// Lockstep: steps while may_step_locked() (lock held; any thread, through gate_).
  void step_ready_locked(std::unique_lock<std::mutex>& lk);
  void step_locked(std::unique_lock<std::mutex>& lk);
  core::VehicleSample tool_input_locked(std::int64_t k) const;
  bool endpoints_matched() const;
  void publish_state(const core::VehicleSample& s, msg::VehicleState& m);
  void resend_latest();
  void apply_commands(std::int64_t step);
  /// Lock held on entry and return (released while the acknowledgements are written).
  void apply_commands_locked(std::unique_lock<std::mutex>& lk, std::int64_t step);
  int run_lockstep();
  int run_realtime();
  /// Why the run must end now ("" = go on): an interruption, the ground station's stop, and (lockstep) a lost peer.
  std::string check_abort_locked(bool lost_peers_end_the_run) const;

  dds::NodeOptions opts_;
  core::Scenario scenario_;
  std::string hash_;
  dds::NodeSync& sync_;
  spdlog::logger& log_;
  dds::SampleLimits limits_;
  BaseUavLogic logic_;
  const bool needs_tool_;  // dynamic mode only: the kinematic base ignores the tool's state

  // Guarded by sync_.mu:
  std::int64_t k_{0};  // step being waited for
  dds::StepGate gate_;  // lockstep: open while the run steps
  std::string error_;   // lockstep: why a step ended the run
  dds::StepRing<core::VehicleSample> tool_in_, out_;
  dds::StepRing<core::CableSample> cable_in_;
  std::optional<core::VehicleSample> latest_tool_;  // real time
  std::optional<core::CableSample> latest_cable_;   // real time
  std::deque<Pending> commands_;
  dds::DropCounts drops_;
  dds::NodeStats stats_;

  msg::VehicleState out_msg_;     // the stepping thread's (one at a time: gate_)
  msg::VehicleState resend_msg_;  // the node's own thread's (resends)
  msg::CommandAck ack_msg_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Session> session_;
  std::unique_ptr<dds::Writer<msg::VehicleStatePubSubType>> state_writer_;
  std::unique_ptr<dds::Writer<msg::CommandAckPubSubType>> ack_writer_;
  std::unique_ptr<dds::Reader<msg::VehicleStatePubSubType>> vehicle_reader_;
  std::unique_ptr<dds::Reader<msg::CableStatePubSubType>> cable_reader_;
  std::unique_ptr<dds::Reader<msg::DisturbanceCommandPubSubType>> command_reader_;
};

}  // namespace tandem::base_uav
