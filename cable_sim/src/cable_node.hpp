#pragma once
/// @file cable_node.hpp
/// tandem-cable-sim's DDS adapter around CableSimLogic: the replier of the lockstep barrier. Reads both
/// vehicles' VehicleState; once it holds both for step k it computes and writes CableState k.
#include <memory>
#include <optional>

#include <spdlog/logger.h>

#include "tandem/cable_sim/cable_logic.hpp"
#include "tandem/dds/stepping_node.hpp"

namespace tandem::cable_sim {

class CableNode : private dds::SteppingNode {
 public:
  CableNode(const dds::NodeConfig& opts, const core::Scenario& scenario, dds::NodeSync& sync, spdlog::logger& log);
  ~CableNode() override;
  int run();

 private:
  void on_vehicle(const msg::VehicleState& m, core::VehicleId topic_vehicle);
  bool endpoints_matched() const override;
  bool ready_locked() const override { return base_in_.has(k_) && tool_in_.has(k_); }
  std::string missing_inputs_locked() const override;
  void step_locked(std::unique_lock<std::mutex>& lk) override;
  void resend_latest() override;
  void publish(const core::CableSample& s, msg::CableState& m);
  int run_lockstep();
  int run_realtime();

  CableSimLogic logic_;

  // Guarded by sync_.mu:
  dds::StepRing<core::VehicleSample> base_in_, tool_in_;
  dds::StepRing<core::CableSample, 4> out_;
  std::optional<core::VehicleSample> latest_base_, latest_tool_;  // real time

  msg::CableState out_msg_;     // the stepping thread's (one at a time: gate_)
  msg::CableState resend_msg_;  // the node's own thread's (resends)
  std::unique_ptr<dds::Writer<msg::CableStatePubSubType>> cable_writer_;
  std::unique_ptr<dds::Reader<msg::VehicleStatePubSubType>> vehicle_reader_;       // tandem/vehicle_state/base_uav
  std::unique_ptr<dds::Reader<msg::VehicleStatePubSubType>> tool_vehicle_reader_;  // tandem/vehicle_state/tool_uav
};

}  // namespace tandem::cable_sim
