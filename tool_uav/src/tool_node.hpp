#pragma once
/// @file tool_node.hpp
/// tandem-tool-uav's DDS adapter around ToolUavLogic: read -> validate -> convert -> advance -> convert -> write.
/// Reads CableState, the base's VehicleState and TrajectoryCommand; writes its VehicleState, ToolTelemetry and
/// CommandAck. The controller sees the base only through the base's VehicleState; the plant sees the cable
/// only through CableState.
#include <deque>
#include <memory>
#include <optional>

#include <spdlog/logger.h>

#include "tandem/tool_uav/tool_logic.hpp"
#include "tandem/dds/stepping_node.hpp"

namespace tandem::tool_uav {

class ToolNode : private dds::SteppingNode {
 public:
  /// Creates the participant and endpoints. Throws std::runtime_error / std::invalid_argument.
  ToolNode(const dds::NodeConfig& opts, const core::Scenario& scenario, core::ControllerKind kind, dds::NodeSync& sync,
           spdlog::logger& log);
  ~ToolNode() override;
  /// Runs until the end of the run; returns the exit status (0 ok, 1 failed).
  int run();

 private:
  void on_vehicle(const msg::VehicleState& m);
  void on_cable(const msg::CableState& m);
  void on_command(const msg::TrajectoryCommand& m);
  bool endpoints_matched() const override;
  bool ready_locked() const override;
  std::string missing_inputs_locked() const override;
  void step_locked(std::unique_lock<std::mutex>& lk) override;
  void resend_latest() override;
  void publish_state(const core::VehicleSample& s, msg::VehicleState& m);
  void apply_commands(std::int64_t step, const core::Vec2& base_position_m);
  /// Lock held on entry and return (released while the acknowledgements are written).
  void apply_commands_locked(std::unique_lock<std::mutex>& lk, std::int64_t step, const core::Vec2& base_position_m);
  void publish_telemetry(const core::ToolTelemetry& t);
  int run_lockstep();
  int run_realtime();

  ToolUavLogic logic_;

  // Guarded by sync_.mu:
  std::chrono::steady_clock::time_point last_step_end_{};
  double longest_wait_s_{0.0};
  std::int64_t longest_wait_step_{0};
  dds::StepRing<core::VehicleSample> base_in_, out_;
  dds::StepRing<core::CableSample> cable_in_;
  std::optional<core::VehicleSample> latest_base_;  // real time
  std::optional<core::CableSample> latest_cable_;   // real time
  std::deque<dds::PendingCommand<core::TrajectoryCommand>> commands_;

  msg::VehicleState out_msg_;     // the stepping thread's (one at a time: gate_)
  msg::VehicleState resend_msg_;  // the node's own thread's (resends)
  msg::ToolTelemetry telemetry_msg_;
  std::unique_ptr<dds::Writer<msg::VehicleStatePubSubType>> state_writer_;
  std::unique_ptr<dds::CommandAcks> acks_;
  std::unique_ptr<dds::Writer<msg::ToolTelemetryPubSubType>> telemetry_writer_;
  std::unique_ptr<dds::Reader<msg::VehicleStatePubSubType>> vehicle_reader_;
  std::unique_ptr<dds::Reader<msg::CableStatePubSubType>> cable_reader_;
  std::unique_ptr<dds::Reader<msg::TrajectoryCommandPubSubType>> command_reader_;
};

}  // namespace tandem::tool_uav
