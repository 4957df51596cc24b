/// @file attitude.cpp
/// SO(3) helpers and Lee's geometric attitude law. Written so that structural zeros survive: for a
/// rotation about the y axis every product below involves the zero entries only through exact zeros, so a
/// motion in the x-z plane stays in it to the last bit.
#include "tandem/core/attitude.hpp"

#include <cmath>

#include "validate_util.hpp"

namespace tandem::core {

Mat3 hat(const Vec3& a) {
  Mat3 m;
  m << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return m;
}

Vec3 vee(const Mat3& m) { return Vec3(m(2, 1), m(0, 2), m(1, 0)); }

Mat3 so3_exp(const Vec3& phi) {
  const double t2 = phi.squaredNorm();
  double a, b;  // sin(t)/t, (1 - cos t)/t^2
  if (t2 < 1e-8) {
    a = 1.0 - t2 / 6.0 * (1.0 - t2 / 20.0);
    b = 0.5 - t2 / 24.0 * (1.0 - t2 / 30.0);
  } else {
    const double t = std::sqrt(t2);
    a = std::sin(t) / t;
    b = (1.0 - std::cos(t)) / t2;
  }
  const Mat3 k = hat(phi);
  return Mat3::Identity() + a * k + b * (k * k);
}

Vec3 so3_log(const Mat3& r) {
  const Vec3 v = 0.5 * vee(r - r.transpose());  // sin(theta) * axis
  const double c = 0.5 * (r.trace() - 1.0);     // cos(theta)
  const double s = v.norm();
  const double theta = std::atan2(s, c);
  if (c > -0.9) {
    // theta < ~154 deg: the skew part carries the axis with full accuracy. theta / sin(theta) near 0
    // by its series.
    const double k = s > 1e-6 ? theta / s : 1.0 + s * s / 6.0;
    return k * v;
  }
  // Near pi the skew part vanishes; the symmetric part (R + R^T)/2 - c I = (1 - c) a a^T gives the axis.
  Mat3 b = 0.5 * (r + r.transpose());
  b.diagonal().array() -= c;
  int i = 0;
  b.diagonal().maxCoeff(&i);
  Vec3 a = b.col(i) / std::sqrt(b(i, i) * (1.0 - c));
  if (a.dot(v) < 0.0) a = -a;
  return theta * a.normalized();
}

Mat3 orthonormalize_step(const Mat3& r) { return r * (3.0 * Mat3::Identity() - r.transpose() * r) * 0.5; }

Mat3 project_to_so3(const Mat3& r) {
  Mat3 q = r;
  for (int i = 0; i < 50; ++i) {
    const Mat3 next = orthonormalize_step(q);
    const double change = (next - q).norm();
    q = next;
    if (change <= 1e-15) break;  // quadratic convergence: rounding level after a few steps
  }
  return q;
}

Mat3 rotation_z(double yaw_rad) {
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  Mat3 m;
  m << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  return m;
}

double attitude_error_psi(const Mat3& r_d, const Mat3& r) {
  return 0.25 * (Mat3::Identity() - r_d.transpose() * r).squaredNorm();
}

Mat3 desired_attitude(const Vec3& b3, double yaw_rad) {
  const Vec3 b1c(std::cos(yaw_rad), std::sin(yaw_rad), 0.0);
  const Vec3 b2 = b3.cross(b1c).normalized();
  Mat3 m;
  m.col(0) = b2.cross(b3);
  m.col(1) = b2;
  m.col(2) = b3;
  return m;
}

void validate(const AttitudeGains& g, const char* prefix) {
  detail::require_positive_components(prefix, "k_r_nm", g.k_r_nm.data(), 3);
  detail::require_positive_components(prefix, "k_omega_nms", g.k_omega_nms.data(), 3);
}

AttitudeErrors attitude_errors(const Mat3& r, const Vec3& omega_radps, const AttitudeReference& ref) {
  const Mat3 rt_rd = r.transpose() * ref.r_d;
  AttitudeErrors e;
  e.e_r = 0.5 * vee(rt_rd.transpose() - rt_rd);
  e.e_omega = omega_radps - rt_rd * ref.omega_d_radps;
  return e;
}

Vec3 geometric_attitude_torque(const Vec3& inertia_kgm2, const AttitudeGains& g, const Mat3& r,
                               const Vec3& omega_radps, const AttitudeReference& ref) {
  const Mat3 rt_rd = r.transpose() * ref.r_d;
  const Vec3 e_r = 0.5 * vee(rt_rd.transpose() - rt_rd);
  const Vec3 w_d = rt_rd * ref.omega_d_radps;  // the desired rates seen in the body frame
  const Vec3 e_w = omega_radps - w_d;
  const Vec3 jw = inertia_kgm2.cwiseProduct(omega_radps);
  const Vec3 ff = omega_radps.cross(w_d) - rt_rd * ref.omega_dot_d_radps2;
  return -g.k_r_nm.cwiseProduct(e_r) - g.k_omega_nms.cwiseProduct(e_w) + omega_radps.cross(jw) -
         inertia_kgm2.cwiseProduct(ff);
}

void AttitudeReferenceDifferentiator::reset(const Mat3& r_d) {
  r_prev_ = r_d;
  omega_prev_.setZero();
}

AttitudeReference AttitudeReferenceDifferentiator::update(const Mat3& r_d) {
  AttitudeReference ref;
  ref.r_d = r_d;
  ref.omega_d_radps = so3_log(r_prev_.transpose() * r_d) / period_s_;
  ref.omega_dot_d_radps2 = (ref.omega_d_radps - omega_prev_) / period_s_;
  r_prev_ = r_d;
  omega_prev_ = ref.omega_d_radps;
  return ref;
}

Eigen::Quaterniond quaternion_of(const Mat3& r_wb) {
  Eigen::Quaterniond q(r_wb);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  return q;
}

}  // namespace tandem::core
