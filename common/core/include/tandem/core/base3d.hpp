#pragma once
/// @file base3d.hpp
/// The base UAV in 3-D (z up), the two kinds of the planar base:
/// - KinematicBase3d (the paper's): p(t) = hover + d(t), v = d'(t), level, the disturbance d a position
///   displacement per axis (x, y, z: off, sinusoid or step each); the cable's pull does not move it.
/// - DynamicBase3d: a rigid-body multirotor (rigid_body.hpp) with its own hover controller, the 3-D state
///   feedback law (controller3d.hpp) that cancels the catenary force of the cable on the base (computed
///   from the tool's position); the disturbance is an external force [N] per axis.
/// Both take the operator's disturbance commands per axis (replace) with the planar base's rules
/// (SwitchedDisturbances, disturbance.hpp): the kinematic base goes over in kDisturbanceBlendS with its position,
/// velocity and acceleration continuous; the dynamic base's force switches at once.
#include <memory>

#include "tandem/core/catenary.hpp"
#include "tandem/core/controller3d.hpp"
#include "tandem/core/disturbance.hpp"
#include "tandem/core/rigid_body.hpp"

namespace tandem::core {

class KinematicBase3d {
 public:
  KinematicBase3d(const Vec3& hover_position_m, const SpatialDisturbance& disturbance_m)
      : hover_m_(hover_position_m), disturbance_(disturbance_m) {}

  /// Position hover + d(t), velocity d'(t), R = I, no rotation.
  RigidBodyState state_at(double t_s) const;

  /// Replaces one axis's disturbance (0 = x, 1 = y, 2 = z) from max(now_s, d.start_s) on, blended over
  /// kDisturbanceBlendS (SwitchedAxis): the base never jumps. Precondition: axis in 0..2, d checked by the
  /// caller (check_command), now_s finite.
  void replace(int axis, const AxisDisturbance& d, double now_s) {
    disturbance_.replace(axis, d, now_s, kDisturbanceBlendS);
  }
  /// The newest disturbance accepted per axis.
  SpatialDisturbance disturbance() const { return disturbance_.latest(); }
  const Vec3& hover_position_m() const { return hover_m_; }

 private:
  Vec3 hover_m_;
  SwitchedDisturbances<3> disturbance_;
};

struct DynamicBase3dParams {
  RigidBodyParams body{4.0, Vec3(0.15, 0.15, 0.25), 9.81, 150.0, 10.0};
  TrackingGains gains{4.0, 4.0, 400.0, 40.0};  ///< hover law: K1, K2; attitude k_R = K3 J, k_Omega = K4 J
  double period_s{0.001};
  double max_tilt_rad{1.37};
  Vec3 hover_position_m{Vec3::Zero()};
  double hover_yaw_rad{0.0};  ///< the hover law's yaw reference: b1c = (cos, sin, 0)
  CatenaryParams catenary{};
  SpatialDisturbance disturbance_n{};  ///< external force per axis [N]
};

/// Throws std::invalid_argument naming "<prefix>.<field> = <value>: ...", the body's fields directly under the
/// prefix as the scenario writes them ("scenario.base.inertia_kgm2[2]").
void validate(const DynamicBase3dParams& p, const char* prefix);

class DynamicBase3d {
 public:
  /// Starts at the hover point at rest, in trim: attitude R_d of the force that cancels the catenary's pull
  /// for the tool at tool_position_m (the hover law's own commanded attitude, so that it starts without a
  /// transient). Throws std::invalid_argument on bad parameters.
  DynamicBase3d(const DynamicBase3dParams& p, const Vec3& tool_position_m);

  const RigidBodyState& state() const { return state_; }

  /// One period from t_s: the hover law from the current state and the catenary for the tool at
  /// tool_position_m (the last valid catenary force is held while it is taut), then the plant with the
  /// cable's force on the base and the disturbance force at t_s held. Returns the actuator saturation.
  ActuatorSaturation advance(double t_s, const Vec3& cable_force_on_base_n, const Vec3& tool_position_m);

  /// What the hover law computed in the last advance().
  const ControlOutput3& last_control() const { return last_; }

  /// Replaces one axis's disturbance force from max(now_s, d.start_s) on, at once (a force changes the base's
  /// acceleration only). Precondition: axis in 0..2, d checked by the caller (check_command), now_s finite.
  void replace(int axis, const AxisDisturbance& d, double now_s) { disturbance_n_.replace(axis, d, now_s, 0.0); }
  /// The newest disturbance force accepted per axis.
  SpatialDisturbance disturbance() const { return disturbance_n_.latest(); }

 private:
  ControlInput3 control_input(double t_s, const Vec3& tool_position_m);

  DynamicBase3dParams p_;
  SwitchedDisturbances<3> disturbance_n_;  // p_.disturbance_n until a command replaces an axis
  StateFeedbackController3d hover_;
  RigidBodyState state_{};
  Vec3 last_tension_n_{Vec3::Zero()};
  ControlOutput3 last_{};
};

/// The hover law's parameters for a dynamic base.
Controller3dParams hover_controller_params(const DynamicBase3dParams& p);

}  // namespace tandem::core
