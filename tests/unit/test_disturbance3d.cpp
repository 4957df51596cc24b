// The 3-D base takes the operator's disturbance commands with the planar base's rules (docs/MODEL.md, "Disturbance
// commands"): a kinematic base switched on and off on an axis keeps its position and velocity continuous and
// follows, outside the 1 s blends, exactly the commanded sinusoid; the blends are checked against the quintic
// solved here independently (Cramer's rule on its end conditions); a dynamic base's commanded force is the same
// force a scenario key would give; the logic checks a command with the one rule and refuses naming the key.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>

#include "tandem/base_uav/base_logic.hpp"
#include "tandem/core/base3d.hpp"
#include "tandem/core/catenary.hpp"
#include "tandem/core/limits.hpp"
#include "tandem/io/scenario_yaml.hpp"
#include "axis_disturbances.hpp"

using namespace tandem;
using core::AxisDisturbance;
using core::DisturbanceKind;
using core::Vec3;

namespace {

using tandem_test::sinusoid;
using tandem_test::step;

// The quintic q on [0, T] with q, q', q'' = (m0, m1, m2) at 0 and 0 at T (value and rate at tau), from its six
// end conditions: a0..a2 directly, a3..a5 by Cramer's rule (independent of SwitchedAxis's Hermite basis).
struct Quintic {
  std::array<double, 6> a{};
  Quintic(double m0, double m1, double m2, double T) {
    a[0] = m0;
    a[1] = m1;
    a[2] = m2 / 2.0;
    const double A[3][3] = {{std::pow(T, 3), std::pow(T, 4), std::pow(T, 5)},
                            {3 * T * T, 4 * std::pow(T, 3), 5 * std::pow(T, 4)},
                            {6 * T, 12 * T * T, 20 * std::pow(T, 3)}};
    const double b[3] = {-(a[0] + a[1] * T + a[2] * T * T), -(a[1] + 2 * a[2] * T), -(2 * a[2])};
    auto det = [](const double m[3][3]) {
      return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
             m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    };
    const double D = det(A);
    for (int j = 0; j < 3; ++j) {
      double M[3][3];
      for (int i = 0; i < 3; ++i)
        for (int c = 0; c < 3; ++c) M[i][c] = c == j ? b[i] : A[i][c];
      a[static_cast<std::size_t>(3 + j)] = det(M) / D;
    }
  }
  double value(double tau) const {
    double v = 0.0;
    for (int i = 5; i >= 0; --i) v = v * tau + a[static_cast<std::size_t>(i)];
    return v;
  }
  double rate(double tau) const {
    double v = 0.0;
    for (int i = 5; i >= 1; --i) v = v * tau + i * a[static_cast<std::size_t>(i)];
    return v;
  }
};

TEST(Disturbance3d, KinematicBaseSwitchedOnAndOffOnZStaysContinuousAndFollowsTheSinusoid) {
  const Vec3 hover(0.5, -0.3, 2.0);
  core::SpatialDisturbance scenario;
  scenario.axis[0] = sinusoid(0.1, 1.0, 0.0, 0.0);  // x: the scenario's, untouched by the commands on z
  core::KinematicBase3d b(hover, scenario);
  // z: 0.2 sin(3 (t - 2) + 0.5) switched on at t = 2 s, off at t = 6 s. Switched at once, the base would jump
  // 0.2 sin(0.5) = 0.096 m and 0.6 cos(0.5) = 0.53 m/s at 2 s.
  const double A = 0.2, w = 3.0, phi = 0.5, t_on = 2.0, t_off = 6.0, T = core::kDisturbanceBlendS, dt = 1e-3;
  const AxisDisturbance on = sinusoid(A, w, phi, t_on);
  auto sin_z = [&](double t) { return A * std::sin(w * (t - t_on) + phi); };
  auto sin_vz = [&](double t) { return A * w * std::cos(w * (t - t_on) + phi); };
  const Quintic q_on(-sin_z(t_on), -sin_vz(t_on), A * w * w * std::sin(phi), T);
  const double s_off = std::sin(w * (t_off - t_on) + phi);
  const Quintic q_off(A * s_off, sin_vz(t_off), -A * w * w * s_off, T);
  double max_dp = 0.0, max_dv = 0.0, max_err = 0.0;
  core::RigidBodyState prev = b.state_at(0.0);
  for (int k = 0; k <= 8000; ++k) {
    const double t = k * dt;
    // Commands apply at the step of their time, after that step's state went out (as BaseModel<Spatial>::apply).
    if (k > 0 && k == static_cast<int>(std::lround(t_on / dt))) b.replace(2, on, t);
    if (k == static_cast<int>(std::lround(t_off / dt))) b.replace(2, AxisDisturbance{}, t);
    const core::RigidBodyState s = b.state_at(t);
    double z = 0.0, vz = 0.0;  // the truth
    if (t >= t_on && t < t_on + T) z = sin_z(t) + q_on.value(t - t_on), vz = sin_vz(t) + q_on.rate(t - t_on);
    else if (t >= t_on + T && t < t_off) z = sin_z(t), vz = sin_vz(t);
    else if (t >= t_off && t < t_off + T) z = q_off.value(t - t_off), vz = q_off.rate(t - t_off);
    max_err = std::max({max_err, std::abs(s.p_m.z() - (hover.z() + z)), std::abs(s.v_mps.z() - vz)});
    if (t >= t_on + T && t < t_off) {
      EXPECT_NEAR(s.p_m.z(), hover.z() + sin_z(t), 1e-15) << t;
      EXPECT_NEAR(s.v_mps.z(), sin_vz(t), 1e-15) << t;
    }
    if (t >= t_off + T) {
      EXPECT_EQ(s.p_m.z(), hover.z()) << t;
      EXPECT_EQ(s.v_mps.z(), 0.0) << t;
    }
    if (t < t_on) EXPECT_EQ(s.p_m.z(), hover.z()) << t;
    EXPECT_DOUBLE_EQ(s.p_m.x(), hover.x() + 0.1 * std::sin(t)) << t;
    EXPECT_EQ(s.p_m.y(), hover.y()) << t;
    if (k > 0) {
      max_dp = std::max(max_dp, std::abs(s.p_m.z() - prev.p_m.z()));
      max_dv = std::max(max_dv, std::abs(s.v_mps.z() - prev.v_mps.z()));
    }
    prev = s;
  }
  EXPECT_LT(max_err, 1e-12);
  // Continuous: at most the largest speed (A w = 0.6 m/s, with the blend's overshoot < 1.5 m/s) and acceleration
  // (A w^2 = 1.8 m/s^2, < 10 with the blend) times one period per step; a jump would be 0.096 m and 0.53 m/s.
  EXPECT_LT(max_dp, 1.5 * dt);
  EXPECT_LT(max_dv, 10.0 * dt);
  EXPECT_EQ(b.disturbance().axis[2].kind, DisturbanceKind::kOff);
  EXPECT_EQ(b.disturbance().axis[0].kind, DisturbanceKind::kSinusoid);
}

TEST(Disturbance3d, DynamicBasesCommandedForceIsTheForceOfTheScenarioKey) {
  // A 1 N push on z from t = 0.5 s, once commanded at t = 0.2 s (its start not yet come) and once written in
  // the scenario: the same force, so the same flight bit for bit; it settles at F / (M K1) above the hover point.
  core::DynamicBase3dParams p;
  p.hover_position_m = Vec3(0.5, -0.3, 2.0);
  p.max_tilt_rad = M_PI / 2.0 - 0.2;
  core::DynamicBase3dParams written = p;
  written.disturbance_n.axis[2] = step(1.0, 0.5);
  const Vec3 tool = p.hover_position_m + Vec3(5.0, 0.0, 0.0);
  core::DynamicBase3d commanded(p, tool), scenario(written, tool);
  double max_dv = 0.0;
  for (int k = 0; k < 12000; ++k) {
    const double t = k * p.period_s;
    if (k == 200) commanded.replace(2, step(1.0, 0.5), t);
    const Vec3 v0 = commanded.state().v_mps;
    const core::CatenaryResult3 c1 = core::solve_catenary(commanded.state().p_m, tool, p.catenary);
    const core::CatenaryResult3 c2 = core::solve_catenary(scenario.state().p_m, tool, p.catenary);
    commanded.advance(t, c1.force_on_base_n, tool);
    scenario.advance(t, c2.force_on_base_n, tool);
    ASSERT_EQ(commanded.state().p_m, scenario.state().p_m) << k;
    ASSERT_EQ(commanded.state().v_mps, scenario.state().v_mps) << k;
    max_dv = std::max(max_dv, (commanded.state().v_mps - v0).norm());
  }
  EXPECT_NEAR(commanded.state().p_m.z() - p.hover_position_m.z(), 1.0 / (p.body.mass_kg * p.gains.k1), 1e-4);
  EXPECT_LT(max_dv, 2.0 * (1.0 / p.body.mass_kg) * p.period_s);  // a force changes the acceleration only
  EXPECT_EQ(commanded.disturbance().axis[2].kind, DisturbanceKind::kStep);
}

core::Scenario scenario3d(const char* name) {
  return io::load_scenario(std::string(TANDEM_SOURCE_DIR) + "/deploy/scenarios/" + name);
}

TEST(Disturbance3d, TheBaseLogicChecksWithTheOneRuleAndAppliesOnZ) {
  const core::SpaceRunParams p = core::space_run_params(scenario3d("paper3d.yaml"));  // kinematic, L = 10 m
  base_uav::BaseLogic<core::Spatial> base(p);
  core::DisturbanceCommand ok;
  ok.command_id = 4;
  ok.axis = 2;
  ok.disturbance = step(0.3, 0.0);
  std::array<core::DisturbanceCommand, 3> bad{ok, ok, ok};
  bad[0].command_id = 0;
  bad[1].axis = 3;
  bad[2].disturbance.amplitude = 50.0;
  const std::string expected[] = {"command_id = 0: must be > 0", "axis = 3: must be 0 (x), 1 (y) or 2 (z)",
                                  "disturbance.z.amplitude_m = 50: |A| must be < cable.length_m = 10 m (peak displacement)"};
  for (std::size_t i = 0; i < bad.size(); ++i) {
    const core::CommandResult r = base.apply(bad[i]);
    EXPECT_FALSE(r.accepted);
    EXPECT_EQ(r.reason, expected[i]);
    EXPECT_EQ(core::check_command(bad[i], core::command_limits(scenario3d("paper3d.yaml"))), expected[i]);
  }
  EXPECT_EQ(base.model().disturbance().axis[2].kind, DisturbanceKind::kSinusoid);  // the scenario's, unchanged
  EXPECT_TRUE(base.apply(ok).accepted);
  EXPECT_EQ(base.model().disturbance().axis[2].kind, DisturbanceKind::kStep);
  // Flown: after the blend the base's z is the step, exactly.
  core::CableSample3 c;
  core::VehicleSample3 tool;
  for (int k = 0; k < 1100; ++k) base.advance(c, tool);
  EXPECT_EQ(base.sample().p_m.z(), p.hover_position_m.z() + 0.3);
  EXPECT_EQ(base.sample().v_mps.z(), 0.0);
  // The dynamic base's bound is its weight: the amplitude is a force, named amplitude_n.
  const core::SpaceRunParams dyn = core::space_run_params(scenario3d("dynamic_base3d.yaml"));
  base_uav::BaseLogic<core::Spatial> dynamic(dyn);
  core::DisturbanceCommand heavy = ok;
  heavy.disturbance.amplitude = 2.0 * dyn.base_body.mass_kg * dyn.gravity_mps2;
  const core::CommandResult r = dynamic.apply(heavy);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.reason.rfind("disturbance.z.amplitude_n = ", 0), 0u) << r.reason;
  EXPECT_TRUE(dynamic.apply(ok).accepted);
}

}  // namespace
