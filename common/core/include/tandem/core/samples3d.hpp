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

/// The 3-D cable's sample (msg::CableState3): its forces at step k and its nodes after the step.
using CableSample3 = CableSampleT<Vec3>;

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
  Vec3 velocity_error_hat_mps{Vec3::Zero()};  ///< e2 used by the law (true for SF, estimate for EHGO)
  Vec3 catenary_tension_n{Vec3::Zero()};  ///< T^c the controller cancelled
  CatenaryStatus catenary_status{CatenaryStatus::kOk};
  /// Real time only: the cable stream was stale, so the plant held the quasi-static catenary force at the tool
  /// (counted in summary.json's tool_on_catenary_estimate_steps; not a column of tool.csv).
  bool cable_estimated{false};
};

/// What the dynamic base's hover law computed at step k (all zero for the kinematic base; msg::BaseTelemetry3).
struct BaseTelemetry3 {
  std::int64_t step{0};
  double t_s{0.0};
  Actuation3 actuation{};
};

/// Everything about step k of a 3-D run, made of what the participants exchange at that step (the msg::*3
/// topics carry exactly these samples, bit for bit): what the 3-D runner hands its sink and the recorder writes.
/// tandem-sim and the ground station build it with record_of() from the same samples, so their run folders are
/// the same bytes.
struct StepRecord3 {
  std::int64_t step{0};
  double t_s{0.0};
  VehicleSample3 tool{};             ///< at t_s, before the step's control acts
  VehicleSample3 base{};             ///< at t_s
  ToolTelemetry3 telemetry{};        ///< what the tool's controller computed at t_s and the bounds that acted
  BaseTelemetry3 base_telemetry{};   ///< dynamic base: its hover law at t_s (all zero for the kinematic base)
  CableSample3 cable{};              ///< the forces held over [t_s, t_s + period) and the nodes after the step
};

/// The record of step k from its samples (all of step k; the cable's nodes move in when it is passed as an
/// rvalue). A kinematic base's telemetry (dynamic_base false) is recorded as zero whatever it holds. The step and
/// time are the tool's.
StepRecord3 record_of(const VehicleSample3& tool, const VehicleSample3& base, CableSample3 cable,
                      const ToolTelemetry3& telemetry, const BaseTelemetry3& base_telemetry, bool dynamic_base);

}  // namespace tandem::core
