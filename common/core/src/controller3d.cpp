/// @file controller3d.cpp
/// The paper's tracking controllers in 3-D: the translational law per axis (shared with the planar one),
/// the commanded attitude from the force direction and the yaw, and the attitude loop on SO(3).
#include "tandem/core/controller3d.hpp"

#include <cmath>
#include <string>

#include "feedback_force.hpp"
#include "tandem/core/inertia.hpp"
#include "validate_util.hpp"

// make_controller3d switches on every ControllerKind without a default: a kind listed in controller_kind.hpp
// without its 3-D controller is a compile error here.
#pragma GCC diagnostic error "-Wswitch"

namespace tandem::core {

void validate(const Controller3dParams& p, const char* prefix) {
  detail::require_positive(prefix, "mass_kg", p.mass_kg);
  require_inertia(detail::join(prefix, "inertia_kgm2"), p.inertia_kgm2);
  detail::require_positive(prefix, "g_mps2", p.g_mps2);
  detail::require_positive(prefix, "period_s", p.period_s);
  if (!(p.max_tilt_rad > 0.0 && p.max_tilt_rad < M_PI / 2.0))
    detail::fail(detail::join(prefix, "max_tilt_rad"), p.max_tilt_rad, "must be in (0, pi/2)");
  validate(p.gains, detail::join(prefix, "gains").c_str());
  validate(p.ehgo, detail::join(prefix, "ehgo").c_str());
}

AttitudeGains attitude_gains(const Controller3dParams& p) {
  AttitudeGains g;
  g.k_r_nm = p.gains.k3 * p.inertia_kgm2;
  g.k_omega_nms = p.gains.k4 * p.inertia_kgm2;
  return g;
}

Vec3 commanded_force(const Controller3dParams& p, const ControlInput3& in, const Vec3& e2, const Vec3& sigma) {
  const Vec3 e1 = in.desired.p_m - in.p_m;
  return detail::feedback_linearising_force(p.mass_kg, p.g_mps2, p.gains, in.desired.a_mps2, e1, e2,
                                            in.catenary_tension_n, sigma);
}

double tilt_from_vertical(const Vec3& force) {
  return std::atan2(std::sqrt(force.x() * force.x() + force.y() * force.y()), force.z());
}

ThrustAxis thrust_axis(const Vec3& force, double max_tilt_rad) {
  ThrustAxis t;
  const double n = force.norm();
  if (!(n > 0.0) || !std::isfinite(n)) return t;
  if (tilt_from_vertical(force) < max_tilt_rad) {
    t.b3 = force / n;
    return t;
  }
  // At the bound, in the vertical plane of F (its azimuth kept).
  t.clamped = true;
  const double h = std::sqrt(force.x() * force.x() + force.y() * force.y());
  const double s = std::sin(max_tilt_rad), c = std::cos(max_tilt_rad);
  t.b3 = h > 0.0 ? Vec3(s * (force.x() / h), s * (force.y() / h), c) : Vec3(s, 0.0, c);
  return t;
}

Mat3 commanded_attitude(const Vec3& force, double yaw_rad, double max_tilt_rad, bool* clamped) {
  const ThrustAxis t = thrust_axis(force, max_tilt_rad);
  if (clamped) *clamped = t.clamped;
  return desired_attitude(t.b3, yaw_rad);
}

// ---------------------------------------------------------------------------------------------------------
// State feedback: (3a) per axis with sigma = 0, Lee's attitude law with backward-difference rates of R_d.

StateFeedbackController3d::StateFeedbackController3d(const Controller3dParams& p)
    : p_(p), gains_(attitude_gains(p)), diff_(p.period_s) {}

void StateFeedbackController3d::reset(const ControlInput3& in) {
  const Vec3 f = commanded_force(p_, in, in.desired.v_mps - in.v_mps, Vec3::Zero());
  diff_.reset(commanded_attitude(f, in.yaw_rad, p_.max_tilt_rad));
}

ControlOutput3 StateFeedbackController3d::update(const ControlInput3& in) {
  ControlOutput3 out;
  out.velocity_error_hat_mps = in.desired.v_mps - in.v_mps;
  out.force_n = commanded_force(p_, in, out.velocity_error_hat_mps, Vec3::Zero());
  out.thrust_n = out.force_n.norm();
  out.reference = diff_.update(commanded_attitude(out.force_n, in.yaw_rad, p_.max_tilt_rad, &out.tilt_clamped));
  const AttitudeErrors e = attitude_errors(in.r_wb, in.omega_radps, out.reference);
  out.attitude_error = e.e_r;
  out.rate_error_hat_radps = e.e_omega;
  out.omega_hat_radps = in.omega_radps;
  out.torque_nm = geometric_attitude_torque(p_.inertia_kgm2, gains_, in.r_wb, in.omega_radps, out.reference);
  return out;
}

// ---------------------------------------------------------------------------------------------------------
// EHGO: (10a) per axis with the estimated e2, sigma; (10b) per body axis with z1 = -e_R measured.

EhgoController3d::EhgoController3d(const Controller3dParams& p)
    : p_(p), diff_(p.period_s), q_(p.ehgo, p.period_s), r_(p.ehgo, p.period_s) {}

void EhgoController3d::reset(const ControlInput3& in) {
  q_.reset(in.desired.p_m - in.p_m);
  const Vec3 f = commanded_force(p_, in, Vec3::Zero(), Vec3::Zero());
  AttitudeReference ref;
  ref.r_d = commanded_attitude(f, in.yaw_rad, p_.max_tilt_rad);
  diff_.reset(ref.r_d);
  r_.reset(-attitude_errors(in.r_wb, Vec3::Zero(), ref).e_r);
}

ControlOutput3 EhgoController3d::update(const ControlInput3& in) {
  const EhgoParams& e = p_.ehgo;
  ControlOutput3 out;
  // 1. R_d from the current (saturated) estimates.
  out.velocity_error_hat_mps = q_.clamped(1, e.max_velocity_error_mps);
  out.sigma_hat_mps2 = q_.clamped(2, e.max_sigma_mps2);
  out.force_n = commanded_force(p_, in, out.velocity_error_hat_mps, out.sigma_hat_mps2);
  out.thrust_n = out.force_n.norm();
  out.reference = diff_.update(commanded_attitude(out.force_n, in.yaw_rad, p_.max_tilt_rad, &out.tilt_clamped));
  // 2. M with the measured z1 = -e_R and the estimated z2, sigma_R: (10b) per body axis.
  out.attitude_error = attitude_errors(in.r_wb, Vec3::Zero(), out.reference).e_r;
  const Vec3 z1 = -out.attitude_error;
  const Vec3 z2 = r_.clamped(1, e.max_beta_rate_error_radps);
  out.sigma_rot_hat_radps2 = r_.clamped(2, e.max_sigma_beta_radps2);
  out.rate_error_hat_radps = -z2;
  out.omega_hat_radps = in.r_wb.transpose() * out.reference.r_d * out.reference.omega_d_radps - z2;
  out.torque_nm =
      p_.inertia_kgm2.cwiseProduct(p_.gains.k3 * z1 + p_.gains.k4 * z2 + out.sigma_rot_hat_radps2);
  // 3. Propagate with the same inputs, held over the period: g of (8a) with the measured attitude.
  const Vec3 e1 = in.desired.p_m - in.p_m;
  Vec3 acc = out.thrust_n * in.r_wb.col(2) - in.catenary_tension_n;
  acc.z() -= p_.mass_kg * p_.g_mps2;
  q_.propagate(e1, in.desired.a_mps2 - acc / p_.mass_kg);
  r_.propagate(z1, -out.torque_nm.cwiseQuotient(p_.inertia_kgm2));
  return out;
}

std::unique_ptr<Controller3d> make_controller3d(ControllerKind kind, const Controller3dParams& p) {
  switch (kind) {
    case ControllerKind::kStateFeedback: return std::make_unique<StateFeedbackController3d>(p);
    case ControllerKind::kEhgo: return std::make_unique<EhgoController3d>(p);
  }
  throw std::invalid_argument("controller kind " + std::to_string(static_cast<int>(kind)) + ": not one of " +
                              controller_names());
}

}  // namespace tandem::core
