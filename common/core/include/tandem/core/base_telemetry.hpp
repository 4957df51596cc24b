#pragma once
/// @file base_telemetry.hpp
/// What the planar base reports each step: its dynamic hover law's command and the disturbance force it flew
/// under (the planar counterpart of core::BaseTelemetry3, samples3d.hpp). Units in the names; world frame.
#include <cstdint>

#include "tandem/core/types.hpp"

namespace tandem::core {

/// The planar base at step k (base_uav::BaseModel<Planar>::telemetry()). The dynamic base: the hover law's
/// output at t_k (eq. 2's thrust and torque, its commanded pitch and whether the tilt bound clipped it) and the
/// disturbance force d(t_k) that acted with the cable's over the period; the kinematic base: all zero (its
/// disturbance is a displacement, base.csv's position shows it).
struct BaseTelemetry {
  std::int64_t step{0};
  double t_s{0.0};
  double thrust_n{0.0};
  double torque_nm{0.0};
  double beta_c_rad{0.0};
  bool tilt_clamped{false};
  Vec2 disturbance_force_n{Vec2::Zero()};  ///< external force on the base besides the cable's, W [N]
};

}  // namespace tandem::core
