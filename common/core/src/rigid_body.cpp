/// @file rigid_body.cpp
/// The 3-D rigid-body multirotor: bounds, right-hand side, RK4 with the return to SO(3).
#include "tandem/core/rigid_body.hpp"

#include <algorithm>
#include <cmath>

#include "state_arithmetic.hpp"
#include "tandem/core/inertia.hpp"
#include "validate_util.hpp"

namespace tandem::core {

void validate(const RigidBodyParams& p, const char* prefix) {
  detail::require_positive(prefix, "mass_kg", p.mass_kg);
  require_inertia(detail::join(prefix, "inertia_kgm2"), p.inertia_kgm2);  // > 0, finite, the triangle inequality
  detail::require_positive(prefix, "g_mps2", p.g_mps2);
  detail::require_positive(prefix, "max_thrust_n", p.max_thrust_n);
  detail::require_positive(prefix, "max_torque_nm", p.max_torque_nm);
}

RigidBodyInput saturate(const RigidBodyParams& p, const RigidBodyInput& u, ActuatorSaturation* sat) {
  RigidBodyInput out = u;
  ActuatorSaturation s;
  // Rotors push only: a negative (or NaN) thrust is clamped to 0, as is one above the maximum.
  if (!(u.thrust_n >= 0.0)) {
    out.thrust_n = 0.0;
    s.thrust = true;
  } else if (u.thrust_n > p.max_thrust_n) {
    out.thrust_n = p.max_thrust_n;
    s.thrust = true;
  }
  for (int i = 0; i < 3; ++i) {
    const double m = u.torque_nm[i];
    if (!(std::abs(m) <= p.max_torque_nm)) {
      out.torque_nm[i] = std::isnan(m) ? 0.0 : std::copysign(p.max_torque_nm, m);
      s.torque = true;
    }
  }
  if (sat) *sat = s;
  return out;
}

RigidBodyState rigid_body_derivative(const RigidBodyParams& p, const RigidBodyState& s, const RigidBodyInput& u) {
  RigidBodyState d;
  d.p_m = s.v_mps;
  d.v_mps = (u.thrust_n * s.r_wb.col(2) + u.external_force_n) / p.mass_kg;
  d.v_mps.z() -= p.g_mps2;
  d.r_wb = s.r_wb * hat(s.omega_radps);
  const Vec3 jw = p.inertia_kgm2.cwiseProduct(s.omega_radps);
  d.omega_radps = (u.torque_nm - s.omega_radps.cross(jw)).cwiseQuotient(p.inertia_kgm2);
  return d;
}

namespace rigid_body_detail {

RigidBodyState axpy(const RigidBodyState& s, double h, const RigidBodyState& d) {
  return detail::axpy_members<&RigidBodyState::p_m, &RigidBodyState::v_mps, &RigidBodyState::r_wb,
                              &RigidBodyState::omega_radps>(s, h, d);
}

RigidBodyState rk4_combine(const RigidBodyState& s, double dt_s, const RigidBodyState& k1, const RigidBodyState& k2,
                           const RigidBodyState& k3, const RigidBodyState& k4) {
  const double w = dt_s / 6.0;
  RigidBodyState r;
  r.p_m = s.p_m + w * (k1.p_m + 2.0 * k2.p_m + 2.0 * k3.p_m + k4.p_m);
  r.v_mps = s.v_mps + w * (k1.v_mps + 2.0 * k2.v_mps + 2.0 * k3.v_mps + k4.v_mps);
  r.r_wb = orthonormalize_step(s.r_wb + w * (k1.r_wb + 2.0 * k2.r_wb + 2.0 * k3.r_wb + k4.r_wb));
  r.omega_radps = s.omega_radps + w * (k1.omega_radps + 2.0 * k2.omega_radps + 2.0 * k3.omega_radps + k4.omega_radps);
  return r;
}

}  // namespace rigid_body_detail

std::pair<RigidBodyState, ActuatorSaturation> step_rigid_body(const RigidBodyParams& p, const RigidBodyState& s,
                                                              const RigidBodyInput& u, double dt_s) {
  return rk4_rigid_body(p, s, [&u](const RigidBodyState&, double) { return u; }, dt_s);
}

double rotational_energy_j(const RigidBodyParams& p, const RigidBodyState& s) {
  return 0.5 * s.omega_radps.dot(p.inertia_kgm2.cwiseProduct(s.omega_radps));
}

Vec3 angular_momentum_world(const RigidBodyParams& p, const RigidBodyState& s) {
  return s.r_wb * p.inertia_kgm2.cwiseProduct(s.omega_radps);
}

}  // namespace tandem::core
