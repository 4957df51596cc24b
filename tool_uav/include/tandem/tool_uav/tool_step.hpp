#pragma once
/// @file tool_step.hpp
/// The tool's part of a step between its inputs and ToolLogic<D>, without DDS, once for both dimensions: at step k
/// the logic gets what the in-process runner gives it (the base's state k, cable k). ToolNode<D> runs it on DDS;
/// the stepping shell's tests run it on an in-memory bus against the in-process run.
#include <cstdint>
#include <string>

#include "tandem/core/step_end.hpp"
#include "tandem/tool_uav/tool_logic.hpp"

namespace tandem::tool_uav {

template <class D>
class ToolStep {
 public:
  using VehicleSample = typename D::VehicleSample;
  using CableSample = typename D::CableSample;
  using ToolTelemetry = typename D::ToolTelemetry;

  /// Throws std::invalid_argument (ToolLogic). steps: of the run (the last step's successor is not checked).
  ToolStep(const ToolLogicParams<D>& params, core::ControllerKind kind, std::int64_t steps)
      : logic_(params, kind), steps_(steps) {}

  /// The state that opens step k (the tool's vehicle state k).
  VehicleSample open() const { return logic_.sample(); }

  /// Applies a trajectory command before the step (ToolLogic::apply with the base position it will use).
  core::CommandResult apply(const typename D::TrajectoryCommand& cmd, const typename D::Vec& base_position_m) {
    return logic_.apply(cmd, base_position_m);
  }

  /// Step k on the base's state k and cable k: "" or why the run must end. cable_estimated: cable_k is the
  /// logic's catenary estimate (real time, the cable's stream stopped), as the telemetry records where it can.
  std::string step(std::int64_t k, const VehicleSample& base_k, const CableSample& cable_k,
                   bool cable_estimated = false) {
    telemetry_ = logic_.advance(base_k, cable_k);
    if constexpr (requires { telemetry_.cable_estimated; }) telemetry_.cable_estimated = cable_estimated;
    return core::non_finite_successor(logic_.state(), k, steps_, "tool");
  }

  /// What the last step's controller computed (the tool's telemetry of that step).
  const ToolTelemetry& telemetry() const { return telemetry_; }
  const ToolLogic<D>& logic() const { return logic_; }

 private:
  ToolLogic<D> logic_;
  std::int64_t steps_;
  ToolTelemetry telemetry_{};
};

}  // namespace tandem::tool_uav
