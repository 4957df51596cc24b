// SO(3) helpers and the geometric attitude controller, validated against the published case of Lee, Leok
// and McClamroch (CDC 2010, Section V, the flip from R0 about 178 deg away) and against the Lyapunov
// identity of their proof: with an exact model and a constant R_d, V = 1/2 e_W^T J e_W + k_R Psi has
// V' = -k_W |e_W|^2 <= 0.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/LU>
#include <cstdio>

#include "tandem/core/attitude.hpp"
#include "tandem/core/rigid_body.hpp"

namespace tandem::core {
namespace {

TEST(Attitude3d, HatVeeExpLogAreConsistent) {
  const Vec3 a(0.3, -1.2, 2.0), b(-0.7, 0.4, 1.1);
  EXPECT_LT((hat(a) * b - a.cross(b)).norm(), 1e-15);
  EXPECT_EQ(vee(hat(a)), a);
  for (const Vec3& phi : {Vec3(1e-9, -2e-9, 3e-10), Vec3(0.2, -0.1, 0.05), Vec3(1.0, 2.0, -0.5),
                          Vec3(0.0, 3.0, 0.0), Vec3(-1.7, 2.4, 0.3), Vec3(0.0, 0.0, M_PI - 1e-7)}) {
    const Mat3 r = so3_exp(phi);
    EXPECT_LT((r.transpose() * r - Mat3::Identity()).norm(), 1e-15);
    EXPECT_NEAR(r.determinant(), 1.0, 1e-15);
    EXPECT_LT((so3_log(r) - phi).norm(), 1e-9 * std::max(1.0, phi.norm())) << phi.transpose();
    EXPECT_LT((so3_exp(so3_log(r)) - r).norm(), 1e-14);
  }
  // The rotation vector of R is the axis times the angle: R about (1,1,1)/sqrt3 by 2 rad.
  const Vec3 axis = Vec3(1.0, 1.0, 1.0).normalized();
  const Mat3 k = hat(axis);
  const Mat3 r = Mat3::Identity() + std::sin(2.0) * k + (1.0 - std::cos(2.0)) * k * k;
  EXPECT_LT((so3_log(r) - 2.0 * axis).norm(), 1e-14);
}

TEST(Attitude3d, DesiredAttitudeHasTheThrustAxisAndTheYaw) {
  // Level thrust: R_d is the yaw rotation.
  EXPECT_LT((desired_attitude(Vec3::UnitZ(), 0.8) - rotation_z(0.8)).norm(), 1e-15);
  const Vec3 b3 = Vec3(0.3, -0.4, 1.0).normalized();
  const Mat3 rd = desired_attitude(b3, 0.5);
  EXPECT_LT((rd.transpose() * rd - Mat3::Identity()).norm(), 1e-15);
  EXPECT_NEAR(rd.determinant(), 1.0, 1e-15);
  EXPECT_EQ(rd.col(2), b3);
  // b2d is normal to the yaw direction b1c: b1d lies in the plane of b1c and b3.
  EXPECT_NEAR(rd.col(1).dot(Vec3(std::cos(0.5), std::sin(0.5), 0.0)), 0.0, 1e-15);
  EXPECT_GT(rd.col(0).dot(Vec3(std::cos(0.5), std::sin(0.5), 0.0)), 0.0);
}

// The published initial attitude (Lee et al. 2010, Section V-B), printed to four digits.
Mat3 published_r0() {
  Mat3 r;
  r << 1.0, 0.0, 0.0, 0.0, -0.9995, -0.0314, 0.0, 0.0314, -0.9995;
  return r;
}

TEST(Attitude3d, PublishedInitialAttitudeProjectsOntoSo3WithPsi19995) {
  const Mat3 printed = published_r0();
  EXPECT_GT((printed.transpose() * printed - Mat3::Identity()).norm(), 1e-6);  // it is not orthonormal as printed
  const Mat3 r0 = project_to_so3(printed);
  EXPECT_LT((r0.transpose() * r0 - Mat3::Identity()).norm(), 1e-15);
  EXPECT_NEAR(r0.determinant(), 1.0, 1e-15);
  EXPECT_LT((r0 - printed).norm(), 1e-4);
  const double psi0 = attitude_error_psi(Mat3::Identity(), r0);
  EXPECT_NEAR(psi0, 1.9995, 5e-5);
  EXPECT_NEAR(psi0, 0.5 * (3.0 - r0.trace()), 1e-15);  // the two forms of Psi agree
  EXPECT_NEAR(so3_log(r0).norm() * 180.0 / M_PI, 178.2, 0.05);
}

TEST(Attitude3d, PublishedFlipLyapunovFunctionNeverIncreasesAndPsiConverges) {
  // Lee et al. 2010: J = diag(0.0820, 0.0845, 0.1377) kg m^2, m = 4.34 kg, k_R = 8.81, k_W = 2.54; hovering
  // at the origin with b1d = e1: R_d = I, Omega_d = 0 for the attitude loop. Exact model: the law is
  // evaluated at every RK4 stage, no saturation.
  RigidBodyParams p;
  p.mass_kg = 4.34;
  p.inertia_kgm2 = Vec3(0.0820, 0.0845, 0.1377);
  p.max_torque_nm = 1e9;
  p.max_thrust_n = 1e9;
  AttitudeGains g;  // 8.81, 2.54
  const AttitudeReference ref;  // R_d = I
  const auto law = [&](const RigidBodyState& s, double) {
    RigidBodyInput u;
    u.thrust_n = p.mass_kg * p.g_mps2;
    u.torque_nm = geometric_attitude_torque(p.inertia_kgm2, g, s.r_wb, s.omega_radps, ref);
    return u;
  };
  const auto lyapunov = [&](const RigidBodyState& s) {
    const Vec3 e_w = attitude_errors(s.r_wb, s.omega_radps, ref).e_omega;
    return 0.5 * e_w.dot(p.inertia_kgm2.cwiseProduct(e_w)) + g.k_r_nm.x() * attitude_error_psi(ref.r_d, s.r_wb);
  };
  RigidBodyState s;
  s.r_wb = project_to_so3(published_r0());
  const double dt = 0.001;
  double v = lyapunov(s), worst_increase = 0.0, t_below_1 = -1.0, t_below_001 = -1.0;
  double dissipation_mismatch = 0.0, dissipation_total = 0.0;
  for (int k = 1; k <= 5000; ++k) {
    const double ew0 = attitude_errors(s.r_wb, s.omega_radps, ref).e_omega.squaredNorm();
    s = rk4_rigid_body(p, s, law, dt).first;
    const double ew1 = attitude_errors(s.r_wb, s.omega_radps, ref).e_omega.squaredNorm();
    const double vn = lyapunov(s);
    worst_increase = std::max(worst_increase, vn - v);
    // V' = -k_W |e_W|^2: the decrease over a step is the trapezoid of k_W |e_W|^2 (to O(dt^3)).
    const double expected = -g.k_omega_nms.x() * 0.5 * (ew0 + ew1) * dt;
    dissipation_mismatch += std::abs((vn - v) - expected);
    dissipation_total += std::abs(expected);
    v = vn;
    const double psi = attitude_error_psi(ref.r_d, s.r_wb);
    if (t_below_1 < 0.0 && psi < 1.0) t_below_1 = k * dt;
    if (t_below_001 < 0.0 && psi < 0.01) t_below_001 = k * dt;
  }
  std::printf("published flip: Psi(0) = %.4f, Psi < 1 at t = %.3f s, Psi < 0.01 at t = %.3f s, Psi(5 s) = %.2e; "
              "largest V increase in a step %.2e; dissipation identity mismatch %.2e of the total\n",
              attitude_error_psi(Mat3::Identity(), project_to_so3(published_r0())), t_below_1, t_below_001,
              attitude_error_psi(ref.r_d, s.r_wb), worst_increase, dissipation_mismatch / dissipation_total);
  EXPECT_LE(worst_increase, 1e-15);  // V never increases (to rounding of V ~ 1e-15 once Psi is tiny)
  EXPECT_LT(dissipation_mismatch, 1e-5 * dissipation_total);  // the trapezoid's O(dt^2): measured 1.5e-6
  // An independent computation of the same case (docs: 3-D notes) gave about 1.3 s and 2.0 s.
  EXPECT_NEAR(t_below_1, 1.3, 0.1);
  EXPECT_NEAR(t_below_001, 2.0, 0.1);
  EXPECT_LT(attitude_error_psi(ref.r_d, s.r_wb), 1e-6);
}

TEST(Attitude3d, TracksAMovingReferenceWithItsExactRates) {
  // R_d(t) = Rz(0.5 t) Rx(0.3 sin t): exact Omega_d, Omega_d' from the closed form; the errors decay.
  RigidBodyParams p;
  p.max_torque_nm = 1e9;
  AttitudeGains g;
  g.k_r_nm = 400.0 * p.inertia_kgm2;  // the paper's K3, K4 scaled by the inertia
  g.k_omega_nms = 40.0 * p.inertia_kgm2;
  const auto reference = [](double t) {
    AttitudeReference r;
    const double a = 0.3 * std::sin(t), ad = 0.3 * std::cos(t), add = -0.3 * std::sin(t);
    const Mat3 rx = so3_exp(Vec3(a, 0.0, 0.0));
    r.r_d = rotation_z(0.5 * t) * rx;
    // R_d^T R_d' = Rx^T hat(0.5 e3) Rx + hat(ad e1): Omega_d = Rx^T (0.5 e3) + ad e1.
    r.omega_d_radps = rx.transpose() * Vec3(0.0, 0.0, 0.5) + Vec3(ad, 0.0, 0.0);
    r.omega_dot_d_radps2 = -hat(Vec3(ad, 0.0, 0.0)) * (rx.transpose() * Vec3(0.0, 0.0, 0.5)) + Vec3(add, 0.0, 0.0);
    return r;
  };
  RigidBodyState s;
  s.r_wb = so3_exp(Vec3(0.4, -0.3, 0.2));
  double t = 0.0;
  const double dt = 0.001;
  for (int k = 0; k < 3000; ++k) {
    const auto law = [&](const RigidBodyState& x, double tau) {
      RigidBodyInput u;
      u.torque_nm = geometric_attitude_torque(p.inertia_kgm2, g, x.r_wb, x.omega_radps, reference(t + tau));
      return u;
    };
    s = rk4_rigid_body(p, s, law, dt).first;  // the law at every stage's state and time
    t += dt;
  }
  const AttitudeErrors e = attitude_errors(s.r_wb, s.omega_radps, reference(t));
  std::printf("moving reference after 3 s: |e_R| = %.2e, |e_W| = %.2e\n", e.e_r.norm(), e.e_omega.norm());
  EXPECT_LT(e.e_r.norm(), 1e-8);  // (s + 20)^2 from |e_R| ~ 0.5: e^-60 times a polynomial
  EXPECT_LT(e.e_omega.norm(), 1e-7);
}

TEST(Attitude3d, BackwardDifferencesGiveTheRatesOfASampledReference) {
  // Constant body rate: R_d,k = exp(k T hat(w)); the differences return w exactly to rounding, and 0 for
  // the acceleration after the first sample.
  const Vec3 w(0.3, -0.8, 1.5);
  const double T = 0.001;
  AttitudeReferenceDifferentiator d(T);
  d.reset(Mat3::Identity());
  AttitudeReference r;
  for (int k = 1; k <= 100; ++k) r = d.update(so3_exp(k * T * w));
  EXPECT_LT((r.omega_d_radps - w).norm(), 1e-9);
  EXPECT_LT(r.omega_dot_d_radps2.norm(), 1e-5);
}

}  // namespace
}  // namespace tandem::core
