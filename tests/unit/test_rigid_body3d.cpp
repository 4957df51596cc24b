// The 3-D rigid body against physics identities and closed forms: torque-free rotation conserves energy and
// angular momentum at RK4's fourth order and matches Euler's axisymmetric solution, hover is an equilibrium,
// gravity-only fall is the parabola, a constant principal-axis torque is the constant-acceleration rotation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <stdexcept>
#include <string>

#include "tandem/core/rigid_body.hpp"

namespace tandem::core {
namespace {

double orthonormality_error(const Mat3& r) { return (r.transpose() * r - Mat3::Identity()).norm(); }

struct FreeRotation {
  double energy_rel{0.0};    // max |E - E0| / E0 over the run
  double momentum_rel{0.0};  // max |L - L0| / |L0|
  double orthonormality{0.0};
};

FreeRotation free_rotation(const RigidBodyParams& p, const Vec3& omega0, double dt, double duration) {
  RigidBodyState s;
  s.r_wb = so3_exp(Vec3(0.3, -0.2, 0.5));
  s.omega_radps = omega0;
  const double e0 = rotational_energy_j(p, s);
  const Vec3 l0 = angular_momentum_world(p, s);
  FreeRotation out;
  const int n = static_cast<int>(std::lround(duration / dt));
  for (int k = 0; k < n; ++k) {
    s = step_rigid_body(p, s, RigidBodyInput{}, dt).first;
    out.energy_rel = std::max(out.energy_rel, std::abs(rotational_energy_j(p, s) - e0) / e0);
    out.momentum_rel = std::max(out.momentum_rel, (angular_momentum_world(p, s) - l0).norm() / l0.norm());
    out.orthonormality = std::max(out.orthonormality, orthonormality_error(s.r_wb));
  }
  return out;
}

TEST(RigidBody3d, FreeRotationConservesEnergyAndMomentumAtFourthOrder) {
  // Three distinct moments and a spin mostly about the intermediate axis: the tumbling (Dzhanibekov)
  // motion, where every component of Omega changes by order one.
  RigidBodyParams p;
  p.inertia_kgm2 = Vec3(0.03, 0.05, 0.07);
  const Vec3 omega0(0.4, 6.0, 0.3);
  const double dts[] = {0.008, 0.004, 0.002};
  FreeRotation r[3];
  for (int i = 0; i < 3; ++i) r[i] = free_rotation(p, omega0, dts[i], 5.0);
  const double oe1 = std::log2(r[0].energy_rel / r[1].energy_rel), oe2 = std::log2(r[1].energy_rel / r[2].energy_rel);
  const double ol1 = std::log2(r[0].momentum_rel / r[1].momentum_rel),
               ol2 = std::log2(r[1].momentum_rel / r[2].momentum_rel);
  std::printf("free rotation, 5 s: energy error %.2e %.2e %.2e (order %.2f, %.2f); momentum error %.2e %.2e %.2e "
              "(order %.2f, %.2f); |R^T R - I| <= %.1e\n",
              r[0].energy_rel, r[1].energy_rel, r[2].energy_rel, oe1, oe2, r[0].momentum_rel, r[1].momentum_rel,
              r[2].momentum_rel, ol1, ol2, r[2].orthonormality);
  EXPECT_LT(r[0].energy_rel, 1e-4);
  EXPECT_LT(r[0].momentum_rel, 1e-4);
  // RK4: fourth order in the step for both invariants.
  EXPECT_GT(oe1, 3.5);
  EXPECT_GT(oe2, 3.5);
  EXPECT_GT(ol1, 3.5);
  EXPECT_GT(ol2, 3.5);
  for (const FreeRotation& x : r) EXPECT_LT(x.orthonormality, 1e-13);
}

TEST(RigidBody3d, AxisymmetricFreeRotationMatchesEulersSolution) {
  // J = diag(a, a, c): Omega_3 is constant and, from a Omega_1' = (a - c) Omega_2 Omega_3,
  // a Omega_2' = (c - a) Omega_3 Omega_1, (Omega_1, Omega_2) turns at lambda = (c - a)/a Omega_3.
  RigidBodyParams p;
  p.inertia_kgm2 = Vec3(0.03, 0.03, 0.05);
  const Vec3 w0(1.0, -0.5, 4.0);
  const double lambda = (0.05 - 0.03) / 0.03 * w0.z();
  RigidBodyState s;
  s.omega_radps = w0;
  const double dt = 0.001;
  double worst = 0.0;
  for (int k = 1; k <= 3000; ++k) {
    s = step_rigid_body(p, s, RigidBodyInput{}, dt).first;
    const double t = k * dt, c = std::cos(lambda * t), sn = std::sin(lambda * t);
    const Vec3 exact(w0.x() * c - w0.y() * sn, w0.x() * sn + w0.y() * c, w0.z());
    worst = std::max(worst, (s.omega_radps - exact).norm());
  }
  EXPECT_LT(worst, 1e-10);
}

TEST(RigidBody3d, HoverIsAnEquilibriumLevelAndTilted) {
  RigidBodyParams p;
  // Level: thrust M g, no external force.
  RigidBodyState s;
  s.p_m = Vec3(1.0, 2.0, 3.0);
  RigidBodyInput u;
  u.thrust_n = p.mass_kg * p.g_mps2;
  for (int k = 0; k < 10000; ++k) s = step_rigid_body(p, s, u, 0.001).first;
  EXPECT_LT((s.p_m - Vec3(1.0, 2.0, 3.0)).norm(), 1e-12);
  EXPECT_LT(s.v_mps.norm(), 1e-13);
  EXPECT_EQ(s.r_wb, Mat3::Identity());
  EXPECT_EQ(s.omega_radps, Vec3::Zero());
  // Tilted: a constant external pull F (a cable) balanced by thrust along b3 = (M g e3 - F)/|M g e3 - F|.
  const Vec3 f_ext(-8.0, 3.0, -12.0);
  const Vec3 need = p.mass_kg * p.g_mps2 * Vec3::UnitZ() - f_ext;
  RigidBodyState t;
  t.r_wb = desired_attitude(need.normalized(), 0.4);
  u.thrust_n = need.norm();
  u.external_force_n = f_ext;
  for (int k = 0; k < 10000; ++k) t = step_rigid_body(p, t, u, 0.001).first;
  EXPECT_LT(t.p_m.norm(), 1e-11);
  EXPECT_LT(t.v_mps.norm(), 1e-12);
  EXPECT_LT(t.omega_radps.norm(), 1e-15);
  // And a wrong thrust is not an equilibrium: the check above can fail.
  RigidBodyState w = t;
  w.p_m.setZero();
  w.v_mps.setZero();
  u.thrust_n *= 1.01;
  for (int k = 0; k < 1000; ++k) w = step_rigid_body(p, w, u, 0.001).first;
  EXPECT_GT(w.p_m.norm(), 0.05);
}

TEST(RigidBody3d, GravityOnlyFallIsTheParabolaWhateverTheTumbling) {
  RigidBodyParams p;
  RigidBodyState s;
  const Vec3 p0(1.0, -2.0, 50.0), v0(1.5, -0.5, 4.0);
  s.p_m = p0;
  s.v_mps = v0;
  s.r_wb = so3_exp(Vec3(0.7, 0.1, -0.4));
  s.omega_radps = Vec3(2.0, -1.0, 3.0);
  const double dt = 0.01;
  double worst = 0.0;
  for (int k = 1; k <= 300; ++k) {
    s = step_rigid_body(p, s, RigidBodyInput{}, dt).first;
    const double t = k * dt;
    const Vec3 exact = p0 + v0 * t - 0.5 * p.g_mps2 * t * t * Vec3::UnitZ();
    worst = std::max(worst, (s.p_m - exact).norm());
    EXPECT_LT((s.v_mps - (v0 - p.g_mps2 * t * Vec3::UnitZ())).norm(), 1e-12);
  }
  EXPECT_LT(worst, 1e-11);  // RK4 integrates a quadratic exactly: rounding only
}

TEST(RigidBody3d, ConstantPrincipalTorqueIsUniformlyAcceleratedRotation) {
  RigidBodyParams p;
  p.inertia_kgm2 = Vec3(0.03, 0.04, 0.06);
  for (int axis = 0; axis < 3; ++axis) {
    RigidBodyState s;
    const double w0 = 0.5, tau = 0.01;
    s.omega_radps[axis] = w0;
    RigidBodyInput u;
    u.torque_nm[axis] = tau;
    const double alpha = tau / p.inertia_kgm2[axis], dt = 0.001;
    double worst = 0.0;
    for (int k = 1; k <= 2000; ++k) {
      s = step_rigid_body(p, s, u, dt).first;
      const double t = k * dt;
      Vec3 phi = Vec3::Zero();
      phi[axis] = w0 * t + 0.5 * alpha * t * t;
      worst = std::max(worst, (s.r_wb - so3_exp(phi)).norm());
      EXPECT_NEAR(s.omega_radps[axis], w0 + alpha * t, 1e-12);
    }
    EXPECT_LT(worst, 1e-12) << "axis " << axis;
  }
}

TEST(RigidBody3d, MotionInTheXzPlaneKeepsEveryYExactlyZero) {
  // Pitch about y with thrust and an x-z external force: y, v_y, Omega_x, Omega_z and the off-plane
  // entries of R stay exactly 0 (structural zeros survive RK4 and the Newton-Schulz step).
  RigidBodyParams p;
  RigidBodyState s;
  s.p_m = Vec3(5.0, 0.0, 0.0);
  s.r_wb = so3_exp(Vec3(0.0, 0.3, 0.0));
  s.omega_radps = Vec3(0.0, -0.7, 0.0);
  RigidBodyInput u;
  u.thrust_n = 20.0;
  u.torque_nm = Vec3(0.0, 0.05, 0.0);
  u.external_force_n = Vec3(-4.0, 0.0, -6.0);
  for (int k = 0; k < 5000; ++k) {
    s = step_rigid_body(p, s, u, 0.001).first;
    ASSERT_EQ(s.p_m.y(), 0.0);
    ASSERT_EQ(s.v_mps.y(), 0.0);
    ASSERT_EQ(s.omega_radps.x(), 0.0);
    ASSERT_EQ(s.omega_radps.z(), 0.0);
    ASSERT_EQ(s.r_wb(0, 1), 0.0);
    ASSERT_EQ(s.r_wb(1, 0), 0.0);
    ASSERT_EQ(s.r_wb(1, 2), 0.0);
    ASSERT_EQ(s.r_wb(2, 1), 0.0);
  }
  EXPECT_GT(std::abs(s.p_m.x() - 5.0), 1.0);  // it did move
}

TEST(RigidBody3d, ActuatorBoundsClampAndReport) {
  RigidBodyParams p;  // 60 N, 2 N m
  ActuatorSaturation sat;
  RigidBodyInput u;
  u.thrust_n = 30.0;
  u.torque_nm = Vec3(1.0, -1.5, 0.2);
  RigidBodyInput b = saturate(p, u, &sat);
  EXPECT_FALSE(sat.any());
  EXPECT_EQ(b.thrust_n, 30.0);
  EXPECT_EQ(b.torque_nm, u.torque_nm);
  u.thrust_n = 75.0;
  u.torque_nm = Vec3(3.0, -2.5, 0.2);
  b = saturate(p, u, &sat);
  EXPECT_TRUE(sat.thrust);
  EXPECT_TRUE(sat.torque);
  EXPECT_EQ(b.thrust_n, 60.0);
  EXPECT_EQ(b.torque_nm, Vec3(2.0, -2.0, 0.2));
  u.thrust_n = -1.0;
  u.torque_nm = Vec3::Zero();
  b = saturate(p, u, &sat);
  EXPECT_TRUE(sat.thrust);
  EXPECT_FALSE(sat.torque);
  EXPECT_EQ(b.thrust_n, 0.0);
  u.thrust_n = std::nan("");
  u.torque_nm = Vec3(std::nan(""), 0.0, 0.0);
  b = saturate(p, u, &sat);
  EXPECT_TRUE(sat.thrust && sat.torque);
  EXPECT_EQ(b.thrust_n, 0.0);
  EXPECT_EQ(b.torque_nm.x(), 0.0);
  // The step reports what it clamped, and flies the clamped command.
  u.thrust_n = 100.0;
  u.torque_nm.setZero();
  const auto [s, st] = step_rigid_body(p, RigidBodyState{}, u, 0.01);
  EXPECT_TRUE(st.thrust);
  EXPECT_NEAR(s.v_mps.z(), (60.0 / p.mass_kg - p.g_mps2) * 0.01, 1e-12);
}

TEST(RigidBody3d, ValidationNamesTheField) {
  const auto msg = [](const RigidBodyParams& p) {
    try {
      validate(p, "tool.body");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  RigidBodyParams p;
  EXPECT_EQ(msg(p), "");
  p.inertia_kgm2.y() = -1.0;
  EXPECT_EQ(msg(p), "tool.body.inertia_kgm2[1] = -1: must be > 0 and finite");
  p = RigidBodyParams{};
  p.inertia_kgm2 = Vec3(0.01, 0.01, 0.05);
  EXPECT_EQ(msg(p), "tool.body.inertia_kgm2[2] = 0.05: must not exceed the sum of the other two principal moments");
  p = RigidBodyParams{};
  p.max_torque_nm = 0.0;
  EXPECT_EQ(msg(p), "tool.body.max_torque_nm = 0: must be > 0 and finite");
}

}  // namespace
}  // namespace tandem::core
