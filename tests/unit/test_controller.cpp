#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Eigenvalues>

#include "tandem/core/controller.hpp"
#include "tandem/core/controller_kind.hpp"
#include "tandem/core/uav.hpp"

using namespace tandem::core;

namespace {

ControllerParams paper_params() {
  ControllerParams p;  // ERRATA.md values: M = 1.5, I = 0.03, K = (4, 4, 400, 40), rho = (3, 3, 1), eps = 0.01
  return p;
}

// Continuous observer z' = (A - h c^T) z + h y + b u, integrated by fine RK4 with y, u held: an
// independent reference for the exact discretisation.
Eigen::Vector3d reference_propagate(const EhgoParams& e, double T, Eigen::Vector3d z, double y, double u) {
  const double eps = e.epsilon_s;
  const Eigen::Vector3d h(e.rho1 / eps, e.rho2 / (eps * eps), e.rho3 / (eps * eps * eps));
  auto f = [&](const Eigen::Vector3d& s) {
    Eigen::Vector3d d;
    d << s(1) + h(0) * (y - s(0)), s(2) + u + h(1) * (y - s(0)), h(2) * (y - s(0));
    return d;
  };
  const int n = 20000;
  const double dt = T / n;
  for (int i = 0; i < n; ++i) {
    const auto k1 = f(z), k2 = f(z + 0.5 * dt * k1), k3 = f(z + 0.5 * dt * k2), k4 = f(z + dt * k3);
    z += dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return z;
}

struct HoverRun {
  Vec2 final_error_m;
  Vec2 sigma_hat_mps2;
  Vec2 sigma_true_mps2;
  double max_sigma_error_late{0.0};
};

// Tool hovering at the origin; the only unmodelled force is F_ext(t) (T^c = 0), so sigma = -F_ext / M.
template <class ForceFn>
HoverRun hover(ControllerKind kind, const ControllerParams& p, ForceFn force_at, double duration_s) {
  auto ctl = make_controller(kind, p);
  PlanarUavParams body{p.mass_kg, p.inertia_kgm2, p.g_mps2};
  PlanarUavState s;
  ControlInput in;
  ctl->reset(in);
  HoverRun r;
  const long n = std::lround(duration_s / p.period_s);
  for (long k = 0; k < n; ++k) {
    const double t = k * p.period_s;
    in.t_s = t;
    in.p_m = s.p_m;
    in.beta_rad = s.beta_rad;
    in.v_mps = s.v_mps;
    in.omega_radps = s.omega_radps;
    const ControlOutput u = ctl->update(in);
    const Vec2 f = force_at(t);
    r.sigma_true_mps2 = -f / p.mass_kg;
    r.sigma_hat_mps2 = u.sigma_hat_mps2;
    if (t > duration_s - 1.0) r.max_sigma_error_late = std::max(r.max_sigma_error_late, (r.sigma_hat_mps2 - r.sigma_true_mps2).norm());
    s = step_planar_uav(body, s, PlanarUavInput{u.thrust_n, u.torque_nm, f}, p.period_s);
  }
  r.final_error_m = -s.p_m;  // q1^d = 0
  return r;
}

}  // namespace

TEST(Ehgo, ExactDiscretisationMatchesTheContinuousObserver) {
  EhgoParams e;
  const double T = 1e-3;
  EhgoChannel ch(e, T);
  ch.reset(0.3, -0.2, 1.5);
  ch.propagate(0.1, 2.0);
  const Eigen::Vector3d ref = reference_propagate(e, T, Eigen::Vector3d(0.3, -0.2, 1.5), 0.1, 2.0);
  EXPECT_LT((ch.estimate() - ref).norm(), 1e-9 * (1.0 + ref.norm()));
}

TEST(Ehgo, StaysStableForSmallEpsilonWhereForwardEulerDiverges) {
  EhgoParams e;
  e.epsilon_s = 1e-4;  // poles at -1e4: forward Euler at T = 1 ms has |1 - T/eps| = 9 > 1
  EhgoChannel ch(e, 1e-3);
  const double rho = ch.phi().eigenvalues().cwiseAbs().maxCoeff();
  EXPECT_LT(rho, 1.0);
  ch.reset(1.0, 1.0, 1.0);
  for (int i = 0; i < 1000; ++i) ch.propagate(0.0, 0.0);
  EXPECT_LT(ch.estimate().norm(), 1e-6);
}

TEST(Ehgo, EstimatesAConstantSigmaAndRemovesTheSteadyStateError) {
  const ControllerParams p = paper_params();
  const Vec2 f_ext(0.6, -1.2);
  const HoverRun r = hover(ControllerKind::kEhgo, p, [&](double) { return f_ext; }, 6.0);
  EXPECT_LT((r.sigma_hat_mps2 - r.sigma_true_mps2).norm(), 1e-4);
  EXPECT_LT(r.final_error_m.norm(), 1e-4);
}

TEST(StateFeedback, SteadyStateErrorIsSigmaOverK1) {
  // Error dynamics e'' + K2 e' + K1 e = sigma  =>  e_ss = sigma / K1 (the SF law assumes sigma = 0).
  const ControllerParams p = paper_params();
  const Vec2 f_ext(0.6, -1.2);
  const HoverRun r = hover(ControllerKind::kStateFeedback, p, [&](double) { return f_ext; }, 12.0);
  const Vec2 expected = (-f_ext / p.mass_kg) / p.gains.k1;
  EXPECT_LT((r.final_error_m - expected).norm(), 1e-3 * expected.norm());
}

TEST(Ehgo, RampSigmaErrorIsOrderEpsilon) {
  // For sigma' = c the observer's steady estimation error is proportional to eps: halving eps halves it.
  ControllerParams p = paper_params();
  auto force = [](double t) { return Vec2(0.3 * t, -0.2 * t); };
  p.ehgo.epsilon_s = 0.02;
  const double e1 = hover(ControllerKind::kEhgo, p, force, 4.0).max_sigma_error_late;
  p.ehgo.epsilon_s = 0.01;
  const double e2 = hover(ControllerKind::kEhgo, p, force, 4.0).max_sigma_error_late;
  EXPECT_GT(e1, 0.0);
  EXPECT_NEAR(e1 / e2, 2.0, 0.3);
}

TEST(Controller, TiltFollowsAtan2OfMinusFxFy) {
  EXPECT_NEAR(commanded_tilt(Vec2(0.0, 10.0)), 0.0, 1e-15);
  EXPECT_NEAR(commanded_tilt(Vec2(-10.0, 10.0)), M_PI / 4, 1e-15);  // thrust pointing -x: beta > 0 (eq. 2)
  EXPECT_NEAR(commanded_tilt(Vec2(10.0, 10.0)), -M_PI / 4, 1e-15);
}

TEST(Controller, ValidationNamesTheField) {
  EhgoParams e;
  e.rho3 = 20.0;  // rho1 rho2 = 9 < rho3: not Hurwitz
  try {
    validate(e, "tool.ehgo");
    FAIL() << "expected rejection";
  } catch (const std::invalid_argument& ex) {
    EXPECT_NE(std::string(ex.what()).find("tool.ehgo.rho3 = 20"), std::string::npos) << ex.what();
  }
  TrackingGains g;
  g.k2 = -1;
  EXPECT_THROW(validate(g, "tool.gains"), std::invalid_argument);
}
