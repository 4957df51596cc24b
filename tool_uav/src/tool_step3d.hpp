#pragma once
/// @file tool_step3d.hpp
/// The tool's part of a 3-D lockstep step between its inputs and ToolUav3dLogic, without DDS: at step k the logic
/// gets what sim::run_in_process3d gives it (the base's position of step k, cable k's force on the tool).
/// ToolNode3d runs it on DDS; the stepping shell's tests run it on an in-memory bus against run_in_process3d.
#include <cstdint>
#include <string>

#include "tandem/tool_uav/tool_logic3d.hpp"

namespace tandem::tool_uav {

class ToolStep3d {
 public:
  /// Throws std::invalid_argument (ToolUav3dLogic). steps: of the run (the last step's successor is not checked).
  ToolStep3d(const core::SpaceRunParams& params, core::ControllerKind kind, std::int64_t steps)
      : logic_(params, kind), steps_(steps) {}

  /// The state that opens step k (VehicleState3 k).
  core::VehicleSample3 open() const { return logic_.sample(); }

  /// Step k on the base's VehicleState3 k and CableState3 k: "" or why the run must end.
  std::string step(std::int64_t k, const core::VehicleSample3& base_k, const core::CableSample3& cable_k) {
    telemetry_ = logic_.advance(base_k.p_m, cable_k.force_on_tool_n);
    const core::RigidBodyState& next = logic_.state();
    if (k + 1 < steps_ && (!next.p_m.allFinite() || !next.v_mps.allFinite()))
      return "non-finite tool state at step " + std::to_string(k + 1);
    return "";
  }

  /// What the last step's controller computed (ToolTelemetry3 of that step).
  const core::ToolTelemetry3& telemetry() const { return telemetry_; }
  const ToolUav3dLogic& logic() const { return logic_; }

 private:
  ToolUav3dLogic logic_;
  std::int64_t steps_;
  core::ToolTelemetry3 telemetry_{};
};

}  // namespace tandem::tool_uav
