#pragma once
/// @file cable_node.hpp
/// tandem-cable-sim, once for both dimensions: CableStep<D> (cable_step.hpp) with its DDS ports in a SteppingShell
/// (tandem/dds/stepping_shell.hpp), the replier of the lockstep barrier. Reads both vehicles' states (Wire<D>'s
/// VehicleState topics); once it holds both for step k it steps the cable and writes D's CableState k. In real time
/// it steps with the latest states, a stopped vehicle stream leaving that end where it was last seen.
#include <cstdint>
#include <memory>
#include <string>

#include <spdlog/logger.h>

#include "tandem/dds/dds_link.hpp"
#include "tandem/dds/reader_checks.hpp"
#include "tandem/dds/step_ports.hpp"
#include "tandem/dds/stepping_shell.hpp"
#include "tandem/dds/wire.hpp"
#include "cable_step.hpp"

namespace tandem::cable_sim {

/// The input on which the cable node reads vehicle `from`'s state of dimension D: named "VehicleState3 from
/// tandem-base-uav" (D's IDL type, the writer) in timeouts and stale-stream logs; in real time a stopped stream does
/// not end the run, the cable keeping that end where it was last seen.
template <class D>
dds::InputSpec cable_vehicle_input(dds::Role from) {
  return {std::string(dds::Wire<D>::kVehicleType) + " from " + dds::participant_name(from), from,
          dds::OnStale::kKeepLast, ": its end stays where it was"};
}

template <class D>
class CableNode final : public dds::StepNode {
 public:
  using VehicleSample = typename D::VehicleSample;
  using CableSample = typename D::CableSample;

  /// Creates the participant and endpoints (the scenario's segments fit D's CableState: validate(Scenario) checks
  /// them against the IDL's bound). Throws std::runtime_error / std::invalid_argument (no static equilibrium).
  CableNode(const dds::NodeConfig& opts, const core::Scenario& scenario, dds::NodeSync& sync, spdlog::logger& log);
  ~CableNode() override;

 private:
  // StepProcess
  std::string step(std::int64_t k) override;
  void close_step(std::int64_t k) override;

  CableStep<D> step_;
  dds::Input<VehicleSample>& base_in_;
  dds::Input<VehicleSample>& tool_in_;
  dds::StepWriter<typename dds::Wire<D>::CableMsg, CableSample, 4> out_;
  dds::FirstRefusal base_refusal_, tool_refusal_;
};

extern template class CableNode<core::Planar>;
extern template class CableNode<core::Spatial>;

}  // namespace tandem::cable_sim
