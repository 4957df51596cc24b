// The process components on their own: domain guards of the tool, disturbances of the base.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "tandem/base_uav/base_logic.hpp"
#include "tandem/io/scenario_yaml.hpp"
#include "tandem/tool_uav/tool_logic.hpp"

using namespace tandem;

namespace {
core::Scenario paper() { return io::load_scenario(std::string(TANDEM_SOURCE_DIR) + "/deploy/scenarios/paper.yaml"); }
}  // namespace

TEST(ToolGuard, RefusesAGoalBeyondLStarAndKeepsThePlan) {
  tool_uav::ToolLogic<core::Planar> tool(core::tool_uav_params(paper()), core::ControllerKind::kEhgo);
  const double end_before = tool.trajectory().end_time_s();
  core::TrajectoryCommand cmd;
  cmd.command_id = 1;
  cmd.waypoints = {{core::Vec2(9.6, 0.0), 3.0}};  // 9.6 m from the base, L* = 9.5 m
  const core::CommandResult r = tool.apply(cmd, core::Vec2(0, 0));
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.reason.find("reaches L* = 9.5"), std::string::npos) << r.reason;
  EXPECT_EQ(tool.trajectory().end_time_s(), end_before);
  EXPECT_EQ(tool.trajectory().final_point_m(), core::Vec2(7, 2));
}

TEST(ToolGuard, RefusesAGoalThatNeedsTooMuchTilt) {
  tool_uav::ToolLogic<core::Planar> tool(core::tool_uav_params(paper()), core::ControllerKind::kEhgo);
  core::TrajectoryCommand cmd;
  cmd.command_id = 1;
  cmd.waypoints = {{core::Vec2(3.0, 0.0), 0.2}};  // 4 m in 0.2 s: peak acceleration ~ 230 m/s^2
  const core::CommandResult r = tool.apply(cmd, core::Vec2(0, 0));
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.reason.find("beta^c"), std::string::npos) << r.reason;
  EXPECT_EQ(tool.trajectory().segments().size(), 1u);
}

TEST(ToolGuard, AcceptsAReachableGoalAfterThePlan) {
  tool_uav::ToolLogic<core::Planar> tool(core::tool_uav_params(paper()), core::ControllerKind::kEhgo);
  core::TrajectoryCommand cmd;
  cmd.command_id = 1;
  cmd.waypoints = {{core::Vec2(6.0, 3.0), 2.0}, {core::Vec2(4.0, -2.0), 3.0}};
  const core::CommandResult r = tool.apply(cmd, core::Vec2(0, 0));
  EXPECT_TRUE(r.accepted) << r.reason;
  EXPECT_DOUBLE_EQ(tool.trajectory().end_time_s(), 10.0);
  core::TrajectoryCommand bad;
  bad.command_id = 2;
  bad.waypoints = {{core::Vec2(NAN, 0.0), 1.0}};
  EXPECT_FALSE(tool.apply(bad, core::Vec2(0, 0)).accepted);
  bad.waypoints = {{core::Vec2(1.0, 0.0), -1.0}};
  EXPECT_NE(tool.apply(bad, core::Vec2(0, 0)).reason.find("duration_s"), std::string::npos);
}

TEST(ToolTrim, StartsAtRestWithBetaEqualToBetaC) {
  const core::Scenario s = paper();
  tool_uav::ToolLogic<core::Planar> tool(core::tool_uav_params(s), core::ControllerKind::kEhgo);
  const core::VehicleSample t0 = tool.sample();
  // Independent: beta^c = atan2(-T_x, T_y + M g) with the catenary tension at (5, 0) from the origin.
  const auto cat = core::solve_catenary(core::Vec2(0, 0), core::Vec2(5, 0), s.catenary());
  const core::Vec2 T = -cat.force_on_tool_n;
  EXPECT_NEAR(t0.beta_rad, std::atan2(-T.x(), T.y() + s.tool.body.mass_kg * s.gravity_mps2), 1e-14);
  EXPECT_EQ(t0.v_mps, core::Vec2::Zero());
}

TEST(BaseDisturbance, KinematicBaseFollowsTheCommandedStepAfterABlend) {
  // The scenario's y sinusoid acts until the step's start (t = 2 s), then the base goes over to the step in
  // core::kDisturbanceBlendS along the quintic whose value, slope and curvature match the sinusoid's at 2 s and
  // the step's at 2 s + T: here solved as its own 6x6 system, independently of core::SwitchedAxis.
  core::Scenario s = paper();
  base_uav::BaseLogic<core::Planar> base(core::base_uav_params(s));
  core::DisturbanceCommand step_y;
  step_y.command_id = 1;
  step_y.axis = 1;
  step_y.disturbance = {core::DisturbanceKind::kStep, 0.3, 0.0, 0.0, 2.0};
  ASSERT_TRUE(base.apply(step_y).accepted);
  const double t0 = 2.0, T = core::kDisturbanceBlendS;
  Eigen::Matrix<double, 6, 6> M;
  Eigen::Matrix<double, 6, 1> rhs;
  for (int j = 0; j < 6; ++j) {
    M(0, j) = j == 0 ? 1 : 0;                                    // q(0)
    M(1, j) = j == 1 ? 1 : 0;                                    // q'(0)
    M(2, j) = j == 2 ? 2 : 0;                                    // q''(0)
    M(3, j) = std::pow(T, j);                                    // q(T)
    M(4, j) = j >= 1 ? j * std::pow(T, j - 1) : 0;               // q'(T)
    M(5, j) = j >= 2 ? j * (j - 1) * std::pow(T, j - 2) : 0;     // q''(T)
  }
  rhs << 0.1 * std::sin(t0), 0.1 * std::cos(t0), -0.1 * std::sin(t0), 0.3, 0.0, 0.0;
  const Eigen::Matrix<double, 6, 1> q = M.fullPivLu().solve(rhs);
  core::CableSample c;
  core::VehicleSample tool;
  for (int k = 0; k < 4000; ++k) {
    const core::VehicleSample b = base.sample();
    const double t = k * s.control_period_s;
    ASSERT_NEAR(b.p_m.x(), 0.1 * std::sin(t), 1e-15);
    double want = 0.1 * std::sin(t);
    if (t >= t0 + T) {
      want = 0.3;
    } else if (t >= t0) {
      want = 0.0;
      for (int j = 5; j >= 0; --j) want = want * (t - t0) + q[j];
    }
    ASSERT_NEAR(b.p_m.y(), want, 1e-12) << t;
    base.advance(c, tool);
  }
}

TEST(BaseDisturbance, SwitchingOnOrOffNeverMovesTheKinematicBaseAtOnce) {
  // The page's toggle: a sinusoid at phase 0 from now (t = 3.7 s, where the scenario's x is at -53 mm), then off
  // again at 6.2 s, then a new one, superseded before its start. Each 1 ms step moves the base by less than
  // 1 mm (1 m/s) and changes its velocity by less than 5 mm/s (5 m/s^2): without the blend it jumps 53 mm.
  core::Scenario s = paper();
  base_uav::BaseLogic<core::Planar> base(core::base_uav_params(s));
  core::CableSample c;
  core::VehicleSample tool;
  const double dt = s.control_period_s;
  auto command = [&](int id, core::AxisDisturbance d) {
    core::DisturbanceCommand cmd;
    cmd.command_id = id;
    cmd.axis = 0;
    cmd.disturbance = d;
    ASSERT_TRUE(base.apply(cmd).accepted);
  };
  core::VehicleSample prev = base.sample();
  double worst_dp = 0, worst_dv = 0;
  for (int k = 1; k <= 12000; ++k) {
    const double t = k * dt;
    if (k == 3700) command(1, {core::DisturbanceKind::kSinusoid, 0.1, 1.0, 0.0, t});
    if (k == 6200) command(2, {core::DisturbanceKind::kOff, 0.0, 0.0, 0.0, t});
    if (k == 8000) command(3, {core::DisturbanceKind::kStep, 0.2, 0.0, 0.0, 9.5});
    if (k == 9000) command(4, {core::DisturbanceKind::kSinusoid, 0.05, 2.0, 1.0, 9.2});
    base.advance(c, tool);
    const core::VehicleSample b = base.sample();
    worst_dp = std::max(worst_dp, (b.p_m - prev.p_m).norm());
    worst_dv = std::max(worst_dv, (b.v_mps - prev.v_mps).norm());
    // Velocity is the derivative of position (trapezoidal rule, O(dt^3) per step).
    ASSERT_NEAR(b.p_m.x() - prev.p_m.x(), 0.5 * dt * (b.v_mps.x() + prev.v_mps.x()), 1e-8) << t;
    if (t >= 8.0 && t < 9.2) EXPECT_DOUBLE_EQ(b.p_m.x(), 0.0) << "the step at 9.5 s never acts: superseded";
    prev = b;
  }
  EXPECT_LT(worst_dp, 1e-3);
  EXPECT_LT(worst_dv, 5e-3);
  // After the last blend, exactly the last command's sinusoid.
  EXPECT_NEAR(prev.p_m.x(), 0.05 * std::sin(2.0 * (12.0 - 9.2) + 1.0), 1e-15);
  EXPECT_EQ(base.model().disturbance().axis[0].amplitude, 0.05);
}

TEST(BaseDisturbance, AForceOnTheDynamicBaseSwitchesAtItsStart) {
  core::Scenario s = paper();
  s.base.mode = core::BaseMode::kDynamic;
  core::AxisDisturbance old_d = s.base.disturbance.axis[0];
  core::AxisDisturbance step{core::DisturbanceKind::kStep, 2.0, 0.0, 0.0, 1.5};
  core::SwitchedAxis a(old_d);
  a.replace(step, 1.0, 0.0);
  for (double t : {0.0, 0.5, 1.0, 1.2, 1.4999}) EXPECT_EQ(a.at(t).value, core::evaluate(old_d, t).value) << t;
  for (double t : {1.5, 2.0, 7.0}) EXPECT_EQ(a.at(t).value, 2.0) << t;
}

TEST(BaseDisturbance, RefusesBadCommandsWithTheirName) {
  base_uav::BaseLogic<core::Planar> base(core::base_uav_params(paper()));
  core::DisturbanceCommand d;
  d.command_id = 1;
  d.axis = 2;
  EXPECT_NE(base.apply(d).reason.find("axis = 2"), std::string::npos);
  d.axis = 0;
  d.disturbance = {core::DisturbanceKind::kSinusoid, NAN, 1.0, 0.0, 0.0};
  EXPECT_NE(base.apply(d).reason.find("disturbance.x.amplitude_m = nan"), std::string::npos) << base.apply(d).reason;
  // The shared limits: a 50 m step on the 10 m cable (meant: 0.50), a frequency beyond Nyquist.
  d.disturbance = {core::DisturbanceKind::kStep, 50.0, 0.0, 0.0, 0.0};
  EXPECT_EQ(base.apply(d).reason, "disturbance.x.amplitude_m = 50: |A| must be < cable.length_m = 10 m (peak displacement)");
  d.disturbance = {core::DisturbanceKind::kSinusoid, 0.1, 1e12, 0.0, 0.0};
  EXPECT_NE(base.apply(d).reason.find("disturbance.x.angular_frequency_radps = 1e+12"), std::string::npos);
  EXPECT_EQ(base.model().disturbance().axis[0].kind, core::DisturbanceKind::kSinusoid);
  EXPECT_EQ(base.model().disturbance().axis[0].amplitude, 0.1);
}

TEST(BaseDynamic, HoversAgainstTheCableAndRejectsAForceStep) {
  core::Scenario s = paper();
  s.base.mode = core::BaseMode::kDynamic;
  s.base.disturbance = {};
  base_uav::BaseLogic<core::Planar> base(core::base_uav_params(s));
  tool_uav::ToolLogic<core::Planar> tool(core::tool_uav_params(s), core::ControllerKind::kEhgo);
  core::DisturbanceCommand push;
  push.command_id = 1;
  push.axis = 0;
  push.disturbance = {core::DisturbanceKind::kStep, 2.0, 0.0, 0.0, 1.0};  // 2 N from t = 1 s
  ASSERT_TRUE(base.apply(push).accepted);
  // A quasi-static cable: the force on the base is the catenary's for the current configuration.
  core::CableSample c;
  auto step = [&] {
    c.force_on_base_n = core::solve_catenary(base.sample().p_m, tool.sample().p_m, s.catenary()).force_on_base_n;
    base.advance(c, tool.sample());
  };
  double max_dev = 0.0;
  for (int k = 0; k < 1000; ++k) {
    max_dev = std::max(max_dev, base.sample().p_m.norm());
    step();
  }
  EXPECT_LT(max_dev, 1e-9);  // catenary force cancelled exactly: no drift before the push
  for (int k = 0; k < 15000; ++k) step();
  // SF hover with an uncancelled 2 N: steady offset F / (M K1) (the sign of an applied +x force).
  EXPECT_NEAR(base.sample().p_m.x(), 2.0 / (s.base.body.mass_kg * s.base.gains.k1), 2e-3);
}

// The planar base's telemetry (core::BaseTelemetry): the step it was computed at, the disturbance force d(t_k) of
// the push as commanded, and, in the hover before it, the thrust and commanded pitch that hold the base against its
// weight and the cable's pull (eq. 2 at rest: T (-sin beta, cos beta) = M g y - F_cable); the kinematic base
// reports zeros.
TEST(BaseDynamic, TelemetryIsTheHoverLawsThrustAndTheDisturbanceForce) {
  core::Scenario s = paper();
  s.base.mode = core::BaseMode::kDynamic;
  s.base.disturbance = {};
  base_uav::BaseLogic<core::Planar> base(core::base_uav_params(s));
  tool_uav::ToolLogic<core::Planar> tool(core::tool_uav_params(s), core::ControllerKind::kEhgo);
  core::DisturbanceCommand push;
  push.command_id = 1;
  push.axis = 0;
  push.disturbance = {core::DisturbanceKind::kStep, 2.0, 0.0, 0.0, 1.0};  // 2 N from t = 1 s
  ASSERT_TRUE(base.apply(push).accepted);
  core::CableSample c;
  const double dt = s.control_period_s;
  for (std::int64_t k = 0; k < 1500; ++k) {
    c.force_on_base_n = core::solve_catenary(base.sample().p_m, tool.sample().p_m, s.catenary()).force_on_base_n;
    base.advance(c, tool.sample());
    const core::BaseTelemetry& b = base.model().telemetry();
    ASSERT_EQ(b.step, k);
    ASSERT_EQ(b.t_s, s.clock().t_of(k));
    ASSERT_EQ(b.disturbance_force_n.x(), k * dt < 1.0 - 1e-12 ? 0.0 : 2.0) << k;
    ASSERT_EQ(b.disturbance_force_n.y(), 0.0);
    if (k < 900) {  // hovering in trim: the thrust carries the weight and the cable
      const core::Vec2 need = core::Vec2(0.0, s.base.body.mass_kg * s.gravity_mps2) - c.force_on_base_n;
      ASSERT_NEAR(b.thrust_n, need.norm(), 1e-9 * need.norm()) << k;
      ASSERT_NEAR(b.beta_c_rad, std::atan2(-need.x(), need.y()), 1e-9) << k;
      ASSERT_FALSE(b.tilt_clamped);
    }
  }
  base_uav::BaseLogic<core::Planar> kinematic(core::base_uav_params(paper()));
  kinematic.advance(c, tool.sample());
  EXPECT_EQ(kinematic.model().telemetry().step, 0);
  EXPECT_EQ(kinematic.model().telemetry().thrust_n, 0.0);
  EXPECT_EQ(kinematic.model().telemetry().disturbance_force_n, core::Vec2::Zero());
}

// Real-time fallback: with the cable simulator gone, the tool's plant holds the quasi-static catenary force.
TEST(ToolCatenaryFallback, EndForcesBalanceTheCableWeight) {
  const core::Scenario s = paper();
  tool_uav::ToolLogic<core::Planar> tool(core::tool_uav_params(s), core::ControllerKind::kEhgo);
  const core::CableSample c = tool.catenary_cable(core::Vec2(0.3, -0.2));
  // Static equilibrium of the whole cable: the two end forces on the vehicles add up to its weight.
  const double weight = s.cable.lambda_kgpm * s.cable.length_m * s.gravity_mps2;
  EXPECT_NEAR((c.force_on_tool_n + c.force_on_base_n).x(), 0.0, 1e-9 * weight);
  EXPECT_NEAR((c.force_on_tool_n + c.force_on_base_n).y(), -weight, 1e-9 * weight);
  EXPECT_EQ(c.status, core::CableStatus::kOk);
  EXPECT_EQ(c.step, 0);
  // Independent: the catenary solver at the same ends.
  const auto cat = core::solve_catenary(core::Vec2(0.3, -0.2), s.tool.initial_position_m, s.catenary());
  EXPECT_EQ(c.force_on_tool_n, cat.force_on_tool_n);
}

TEST(ToolCatenaryFallback, FlyingOnTheCatenaryAloneLeavesNothingToEstimate) {
  // The plant's cable force is exactly the catenary the controller cancels: sigma = (T - T^c)/M is zero at
  // every step, and the paper's trajectory is tracked at least as well as with the lumped-mass cable
  // (paper.yaml in process: EHGO max error 0.021 m, final 0.0061 m).
  const core::Scenario s = paper();
  tool_uav::ToolLogic<core::Planar> tool(core::tool_uav_params(s), core::ControllerKind::kEhgo);
  core::VehicleSample base;
  base.vehicle = core::VehicleId::kBase;
  double max_err = 0.0, last_err = 0.0;
  for (std::int64_t k = 0; k < s.steps(); ++k) {
    base.step = k;
    base.t_s = static_cast<double>(k) * s.control_period_s;
    base.p_m = s.base.hover_position_m;
    const core::CableSample c = tool.catenary_cable(base.p_m);
    const core::ToolTelemetry t = tool.advance(base, c);
    ASSERT_EQ(t.sigma_true_mps2, core::Vec2::Zero()) << "step " << k;
    last_err = (t.p_desired_m - tool.sample().p_m).norm();
    max_err = std::max(max_err, last_err);
  }
  EXPECT_LT(max_err, 0.021);
  EXPECT_LT(last_err, 0.0061);
}
