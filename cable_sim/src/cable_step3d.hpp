#pragma once
/// @file cable_step3d.hpp
/// The cable's part of a 3-D lockstep step between its inputs and CableSim3dLogic, without DDS: at step k the
/// cable gets both vehicles' VehicleState3 k, as in sim::run_in_process3d. CableNode3d runs it on DDS; the
/// stepping shell's tests run it on an in-memory bus against run_in_process3d.
#include <cstdint>
#include <string>

#include "tandem/cable_sim/cable_logic3d.hpp"

namespace tandem::cable_sim {

class CableStep3d {
 public:
  /// Throws std::invalid_argument (CableSim3dLogic: no static equilibrium between the initial ends).
  explicit CableStep3d(const core::SpaceRunParams& params) : logic_(params) {}

  /// Step k on both vehicles' VehicleState3 k: result() is CableState3 k; "" or why the run must end (a failed
  /// cable step; the vehicles end at that step too, as they read its status).
  std::string step(std::int64_t k, const core::VehicleSample3& base_k, const core::VehicleSample3& tool_k) {
    result_ = logic_.step(base_k, tool_k);
    if (result_.status != core::CableStatus::kOk)
      return std::string("cable: ") + core::to_string(result_.status) + " at step " + std::to_string(k);
    return "";
  }

  /// CableState3 of the last step.
  const core::CableSample3& result() const { return result_; }

 private:
  CableSim3dLogic logic_;
  core::CableSample3 result_{};
};

}  // namespace tandem::cable_sim
