#pragma once
/// @file base_node.hpp
/// tandem-base-uav, once for both dimensions: BaseStep<D> (base_step.hpp) with its DDS ports in a SteppingShell
/// (tandem/dds/stepping_shell.hpp). Reads D's CableState, the tool's state (the dynamic base only) and
/// DisturbanceCommand; writes its own state (Wire<D>::vehicle_topic), CommandAck and, where D's wire has one, the
/// base's telemetry every step (3-D: BaseTelemetry3, zero for the kinematic base). In real time, a stopped
/// CableState leaves the dynamic base on the quasi-static catenary force, a stopped tool state at its last.
#include <cstdint>
#include <memory>
#include <string>
#include <type_traits>

#include <spdlog/logger.h>

#include "tandem/dds/dds_link.hpp"
#include "tandem/dds/reader_checks.hpp"
#include "tandem/dds/step_ports.hpp"
#include "tandem/dds/stepping_shell.hpp"
#include "tandem/dds/wire.hpp"
#include "base_step.hpp"

namespace tandem::base_uav {

/// Whether wire W carries the base's telemetry (Wire<core::Spatial>: BaseTelemetry3; the planar wire none yet).
template <class W>
concept WithBaseTelemetry = requires { typename W::BaseTelemetryMsg; };

/// The base's telemetry stream of a wire that has one: its writer and the stepping thread's message.
template <class W>
struct BaseTelemetryOut {
  dds::Writer<typename W::BaseTelemetryMsg>* writer{nullptr};
  typename W::BaseTelemetryMsg::type msg;
};
struct NoBaseTelemetry {};

/// The inputs the base node reads, for D (named by D's IDL types and the writer, in timeouts and stale-stream
/// logs). Real time: a stopped CableState leaves the dynamic base on the catenary estimate (BaseStep::estimate;
/// the kinematic base ignores the cable), a stopped tool state keeps its last; a new tool state does not wake the
/// shell's thread, a new CableState does.
template <class D>
dds::InputSpec base_cable_input(bool dynamic) {
  return {std::string(dds::Wire<D>::kCableType) + " from " + dds::participant_name(dds::Role::kCable),
          dds::Role::kCable, dds::OnStale::kEstimate, dynamic ? ": the plant holds the catenary estimate" : ""};
}
template <class D>
dds::InputSpec base_tool_input() {
  return {std::string(dds::Wire<D>::kVehicleType) + " from " + dds::participant_name(dds::Role::kTool),
          dds::Role::kTool, dds::OnStale::kKeepLast, "", "", false};
}

template <class D>
class BaseNode final : public dds::StepNode {
 public:
  using VehicleSample = typename D::VehicleSample;
  using CableSample = typename D::CableSample;

  /// Creates the participant and endpoints (kept by StepNode until the destructor). Throws std::runtime_error / std::invalid_argument (a scenario the
  /// logic refuses).
  BaseNode(const dds::NodeConfig& opts, const core::Scenario& scenario, dds::NodeSync& sync, spdlog::logger& log);
  ~BaseNode() override;

 private:
  using Wire = dds::Wire<D>;
  static constexpr bool kTelemetry = WithBaseTelemetry<Wire>;

  // StepProcess
  void open_step(std::int64_t k) override;
  std::string step(std::int64_t k) override;
  void close_step(std::int64_t k) override;

  BaseStep<D> step_;
  dds::Input<CableSample>& cable_in_;
  /// The dynamic base only (catenary cancellation); the kinematic (paper) base ignores the tool's state and does
  /// not subscribe to it, which takes one delivery per step off the lockstep exchange.
  dds::Input<VehicleSample>* tool_in_{nullptr};
  dds::StepWriter<typename Wire::VehicleMsg, VehicleSample> out_;
  dds::CommandPort<msg::DisturbanceCommandPubSubType, core::DisturbanceCommand> commands_;
  dds::FirstRefusal cable_refusal_, tool_refusal_;

  std::conditional_t<kTelemetry, BaseTelemetryOut<Wire>, NoBaseTelemetry> telemetry_;
};

extern template class BaseNode<core::Planar>;
extern template class BaseNode<core::Spatial>;

}  // namespace tandem::base_uav
