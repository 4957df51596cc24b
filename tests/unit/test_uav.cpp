// The planar UAV (paper eq. 2) and its RK4 step, against closed-form solutions: equilibria, motions whose
// solution is a polynomial of degree <= 4 in t (which RK4 integrates exactly), a rotating thrust vector with a
// trigonometric solution (fourth-order convergence), and the mirror symmetry x -> -x, beta -> -beta.
#include <gtest/gtest.h>

#include <cmath>

#include "tandem/core/uav.hpp"

using namespace tandem::core;

namespace {

constexpr PlanarUavParams kTool{1.5, 0.03, 9.81};

PlanarUavState integrate(const PlanarUavState& s0, const PlanarUavInput& u, double dt_s, int steps) {
  PlanarUavState s = s0;
  for (int k = 0; k < steps; ++k) s = step_planar_uav(kTool, s, u, dt_s);
  return s;
}

}  // namespace

TEST(PlanarUav, DerivativeIsEquationTwo) {
  PlanarUavState s;
  s.v_mps = Vec2(0.3, -0.2);
  s.beta_rad = 0.4;
  s.omega_radps = -1.1;
  const PlanarUavInput u{20.0, 0.05, Vec2(-3.0, 1.5)};
  const PlanarUavState d = planar_uav_derivative(kTool, s, u);
  EXPECT_EQ(d.p_m, s.v_mps);
  EXPECT_DOUBLE_EQ(d.v_mps.x(), (-20.0 * std::sin(0.4) - 3.0) / 1.5);
  EXPECT_DOUBLE_EQ(d.v_mps.y(), (20.0 * std::cos(0.4) + 1.5) / 1.5 - 9.81);
  EXPECT_EQ(d.beta_rad, -1.1);
  EXPECT_DOUBLE_EQ(d.omega_radps, 0.05 / 0.03);
}

TEST(PlanarUav, HoverIsAnEquilibrium) {
  PlanarUavState s0;
  s0.p_m = Vec2(5.0, -2.0);
  const PlanarUavInput hover{kTool.mass_kg * kTool.g_mps2, 0.0, Vec2::Zero()};
  const PlanarUavState s = integrate(s0, hover, 1e-3, 10000);
  // (M g) / M - g may leave one rounding error (~2e-15 m/s^2): over 10 s that is below 1e-12 m.
  EXPECT_NEAR((s.p_m - s0.p_m).norm(), 0.0, 1e-12);
  EXPECT_NEAR(s.v_mps.norm(), 0.0, 1e-12);
  EXPECT_EQ(s.beta_rad, 0.0);
  EXPECT_EQ(s.omega_radps, 0.0);
}

TEST(PlanarUav, HoverAgainstAnExternalForceIsAnEquilibrium) {
  // A tilted thrust that exactly balances gravity and a horizontal pull (the cable's, say).
  const double beta = 0.3;
  const double f = kTool.mass_kg * kTool.g_mps2 / std::cos(beta);
  const PlanarUavInput u{f, 0.0, Vec2(f * std::sin(beta), 0.0)};
  PlanarUavState s0;
  s0.beta_rad = beta;
  const PlanarUavState s = integrate(s0, u, 1e-3, 1000);
  EXPECT_NEAR(s.p_m.norm(), 0.0, 1e-12);
  EXPECT_NEAR(s.v_mps.norm(), 0.0, 1e-12);
}

TEST(PlanarUav, FreeFallIsTheParabola) {
  PlanarUavState s0;
  s0.p_m = Vec2(1.0, 20.0);
  s0.v_mps = Vec2(2.0, 3.0);
  const double dt = 1e-2, t = 2.0;
  const PlanarUavState s = integrate(s0, PlanarUavInput{}, dt, 200);
  EXPECT_NEAR(s.p_m.x(), 1.0 + 2.0 * t, 1e-12);
  EXPECT_NEAR(s.p_m.y(), 20.0 + 3.0 * t - 0.5 * kTool.g_mps2 * t * t, 1e-11);
  EXPECT_NEAR(s.v_mps.y(), 3.0 - kTool.g_mps2 * t, 1e-12);
}

TEST(PlanarUav, ConstantTorqueSpinsUpQuadratically) {
  PlanarUavState s0;
  s0.beta_rad = 0.1;
  s0.omega_radps = 0.5;
  const double tau = 0.006, t = 1.0;
  // Zero thrust: the attitude is free of the translation.
  const PlanarUavState s = integrate(s0, PlanarUavInput{0.0, tau, Vec2::Zero()}, 1e-3, 1000);
  EXPECT_NEAR(s.beta_rad, 0.1 + 0.5 * t + 0.5 * tau / kTool.inertia_kgm2 * t * t, 1e-12);
  EXPECT_NEAR(s.omega_radps, 0.5 + tau / kTool.inertia_kgm2 * t, 1e-12);
}

// Thrust f at the attitude beta0 + w t (constant rate, no torque), gravity cancelled by an external force:
// x'' = -(f/M) sin(beta0 + w t), so x(t) = x0 + v0 t + f/(M w^2) (sin(beta0 + w t) - sin(beta0) - w t cos(beta0)).
TEST(PlanarUav, RotatingThrustConvergesAtFourthOrder) {
  const double f = 12.0, w = 2.0, beta0 = 0.2, T = 1.0;
  const PlanarUavInput u{f, 0.0, Vec2(0.0, kTool.mass_kg * kTool.g_mps2)};
  PlanarUavState s0;
  s0.beta_rad = beta0;
  s0.omega_radps = w;
  const double m = kTool.mass_kg;
  const double x_exact = f / (m * w * w) * (std::sin(beta0 + w * T) - std::sin(beta0) - w * T * std::cos(beta0));
  const double y_exact = f / (m * w * w) * (-std::cos(beta0 + w * T) + std::cos(beta0) - w * T * std::sin(beta0));
  double previous = 0.0;
  for (int n : {10, 20, 40, 80}) {
    const PlanarUavState s = integrate(s0, u, T / n, n);
    const double err = std::hypot(s.p_m.x() - x_exact, s.p_m.y() - y_exact);
    if (previous > 0.0) {
      const double order = std::log2(previous / err);
      EXPECT_NEAR(order, 4.0, 0.15) << "n = " << n;
    }
    previous = err;
  }
  EXPECT_LT(previous, 1e-8);
}

TEST(PlanarUav, MirrorSymmetry) {
  PlanarUavState a;
  a.p_m = Vec2(0.7, 1.0);
  a.v_mps = Vec2(0.4, -0.3);
  a.beta_rad = 0.25;
  a.omega_radps = 0.8;
  PlanarUavState b = a;
  b.p_m.x() = -a.p_m.x();
  b.v_mps.x() = -a.v_mps.x();
  b.beta_rad = -a.beta_rad;
  b.omega_radps = -a.omega_radps;
  const PlanarUavInput ua{18.0, 0.01, Vec2(-2.0, 0.5)};
  const PlanarUavInput ub{18.0, -0.01, Vec2(2.0, 0.5)};
  for (int k = 0; k < 500; ++k) {
    a = step_planar_uav(kTool, a, ua, 1e-3);
    b = step_planar_uav(kTool, b, ub, 1e-3);
  }
  EXPECT_EQ(b.p_m.x(), -a.p_m.x());
  EXPECT_EQ(b.p_m.y(), a.p_m.y());
  EXPECT_EQ(b.beta_rad, -a.beta_rad);
  EXPECT_EQ(b.omega_radps, -a.omega_radps);
}

TEST(PlanarUav, ValidateNamesTheField) {
  PlanarUavParams p = kTool;
  p.mass_kg = -1.0;
  try {
    validate(p, "scenario.tool");
    FAIL() << "a negative mass was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("scenario.tool.mass_kg"), std::string::npos) << e.what();
  }
  p = kTool;
  p.inertia_kgm2 = 0.0;
  EXPECT_THROW(validate(p, "scenario.tool"), std::invalid_argument);
}
