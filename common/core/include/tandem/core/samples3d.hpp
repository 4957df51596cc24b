#pragma once
/// @file samples3d.hpp
/// One step of a dimension: 3 run, everything about it (what the 3-D runner hands its sink and the recorder
/// writes), and what the 3-D components exchange at each step (the DDS layer converts them to the msg::*3
/// topics). World frame: x, y horizontal, z up. Forces: exerted by the cable on the named body.
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "tandem/core/cable.hpp"
#include "tandem/core/catenary.hpp"
#include "tandem/core/controller3d.hpp"
#include "tandem/core/rigid_body.hpp"
#include "tandem/core/samples.hpp"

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
  std::vector<Vec3> nodes_m;  ///< N+1 cable nodes after the step (at t_s + period), base first: CableSample3::nodes_m
};

/// A vehicle's rigid-body state at step k, as its peers receive it (msg::VehicleState3).
struct VehicleSample3 {
  std::int64_t step{0};
  double t_s{0.0};
  VehicleId vehicle{VehicleId::kTool};
  Vec3 p_m{Vec3::Zero()};
  Vec3 v_mps{Vec3::Zero()};
  /// R_WB as a unit quaternion, the one of the two with w >= 0 (as the recorder writes it).
  Eigen::Quaterniond q_wb{Eigen::Quaterniond::Identity()};
  Vec3 omega_radps{Vec3::Zero()};  ///< body frame
};

/// The sample of a vehicle in state x at step k, time t_s (the attitude as quaternion_of(x.r_wb)).
inline VehicleSample3 sample_of(std::int64_t step, double t_s, VehicleId vehicle, const RigidBodyState& x) {
  return VehicleSample3{step, t_s, vehicle, x.p_m, x.v_mps, quaternion_of(x.r_wb), x.omega_radps};
}

/// The cable's forces at step k (held by the vehicles over [t_k, t_k+1)) and its nodes (msg::CableState3).
struct CableSample3 {
  std::int64_t step{0};
  double t_s{0.0};
  Vec3 force_on_base_n{Vec3::Zero()};
  Vec3 force_on_tool_n{Vec3::Zero()};
  CableStatus status{CableStatus::kOk};
  std::vector<Vec3> nodes_m;  ///< N+1 nodes, base first, after the step (what the 3-D recorder writes for k)
};

/// What a 3-D vehicle's law commanded at step k and the bounds that acted over the period (the tool's, or the
/// dynamic base's hover law; msg::ToolTelemetry3, msg::BaseTelemetry3).
struct Actuation3 {
  double thrust_n{0.0};
  Vec3 torque_nm{Vec3::Zero()};  ///< body frame
  bool tilt_clamped{false};      ///< the tilt of the desired force reached the bound
  ActuatorSaturation saturation{};
};

/// What the tool's controller computed at step k (msg::ToolTelemetry3).
struct ToolTelemetry3 {
  std::int64_t step{0};
  double t_s{0.0};
  Vec3 p_desired_m{Vec3::Zero()};  ///< q1^d(t_k)
  double yaw_reference_rad{0.0};
  Actuation3 actuation{};
  Vec3 sigma_true_mps2{Vec3::Zero()};  ///< believed minus true acceleration (the residual EHGO estimates)
  Vec3 sigma_hat_mps2{Vec3::Zero()};   ///< estimate used by the law (0 for SF)
  Vec3 catenary_tension_n{Vec3::Zero()};  ///< T^c the controller cancelled
  CatenaryStatus catenary_status{CatenaryStatus::kOk};
};

/// What the dynamic base's hover law computed at step k (all zero for the kinematic base; msg::BaseTelemetry3).
struct BaseTelemetry3 {
  std::int64_t step{0};
  double t_s{0.0};
  Actuation3 actuation{};
};

}  // namespace tandem::core
