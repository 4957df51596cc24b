#include "tandem/sim/lockstep.hpp"

#include <stdexcept>
#include <string>
#include <utility>

#include "tandem/base_uav/base_logic.hpp"
#include "tandem/cable_sim/cable_logic.hpp"
#include "tandem/core/limits.hpp"
#include "tandem/tool_uav/tool_logic.hpp"

namespace tandem::sim {

namespace {

/// What the in-process run of a dimension records of a step, and the IDL names its refusals give (as the
/// participants' shells word them).
template <class D>
struct Recording;

template <>
struct Recording<core::Planar> {
  static constexpr const char* kVehicleType = "VehicleState";
  static constexpr const char* kCableType = "CableState";
  static core::StepRecord record(const core::VehicleSample& tool, const core::VehicleSample& base,
                                 core::CableSample cable, const core::ToolTelemetry& telemetry,
                                 const base_uav::BaseLogic<core::Planar>&) {
    return {tool, base, std::move(cable), telemetry};
  }
};

template <>
struct Recording<core::Spatial> {
  static constexpr const char* kVehicleType = "VehicleState3";
  static constexpr const char* kCableType = "CableState3";
  /// The ground station makes the same record of the same samples received (core::record_of).
  static core::StepRecord3 record(const core::VehicleSample3& tool, const core::VehicleSample3& base,
                                  core::CableSample3 cable, const core::ToolTelemetry3& telemetry,
                                  const base_uav::BaseLogic<core::Spatial>& base_logic) {
    return core::record_of(tool, base, std::move(cable), telemetry, base_logic.model().telemetry(),
                           base_logic.dynamic());
  }
};

}  // namespace

std::string refused_state(const char* input, std::int64_t step, const char* type, const core::StateCheck& c) {
  if (c.ok()) return "";
  return std::string("refused ") + input + " at step " + std::to_string(step) + ": " + type + "." + c.why;
}

template <class D>
RunResult run_in_process(const core::Scenario& scenario, core::ControllerKind kind, const StepSinkOf<D>& sink) {
  if (scenario.dimension != D::kDimension)
    throw std::invalid_argument("run_in_process<" + std::string(D::kName) + ">: scenario.dimension = " +
                                std::to_string(scenario.dimension) + ": must be " + std::to_string(D::kDimension));
  using R = Recording<D>;
  // Each logic gets its own params, built from the scenario as the participants build them.
  base_uav::BaseLogic<D> base(base_uav::BaseModel<D>::params(scenario));
  tool_uav::ToolLogic<D> tool(tool_uav::ToolDimension<D>::params(scenario), kind);
  cable_sim::CableLogic<D> cable(cable_sim::CableDimension<D>::params(scenario));
  const std::string base_input = std::string(R::kVehicleType) + " from tandem-base-uav";
  const std::string tool_input = std::string(R::kVehicleType) + " from tandem-tool-uav";
  const std::string cable_input = std::string(R::kCableType) + " from tandem-cable-sim";
  const core::StateLimits valid;  // the participants' (dds::SampleLimits)
  RunResult result;
  const auto refuse = [&](std::string why) {  // true when the state was refused (the run stops)
    if (why.empty()) return false;
    result.ok = false;
    result.error = std::move(why);
    return true;
  };
  const long long n = scenario.steps();
  for (long long k = 0; k < n; ++k) {
    // What each process receives at step k: the cable both ends' states; the tool the base's state and the
    // cable's; the base the cable's and the tool's. The record is made of these samples only, as the ground
    // station makes it from the same samples received.
    const typename D::VehicleSample base_k = base.sample();
    const typename D::VehicleSample tool_k = tool.sample();
    // A state the participants would refuse stops the run at this step, unrecorded, as it stops theirs: the cable
    // and the tool refuse the base's state, the cable and the base the tool's.
    if (refuse(refused_state(base_input.c_str(), k, R::kVehicleType, core::check_state(base_k, valid))) ||
        refuse(refused_state(tool_input.c_str(), k, R::kVehicleType, core::check_state(tool_k, valid))))
      break;
    typename D::CableSample c = cable.step(base_k, tool_k);
    if (refuse(refused_state(cable_input.c_str(), k, R::kCableType, core::check_state(c, valid)))) break;
    const typename D::ToolTelemetry tel = tool.advance(base_k, c);
    base.advance(c, tool_k);
    const core::CableStatus status = c.status;
    const typename D::StepRecord rec = R::record(tool_k, base_k, std::move(c), tel, base);
    if (sink) sink(rec);
    ++result.steps;
    if (status != core::CableStatus::kOk) {
      result.ok = false;
      result.error = std::string("cable: ") + core::to_string(status) + " at step " + std::to_string(k);
      break;
    }
    if (!tool_k.p_m.allFinite() || !base_k.p_m.allFinite()) {
      result.ok = false;
      result.error = "non-finite vehicle state at step " + std::to_string(k);
      break;
    }
  }
  return result;
}

template RunResult run_in_process<core::Planar>(const core::Scenario&, core::ControllerKind,
                                                const StepSinkOf<core::Planar>&);
template RunResult run_in_process<core::Spatial>(const core::Scenario&, core::ControllerKind,
                                                 const StepSinkOf<core::Spatial>&);

}  // namespace tandem::sim
