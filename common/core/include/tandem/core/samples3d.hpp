#pragma once
/// @file samples3d.hpp
/// One step of a dimension: 3 run, everything about it (what the 3-D runner hands its sink and the recorder
/// writes). World frame: x, y horizontal, z up. Forces: exerted by the cable on the named body.
#include <cstdint>
#include <vector>

#include "tandem/core/cable.hpp"
#include "tandem/core/catenary.hpp"
#include "tandem/core/controller3d.hpp"
#include "tandem/core/rigid_body.hpp"

namespace tandem::core {

struct StepRecord3 {
  std::int64_t step{0};
  double t_s{0.0};
  RigidBodyState tool{};           ///< at t_s, before the step's control acts
  RigidBodyState base{};           ///< at t_s
  ControlOutput3 base_control{};         ///< dynamic base: what its hover law computed at t_s (else zero)
  ActuatorSaturation base_saturation{};  ///< dynamic base: its bounds clamped thrust or torque over the period
  Vec3 p_desired_m{Vec3::Zero()};  ///< q1^d(t_s)
  double yaw_reference_rad{0.0};
  ControlOutput3 control{};        ///< what the controller computed at t_s
  ActuatorSaturation saturation{};  ///< the bounds clamped the commanded thrust or torque over the period
  Vec3 sigma_true_mps2{Vec3::Zero()};     ///< believed minus true acceleration (the residual EHGO estimates)
  Vec3 catenary_tension_n{Vec3::Zero()};  ///< T^c the controller cancelled
  CatenaryStatus catenary_status{CatenaryStatus::kOk};
  Vec3 force_on_tool_n{Vec3::Zero()};
  Vec3 force_on_base_n{Vec3::Zero()};
  CableStatus cable_status{CableStatus::kOk};
  std::vector<Vec3> nodes_m;  ///< N+1 cable nodes at t_s, base first
};

}  // namespace tandem::core
