#pragma once
/// @file rigid_body.hpp
/// A multirotor as a rigid body in 3-D (z up), the spatial form of eq. (2):
///   p' = v,   M v' = f R e3 + F - M g e3,   R' = R hat(Omega),   J Omega' = tau - Omega x J Omega,
/// with R = R_WB (body to world), Omega the body rates, f the collective thrust along the body's b3 = R e3,
/// tau the body torques, F the external force on the body in the world frame (cable + disturbance) and
/// J = diag(inertia) in principal body axes.
///
/// The actuators are bounded: 0 <= f <= max_thrust_n and |tau_i| <= max_torque_nm per body axis; a clamped
/// command is reported, never silent. Integration: classical RK4 on (p, v, R, Omega) with R as nine
/// numbers, then one Newton-Schulz step R <- R (3I - R^T R)/2 that returns R to SO(3) (RK4 leaves it
/// O(h^5) off per step; the step removes that to second order and keeps structural zeros).
#include <utility>

#include "tandem/core/attitude.hpp"
#include "tandem/core/types.hpp"

namespace tandem::core {

struct RigidBodyParams {
  double mass_kg{1.5};
  Vec3 inertia_kgm2{0.03, 0.03, 0.05};  ///< principal moments J_xx, J_yy, J_zz
  double g_mps2{9.81};
  double max_thrust_n{60.0};
  double max_torque_nm{2.0};  ///< per body axis
};

/// Throws std::invalid_argument naming "<prefix>.<field> = <value>: ...".
void validate(const RigidBodyParams& p, const char* prefix);

struct RigidBodyState {
  Vec3 p_m{Vec3::Zero()};
  Vec3 v_mps{Vec3::Zero()};
  Mat3 r_wb{Mat3::Identity()};
  Vec3 omega_radps{Vec3::Zero()};  ///< body frame
};

/// Actuator commands and external force, held constant over one step.
struct RigidBodyInput {
  double thrust_n{0.0};
  Vec3 torque_nm{Vec3::Zero()};             ///< body frame
  Vec3 external_force_n{Vec3::Zero()};      ///< world frame, on the body
};

/// Which bounds clamped the last command.
struct ActuatorSaturation {
  bool thrust{false};
  bool torque{false};
  bool any() const { return thrust || torque; }
};

/// The command within the actuator bounds, and which bounds it hit.
RigidBodyInput saturate(const RigidBodyParams& p, const RigidBodyInput& u, ActuatorSaturation* sat);

/// Right-hand side (p', v', R', Omega') for the given (already bounded) input, packed as a state.
RigidBodyState rigid_body_derivative(const RigidBodyParams& p, const RigidBodyState& s, const RigidBodyInput& u);

/// One RK4 step of dt_s with the input u_of(state, tau) evaluated at every stage, tau the stage's time
/// from the start of the step (0, dt/2, dt/2, dt): a closed-loop, possibly time-varying vector field,
/// bounded by saturate() at each stage. Then the Newton-Schulz step on R. Returns the new state and the
/// saturation seen by any stage.
template <class InputOfState>
std::pair<RigidBodyState, ActuatorSaturation> rk4_rigid_body(const RigidBodyParams& p, const RigidBodyState& s,
                                                             InputOfState&& u_of, double dt_s);

/// One RK4 step of dt_s with the input held (the plant of a sampled controller).
std::pair<RigidBodyState, ActuatorSaturation> step_rigid_body(const RigidBodyParams& p, const RigidBodyState& s,
                                                              const RigidBodyInput& u, double dt_s);

/// Kinetic energy of the rotation 1/2 Omega^T J Omega [J] and the angular momentum R J Omega in the world
/// frame [kg m^2/s] (both constant in torque-free motion).
double rotational_energy_j(const RigidBodyParams& p, const RigidBodyState& s);
Vec3 angular_momentum_world(const RigidBodyParams& p, const RigidBodyState& s);

// ---------------------------------------------------------------------------------------------------------

namespace rigid_body_detail {
RigidBodyState axpy(const RigidBodyState& s, double h, const RigidBodyState& d);
RigidBodyState rk4_combine(const RigidBodyState& s, double dt_s, const RigidBodyState& k1, const RigidBodyState& k2,
                           const RigidBodyState& k3, const RigidBodyState& k4);
}  // namespace rigid_body_detail

template <class InputOfState>
std::pair<RigidBodyState, ActuatorSaturation> rk4_rigid_body(const RigidBodyParams& p, const RigidBodyState& s,
                                                             InputOfState&& u_of, double dt_s) {
  using rigid_body_detail::axpy;
  ActuatorSaturation sat, stage;
  const auto f = [&](const RigidBodyState& x, double tau) {
    const RigidBodyInput u = saturate(p, u_of(x, tau), &stage);
    sat.thrust = sat.thrust || stage.thrust;
    sat.torque = sat.torque || stage.torque;
    return rigid_body_derivative(p, x, u);
  };
  const RigidBodyState k1 = f(s, 0.0);
  const RigidBodyState k2 = f(axpy(s, 0.5 * dt_s, k1), 0.5 * dt_s);
  const RigidBodyState k3 = f(axpy(s, 0.5 * dt_s, k2), 0.5 * dt_s);
  const RigidBodyState k4 = f(axpy(s, dt_s, k3), dt_s);
  return {rigid_body_detail::rk4_combine(s, dt_s, k1, k2, k3, k4), sat};
}

}  // namespace tandem::core
