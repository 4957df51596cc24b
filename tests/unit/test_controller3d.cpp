// The tool's 3-D controllers on the rigid body alone (no cable): the law's force and attitude against their
// definitions and the planar convention, steady states against closed forms (state feedback leaves the
// offset F/(M K1) of an unknown force, the EHGO estimates sigma = -F/M and removes it), the rotational
// chains against an unknown body torque, and the tilt clamp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "tandem/core/controller3d.hpp"
#include "tandem/core/rigid_body.hpp"

namespace tandem::core {
namespace {

Controller3dParams params() {
  Controller3dParams p;  // the paper's M, gains, EHGO; J = diag(0.03, 0.03, 0.05)
  p.max_tilt_rad = M_PI / 2.0 - 0.2;
  return p;
}

RigidBodyParams body(const Controller3dParams& c) {
  RigidBodyParams b;
  b.mass_kg = c.mass_kg;
  b.inertia_kgm2 = c.inertia_kgm2;
  b.g_mps2 = c.g_mps2;
  return b;
}

TEST(Controller3d, ForceIsThePapersLawPerAxis) {
  const Controller3dParams p = params();
  ControlInput3 in;
  in.p_m = Vec3(1.0, 2.0, 3.0);
  in.desired.p_m = Vec3(1.5, 1.0, 3.2);
  in.desired.a_mps2 = Vec3(0.1, -0.2, 0.3);
  in.catenary_tension_n = Vec3(4.0, -1.0, 20.0);
  const Vec3 e2(0.2, 0.1, -0.3), sigma(0.5, -0.5, 1.0);
  const Vec3 f = commanded_force(p, in, e2, sigma);
  for (int i = 0; i < 3; ++i) {
    const double e1 = in.desired.p_m[i] - in.p_m[i];
    double expect = p.mass_kg * (in.desired.a_mps2[i] + 4.0 * e1 + 4.0 * e2[i]) + in.catenary_tension_n[i] +
                    p.mass_kg * sigma[i];
    if (i == 2) expect += p.mass_kg * p.g_mps2;
    EXPECT_NEAR(f[i], expect, 1e-12) << i;
  }
}

TEST(Controller3d, CommandedAttitudeInTheXzPlaneIsThePlanarTilt) {
  // Planar beta^c = atan2(-F_x, F_y) tilts the thrust to (-sin beta, cos beta); in 3-D (planar y -> z) the
  // commanded b3 is (-sin beta^c, 0, cos beta^c) and R_d is a rotation about y only.
  for (const double fx : {-12.0, -3.0, 0.0, 5.0, 14.0}) {
    const Vec3 f(fx, 0.0, 20.0);
    const double beta_c = std::atan2(-f.x(), f.z());
    const Mat3 rd = commanded_attitude(f, 0.0, 1.37);
    EXPECT_NEAR(rd(0, 2), -std::sin(beta_c), 1e-15);
    EXPECT_NEAR(rd(2, 2), std::cos(beta_c), 1e-15);
    EXPECT_EQ(rd(1, 2), 0.0);
    EXPECT_EQ(rd(0, 1), 0.0);
    EXPECT_EQ(rd(2, 1), 0.0);
    EXPECT_EQ(rd(1, 0), 0.0);
    EXPECT_EQ(rd(1, 1), 1.0);
    EXPECT_NEAR(tilt_from_vertical(f), std::abs(beta_c), 1e-15);
  }
}

TEST(Controller3d, TiltIsClampedBelowTheBoundInTheForcesVerticalPlane) {
  const double max_tilt = 1.2;
  const Vec3 f(30.0, -40.0, 5.0);  // tilt atan2(50, 5) = 1.47 > 1.2
  const ThrustAxis t = thrust_axis(f, max_tilt);
  EXPECT_TRUE(t.clamped);
  EXPECT_NEAR(t.b3.norm(), 1.0, 1e-15);
  EXPECT_NEAR(tilt_from_vertical(t.b3), max_tilt, 1e-15);
  EXPECT_NEAR(t.b3.x() * f.y() - t.b3.y() * f.x(), 0.0, 1e-14);  // the same azimuth
  EXPECT_GT(t.b3.x(), 0.0);
  const ThrustAxis ok = thrust_axis(Vec3(3.0, 1.0, 20.0), max_tilt);
  EXPECT_FALSE(ok.clamped);
  EXPECT_LT((ok.b3 - Vec3(3.0, 1.0, 20.0).normalized()).norm(), 1e-15);
  const ThrustAxis down = thrust_axis(Vec3(0.0, 0.0, -5.0), max_tilt);
  EXPECT_TRUE(down.clamped);
  EXPECT_NEAR(tilt_from_vertical(down.b3), max_tilt, 1e-15);
  EXPECT_EQ(thrust_axis(Vec3::Zero(), max_tilt).b3, Vec3::UnitZ());
}

struct HoverRun {
  Vec3 final_error{Vec3::Zero()};
  ControlOutput3 last{};
  double worst_rate_estimate_error{0.0};
  bool saturated{false};
  double max_thrust_n{0.0}, max_torque_nm{0.0};
};

// The tool alone hovering at `goal` from `start`, with an external force and body torque it is not told of.
HoverRun hover(ControllerKind kind, const Vec3& start, const Vec3& goal, const Vec3& unknown_force,
               const Vec3& unknown_torque, double duration, double yaw = 0.3) {
  const Controller3dParams p = params();
  RigidBodyParams b = body(p);
  auto c = make_controller3d(kind, p);
  RigidBodyState s;
  s.p_m = start;
  ControlInput3 in;
  in.p_m = s.p_m;
  in.desired.p_m = goal;
  in.yaw_rad = yaw;
  s.r_wb = commanded_attitude(commanded_force(p, in, Vec3::Zero(), Vec3::Zero()), yaw, p.max_tilt_rad);
  in.r_wb = s.r_wb;
  c->reset(in);
  HoverRun r;
  const int n = static_cast<int>(std::lround(duration / p.period_s));
  for (int k = 0; k < n; ++k) {
    in.t_s = k * p.period_s;
    in.p_m = s.p_m;
    in.r_wb = s.r_wb;
    in.v_mps = s.v_mps;
    in.omega_radps = s.omega_radps;
    r.last = c->update(in);
    r.max_thrust_n = std::max(r.max_thrust_n, r.last.thrust_n);
    r.max_torque_nm = std::max(r.max_torque_nm, r.last.torque_nm.cwiseAbs().maxCoeff());
    if (k * p.period_s > 1.0)
      r.worst_rate_estimate_error = std::max(r.worst_rate_estimate_error, (r.last.omega_hat_radps - s.omega_radps).norm());
    RigidBodyInput u;
    u.thrust_n = r.last.thrust_n;
    // The unknown force and torque come in smoothly over the first second (a step would make R_d kink and
    // the backward-difference Omega_d' spike for one sample).
    double ramp[5];
    rest_to_rest_profile(in.t_s / 1.0, ramp);
    u.torque_nm = r.last.torque_nm + ramp[0] * unknown_torque;
    u.external_force_n = ramp[0] * unknown_force;
    const auto [next, sat] = step_rigid_body(b, s, u, p.period_s);
    s = next;
    r.saturated = r.saturated || sat.any();
  }
  r.final_error = goal - s.p_m;
  return r;
}

TEST(Controller3d, StateFeedbackLeavesTheOffsetOfAnUnknownForce) {
  // sigma = 0 in SF: an unknown constant force F is balanced by K1 e1 = -F/M, i.e. e1 = -F/(M K1).
  const Vec3 f(1.2, -0.6, 0.9);
  const HoverRun r = hover(ControllerKind::kStateFeedback, Vec3(1, 1, 1), Vec3(1, 1, 1), f, Vec3::Zero(), 10.0);
  const Vec3 expect = -f / (1.5 * 4.0);
  std::printf("SF steady offset %.6f %.6f %.6f (closed form %.6f %.6f %.6f)\n", r.final_error.x(), r.final_error.y(),
              r.final_error.z(), expect.x(), expect.y(), expect.z());
  EXPECT_LT((r.final_error - expect).norm(), 1e-4);
  EXPECT_FALSE(r.saturated);
}

TEST(Controller3d, EhgoEstimatesAnUnknownForceAndRemovesItsOffset) {
  // sigma = (T - T^c)/M with T = -(force on the tool): an unknown force F gives sigma = -F/M.
  const Vec3 f(1.2, -0.6, 0.9);
  const HoverRun r = hover(ControllerKind::kEhgo, Vec3(1, 1, 1), Vec3(1, 1, 1), f, Vec3::Zero(), 10.0);
  EXPECT_LT(r.final_error.norm(), 1e-5);
  EXPECT_LT((r.last.sigma_hat_mps2 + f / 1.5).norm(), 1e-4);
  EXPECT_FALSE(r.saturated);
}

TEST(Controller3d, EhgoEstimatesAnUnknownBodyTorqueAndTheBodyRates) {
  // A constant unknown body torque tau_d: z1'' = -e_R'' = -J^-1 (M + tau_d) at rest, so sigma_R = -tau_d/J.
  const Vec3 tau(0.05, -0.03, 0.02);
  const HoverRun r = hover(ControllerKind::kEhgo, Vec3(0, 0, 0), Vec3(1.0, -0.5, 0.8), Vec3::Zero(), tau, 8.0);
  const Vec3 j = params().inertia_kgm2;
  EXPECT_LT((r.last.sigma_rot_hat_radps2 + tau.cwiseQuotient(j)).norm(), 1e-3 * tau.cwiseQuotient(j).norm());
  EXPECT_LT(r.last.attitude_error.norm(), 1e-5);
  EXPECT_LT(r.final_error.norm(), 1e-5);
  // Body rates from the observer (the manoeuvre to the goal is over after ~5 s; checked from 1 s on).
  EXPECT_LT(r.worst_rate_estimate_error, 0.05);
  // State feedback has no estimate of it: the attitude settles off by k_R^-1 tau_d (to first order).
  const HoverRun sf = hover(ControllerKind::kStateFeedback, Vec3(0, 0, 0), Vec3(0, 0, 0), Vec3::Zero(), tau, 5.0);
  const Vec3 offset = tau.cwiseQuotient(400.0 * j);
  EXPECT_LT((sf.last.attitude_error - offset).norm(), 0.05 * offset.norm());
}

TEST(Controller3d, BothTrackAStepInEveryAxisAndYaw) {
  for (const ControllerKind k : {ControllerKind::kStateFeedback, ControllerKind::kEhgo}) {
    const HoverRun r = hover(k, Vec3(0, 0, 0), Vec3(0.5, -0.4, 0.3), Vec3::Zero(), Vec3::Zero(), 8.0, 1.0);
    EXPECT_LT(r.final_error.norm(), 1e-3) << to_string(k);
    EXPECT_LT(r.last.attitude_error.norm(), 1e-4) << to_string(k);
    // At rest the commanded attitude is the yaw rotation.
    EXPECT_LT((r.last.reference.r_d - rotation_z(1.0)).norm(), 1e-3) << to_string(k);
  }
}

TEST(Controller3d, EhgoReadsOnlyPositionAndAttitude) {
  // The output-feedback law must not touch the true velocity or body rates: with them NaN it computes the
  // same bits.
  const Controller3dParams p = params();
  EhgoController3d a(p), b(p);
  ControlInput3 in;
  in.p_m = Vec3(5.0, 0.1, -0.2);
  in.r_wb = so3_exp(Vec3(0.05, -0.1, 0.2));
  in.desired.p_m = Vec3(5.2, 0.0, 0.0);
  in.desired.a_mps2 = Vec3(0.3, -0.1, 0.2);
  in.catenary_tension_n = Vec3(6.0, 0.5, 20.0);
  in.v_mps = Vec3(0.4, -0.3, 0.2);
  in.omega_radps = Vec3(0.1, 0.2, -0.3);
  ControlInput3 blind = in;
  blind.v_mps = Vec3::Constant(std::nan(""));
  blind.omega_radps = Vec3::Constant(std::nan(""));
  a.reset(in);
  b.reset(blind);
  for (int k = 0; k < 50; ++k) {
    in.t_s = blind.t_s = k * p.period_s;
    in.p_m.x() = blind.p_m.x() = 5.0 + 0.001 * k;
    const ControlOutput3 oa = a.update(in), ob = b.update(blind);
    ASSERT_EQ(oa.thrust_n, ob.thrust_n);
    ASSERT_EQ(oa.torque_nm, ob.torque_nm);
    ASSERT_TRUE(oa.torque_nm.allFinite());
  }
}

TEST(Controller3d, ValidationNamesTheField) {
  const auto msg = [](const Controller3dParams& p) {
    try {
      validate(p, "tool");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  Controller3dParams p = params();
  EXPECT_EQ(msg(p), "");
  p.inertia_kgm2.z() = 0.0;
  EXPECT_EQ(msg(p), "tool.inertia_kgm2[2] = 0: must be > 0 and finite");
  p = params();
  p.max_tilt_rad = 1.6;
  EXPECT_EQ(msg(p), "tool.max_tilt_rad = 1.6: must be in (0, pi/2)");
  p = params();
  p.gains.k3 = -1.0;
  EXPECT_EQ(msg(p), "tool.gains.k3_per_s2 = -1: must be > 0 and finite");
  p = params();
  p.ehgo.rho3 = 10.0;
  EXPECT_EQ(msg(p), "tool.ehgo.rho3 = 10: must be < rho1 * rho2 for a Hurwitz observer polynomial");
}

}  // namespace
}  // namespace tandem::core
