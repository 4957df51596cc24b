#pragma once
/// @file base_step3d.hpp
/// The base's part of a 3-D lockstep step between its inputs and BaseUav3dLogic, without DDS: at step k the logic
/// gets what sim::run_in_process3d gives it (cable k's force on the base, the tool's position of step k; the
/// kinematic base ignores the latter, and its node does not subscribe to it). BaseNode3d runs it on DDS; the
/// stepping shell's tests run it on an in-memory bus against run_in_process3d.
#include <cstdint>
#include <string>

#include "tandem/base_uav/base_logic3d.hpp"

namespace tandem::base_uav {

class BaseStep3d {
 public:
  /// Throws std::invalid_argument (BaseUav3dLogic). steps: of the run (the last step's successor is not checked).
  BaseStep3d(const core::SpaceRunParams& params, std::int64_t steps) : logic_(params), steps_(steps) {}

  /// The dynamic base reads the tool's VehicleState3; the kinematic one does not.
  bool reads_tool() const { return logic_.dynamic(); }

  /// The state that opens step k (VehicleState3 k).
  core::VehicleSample3 open() const { return logic_.sample(); }

  /// Step k on CableState3 k and the tool's VehicleState3 k (null when !reads_tool()): "" or why the run must end.
  std::string step(std::int64_t k, const core::CableSample3& cable_k, const core::VehicleSample3* tool_k) {
    telemetry_ = logic_.advance(cable_k.force_on_base_n, tool_k ? tool_k->p_m : core::Vec3::Zero());
    const core::RigidBodyState next = logic_.state();
    if (k + 1 < steps_ && (!next.p_m.allFinite() || !next.v_mps.allFinite()))
      return "non-finite base state at step " + std::to_string(k + 1);
    return "";
  }

  /// What the last step's hover law computed (BaseTelemetry3 of that step; zero for the kinematic base).
  const core::BaseTelemetry3& telemetry() const { return telemetry_; }
  const BaseUav3dLogic& logic() const { return logic_; }

 private:
  BaseUav3dLogic logic_;
  std::int64_t steps_;
  core::BaseTelemetry3 telemetry_{};
};

}  // namespace tandem::base_uav
