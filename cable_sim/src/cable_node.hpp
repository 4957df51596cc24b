#pragma once
/// @file cable_node.hpp
/// tandem-cable-sim's DDS adapter around CableSimLogic: the replier of the lockstep barrier. Reads both
/// vehicles' VehicleState; once it holds both for step k it computes and writes CableState k.
#include <memory>
#include <optional>
#include <vector>

#include <spdlog/logger.h>

#include "tandem/cable_sim/cable_logic.hpp"
#include "tandem/dds/lockstep.hpp"
#include "tandem/dds/node.hpp"
#include "tandem/dds/validate.hpp"

namespace tandem::cable_sim {

class CableNode {
 public:
  CableNode(const dds::NodeOptions& opts, const core::Scenario& scenario, dds::NodeSync& sync, spdlog::logger& log);
  ~CableNode();
  int run();

 private:
  void on_vehicle(const msg::VehicleState& m, core::VehicleId topic_vehicle);
  bool ready_locked() const { return base_in_.has(k_) && tool_in_.has(k_); }
  /// Lockstep: steps while the inputs are in (lock held; any thread, through gate_).
  void step_ready_locked(std::unique_lock<std::mutex>& lk);
  void step_locked(std::unique_lock<std::mutex>& lk);
  bool endpoints_matched() const;
  void publish(const core::CableSample& s, msg::CableState& m);
  void resend_latest();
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
  CableSimLogic logic_;

  // Guarded by sync_.mu:
  std::int64_t k_{0};
  dds::StepGate gate_;  // lockstep: open while the run steps
  std::string error_;   // lockstep: why a step ended the run
  dds::StepRing<core::VehicleSample> base_in_, tool_in_;
  dds::StepRing<core::CableSample, 4> out_;
  std::optional<core::VehicleSample> latest_base_, latest_tool_;  // real time
  dds::DropCounts drops_;
  dds::NodeStats stats_;

  msg::CableState out_msg_;     // the stepping thread's (one at a time: gate_)
  msg::CableState resend_msg_;  // the node's own thread's (resends)
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Session> session_;
  std::unique_ptr<dds::Writer<msg::CableStatePubSubType>> cable_writer_;
  std::unique_ptr<dds::Reader<msg::VehicleStatePubSubType>> vehicle_reader_;       // tandem/vehicle_state/base_uav
  std::unique_ptr<dds::Reader<msg::VehicleStatePubSubType>> tool_vehicle_reader_;  // tandem/vehicle_state/tool_uav
};

}  // namespace tandem::cable_sim
