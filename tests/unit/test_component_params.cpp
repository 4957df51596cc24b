// Per-component params: built from the scenario in one place, each checked by its own validate() with the
// scenario key in the message; one gravity; one clock; one check per command kind, in the logic as in the node.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "tandem/base_uav/base_logic.hpp"
#include "tandem/cable_sim/cable_logic.hpp"
#include "tandem/core/component_params.hpp"
#include "tandem/core/limits.hpp"
#include "tandem/core/scenario.hpp"
#include "tandem/core/sim_clock.hpp"
#include "tandem/io/scenario_yaml.hpp"
#include "tandem/tool_uav/tool_logic.hpp"

using namespace tandem;
using core::Vec2;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

core::Scenario paper() { return io::load_scenario(std::string(TANDEM_SOURCE_DIR) + "/deploy/scenarios/paper.yaml"); }

template <class P>
std::string error_of(const P& p) {
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// The message of validate() after `change`, which must start with `expected` (the key and its value).
template <class P>
void expect_refused(P p, const std::function<void(P&)>& change, const std::string& expected) {
  change(p);
  const std::string msg = error_of(p);
  EXPECT_EQ(msg.rfind(expected, 0), 0u) << "expected '" << expected << "...', got '" << msg << "'";
}

}  // namespace

// ---- SimClock ----

TEST(SimClock, TimeOfStepIsStepTimesPeriod) {
  // dt = 1/4 s is exact in binary, so every t_k = k/4 is exact.
  const core::SimClock quarter{0.25};
  EXPECT_EQ(quarter.t_of(0), 0.0);
  EXPECT_EQ(quarter.t_of(1), 0.25);
  EXPECT_EQ(quarter.t_of(7), 1.75);
  EXPECT_EQ(quarter.t_of(-4), -1.0);
  EXPECT_EQ(quarter.t_of(std::int64_t{1} << 52), std::ldexp(1.0, 50));
  // The paper's 1 kHz grid: 0.001 is not a binary fraction, yet the metrics window's ends t = 5 s and 10 s fall
  // exactly on steps 5000 and 10000 (one rounded product: 5000 * 0.001000000000000000021 rounds to 5).
  const core::SimClock khz{0.001};
  EXPECT_EQ(khz.t_of(5000), 5.0);
  EXPECT_EQ(khz.t_of(10000), 10.0);
  // One rounding of the exact product: within half an ulp of k * dt computed in long double.
  for (const std::int64_t k : {std::int64_t{1}, std::int64_t{3}, std::int64_t{999}, std::int64_t{123456789}}) {
    const long double exact = static_cast<long double>(k) * static_cast<long double>(khz.dt_s);
    const double t = khz.t_of(k);
    EXPECT_LE(std::fabs(static_cast<long double>(t) - exact),
              0.5L * static_cast<long double>(std::nextafter(t, kInf) - t)) << k;
  }
}

TEST(SimClock, EveryLogicStampsStepKWithTheClock) {
  const core::Scenario s = paper();
  base_uav::BaseLogic<core::Planar> base(core::base_uav_params(s));
  tool_uav::ToolLogic<core::Planar> tool(core::tool_uav_params(s), core::ControllerKind::kEhgo);
  cable_sim::CableLogic<core::Planar> cable(core::cable_sim_params(s));
  for (int k = 0; k < 1500; ++k) {
    const core::VehicleSample b = base.sample(), t = tool.sample();
    const core::CableSample c = cable.step(b, t);
    const core::ToolTelemetry tel = tool.advance(b, c);
    base.advance(c, t);
    const double t_k = static_cast<double>(k) * 0.001;  // paper.yaml: control_period_s = 0.001
    ASSERT_EQ(b.t_s, t_k);
    ASSERT_EQ(t.t_s, t_k);
    ASSERT_EQ(c.t_s, t_k);
    ASSERT_EQ(tel.t_s, t_k);
  }
  EXPECT_EQ(tool.catenary_cable(Vec2::Zero()).t_s, 1.5);
}

// ---- built from paper.yaml: every value as the file gives it ----

TEST(ComponentParams, FromThePaperScenarioCarryItsValues) {
  const core::Scenario s = paper();
  const core::BaseUavParams b = core::base_uav_params(s);
  const core::ToolUavParams t = core::tool_uav_params(s);
  const core::CableSimParams c = core::cable_sim_params(s);

  for (const core::SimClock& clock : {b.clock, t.clock, c.clock}) EXPECT_EQ(clock.dt_s, 0.001);
  for (const double g : {b.gravity_mps2, t.gravity_mps2, c.gravity_mps2}) EXPECT_EQ(g, 9.81);

  // paper.yaml's tool section
  EXPECT_EQ(t.body.mass_kg, 1.5);
  EXPECT_EQ(t.body.inertia_kgm2, 0.03);
  EXPECT_EQ(t.initial_position_m, Vec2(5.0, 0.0));
  EXPECT_EQ(t.gains.k1, 4.0);
  EXPECT_EQ(t.gains.k2, 4.0);
  EXPECT_EQ(t.gains.k3, 400.0);
  EXPECT_EQ(t.gains.k4, 40.0);
  EXPECT_EQ(t.ehgo.epsilon_s, 0.01);
  EXPECT_EQ(t.ehgo.rho1, 3.0);
  EXPECT_EQ(t.ehgo.rho2, 3.0);
  EXPECT_EQ(t.ehgo.rho3, 1.0);
  EXPECT_EQ(t.ehgo.max_velocity_error_mps, 10.0);
  EXPECT_EQ(t.ehgo.max_sigma_mps2, 30.0);
  EXPECT_EQ(t.ehgo.max_beta_rate_error_radps, 20.0);
  EXPECT_EQ(t.ehgo.max_sigma_beta_radps2, 2000.0);
  ASSERT_EQ(t.waypoints.size(), 1u);
  EXPECT_EQ(t.waypoints[0].p_m, Vec2(7.0, 2.0));
  EXPECT_EQ(t.waypoints[0].duration_s, 5.0);
  EXPECT_EQ(t.guard.max_distance_m, 9.5);
  EXPECT_EQ(t.guard.tilt_margin_rad, 0.2);
  EXPECT_EQ(t.cable_length_m, 10.0);
  EXPECT_EQ(t.cable_lambda_kgpm, 0.5);
  // The base at t = 0: hover (0, 0) + 0.1 sin(1 * 0 + 0) on both axes.
  EXPECT_EQ(t.initial_base_position_m, Vec2(0.0, 0.0));

  // base section
  EXPECT_EQ(b.mode, core::BaseMode::kKinematic);
  EXPECT_EQ(b.hover_position_m, Vec2(0.0, 0.0));
  EXPECT_EQ(b.tilt_margin_rad, 0.2);
  for (const auto& axis : b.disturbance.axis) {
    EXPECT_EQ(axis.kind, core::DisturbanceKind::kSinusoid);
    EXPECT_EQ(axis.amplitude, 0.1);
    EXPECT_EQ(axis.angular_frequency_radps, 1.0);
    EXPECT_EQ(axis.phase_rad, 0.0);
    EXPECT_EQ(axis.start_s, 0.0);
  }
  EXPECT_EQ(b.cable_length_m, 10.0);
  EXPECT_EQ(b.cable_lambda_kgpm, 0.5);
  EXPECT_EQ(b.initial_tool_position_m, Vec2(5.0, 0.0));
  EXPECT_EQ(b.initial_position_m(), Vec2(0.0, 0.0));
  // The kinematic base's mass and gains are the scenario's defaults (paper.yaml does not give them).
  EXPECT_EQ(b.body.mass_kg, s.base.body.mass_kg);
  EXPECT_EQ(b.body.inertia_kgm2, s.base.body.inertia_kgm2);
  EXPECT_EQ(b.gains.k1, s.base.gains.k1);

  // cable section
  EXPECT_EQ(c.cable.length_m, 10.0);
  EXPECT_EQ(c.cable.lambda_kgpm, 0.5);
  EXPECT_EQ(c.cable.segments, 10);
  EXPECT_EQ(c.cable.axial_stiffness_n, 1.0e5);
  EXPECT_EQ(c.cable.damping_ratio, 0.5);
  EXPECT_EQ(c.initial_base_position_m, Vec2(0.0, 0.0));
  EXPECT_EQ(c.initial_tool_position_m, Vec2(5.0, 0.0));

  // The models' parameters derived from them.
  const core::ControllerParams cp = t.controller();
  EXPECT_EQ(cp.mass_kg, 1.5);
  EXPECT_EQ(cp.inertia_kgm2, 0.03);
  EXPECT_EQ(cp.g_mps2, 9.81);
  EXPECT_EQ(cp.period_s, 0.001);
  EXPECT_EQ(cp.max_tilt_rad, M_PI / 2.0 - 0.2);
  EXPECT_EQ(cp.ehgo.epsilon_s, 0.01);
  const core::CableParams m = c.model();
  EXPECT_EQ(m.segments, 10);
  EXPECT_EQ(m.damping_ratio, 0.5);
  const core::CommandLimits lim = b.command_limits();
  EXPECT_FALSE(lim.dynamic_base);
  EXPECT_EQ(lim.cable_length_m, 10.0);
  EXPECT_EQ(lim.control_period_s, 0.001);

  EXPECT_EQ(error_of(b), "");
  EXPECT_EQ(error_of(t), "");
  EXPECT_EQ(error_of(c), "");
}

TEST(ComponentParams, TheBaseStartsWhereItsDisturbanceIsAtTimeZero) {
  core::Scenario s = paper();
  s.base.hover_position_m = Vec2(0.5, -0.25);
  s.base.disturbance.axis[0].phase_rad = M_PI / 2.0;  // 0.1 sin(pi/2) = 0.1
  s.base.disturbance.axis[1] = {core::DisturbanceKind::kStep, 0.3, 0.0, 0.0, 0.0};
  const Vec2 expected(0.5 + 0.1, -0.25 + 0.3);
  EXPECT_EQ(core::base_uav_params(s).initial_position_m(), expected);
  EXPECT_EQ(core::tool_uav_params(s).initial_base_position_m, expected);
  EXPECT_EQ(core::cable_sim_params(s).initial_base_position_m, expected);
  // The dynamic base starts at its hover point (its disturbance is a force).
  s.base.mode = core::BaseMode::kDynamic;
  s.base.disturbance = {};
  EXPECT_EQ(core::tool_uav_params(s).initial_base_position_m, Vec2(0.5, -0.25));
}

TEST(ComponentParams, OneGravityReachesEveryModel) {
  core::Scenario s = paper();
  s.gravity_mps2 = 1.62;  // the Moon's
  const core::BaseUavParams b = core::base_uav_params(s);
  const core::ToolUavParams t = core::tool_uav_params(s);
  const core::CableSimParams c = core::cable_sim_params(s);
  EXPECT_EQ(b.uav().g_mps2, 1.62);
  EXPECT_EQ(b.catenary().g_mps2, 1.62);
  EXPECT_EQ(b.hover_controller().g_mps2, 1.62);
  EXPECT_EQ(b.command_limits().base_weight_n, s.base.body.mass_kg * 1.62);
  EXPECT_EQ(t.uav().g_mps2, 1.62);
  EXPECT_EQ(t.catenary().g_mps2, 1.62);
  EXPECT_EQ(t.controller().g_mps2, 1.62);
  EXPECT_EQ(t.guard_context(Vec2::Zero()).g_mps2, 1.62);
  EXPECT_EQ(c.model().g_mps2, 1.62);
  EXPECT_EQ(s.catenary().g_mps2, 1.62);
}

// ---- validate(): the first bad value, named by its scenario key ----

TEST(ComponentParams, ToolRefusesABadValueNamingItsKey) {
  const core::ToolUavParams ok = core::tool_uav_params(paper());
  using P = core::ToolUavParams;
  expect_refused<P>(ok, [](P& p) { p.body.mass_kg = -1.0; }, "scenario.tool.mass_kg = -1: must be > 0 and finite");
  expect_refused<P>(ok, [](P& p) { p.body.inertia_kgm2 = kNaN; }, "scenario.tool.inertia_kgm2 = nan");
  expect_refused<P>(ok, [](P& p) { p.gravity_mps2 = 0.0; }, "scenario.g_mps2 = 0: must be > 0");
  expect_refused<P>(ok, [](P& p) { p.clock.dt_s = 0.2; }, "scenario.control_period_s = 0.2: must be <= 0.1");
  expect_refused<P>(ok, [](P& p) { p.clock.dt_s = -1e-3; }, "scenario.control_period_s = -0.001");
  expect_refused<P>(ok, [](P& p) { p.gains.k3 = 0.0; }, "scenario.tool.gains.k3_per_s2 = 0");
  expect_refused<P>(ok, [](P& p) { p.ehgo.epsilon_s = -1.0; }, "scenario.tool.ehgo.epsilon_s = -1");
  expect_refused<P>(ok, [](P& p) { p.guard.max_distance_m = 10.0; },
                    "scenario.guard.max_distance_m = 10: must be < cable.length_m");
  expect_refused<P>(ok, [](P& p) { p.guard.tilt_margin_rad = 2.0; }, "scenario.guard.tilt_margin_rad = 2: must be < pi/2");
  expect_refused<P>(ok, [](P& p) { p.cable_lambda_kgpm = 0.0; }, "scenario.cable.lambda_kgpm = 0");
  expect_refused<P>(ok, [](P& p) { p.initial_position_m.y() = kInf; }, "scenario.tool.initial_position_m[1] = inf");
  expect_refused<P>(ok, [](P& p) { p.initial_position_m = Vec2(9.5, 0.0); },
                    "scenario.tool.initial_position_m = 9.5: distance to the base must be < guard.max_distance_m");
  expect_refused<P>(ok, [](P& p) { p.waypoints[0].duration_s = 0.0; }, "scenario.tool.waypoints[0].duration_s = 0");
  expect_refused<P>(ok, [](P& p) { p.waypoints.assign(core::limits::kMaxWaypoints + 1, {Vec2(6.0, 0.0), 1.0}); },
                    "scenario.tool.waypoints = 65: at most 64 waypoints");
  expect_refused<P>(ok, [](P& p) { p.waypoints[0] = {Vec2(3.0, 0.0), 0.2}; }, "scenario.tool.waypoints: segment to (3, 0)");
  // The logic refuses what validate() refuses, with the same message.
  P bad = ok;
  bad.body.mass_kg = -1.0;
  try {
    tool_uav::ToolLogic<core::Planar> tool(bad, core::ControllerKind::kEhgo);
    ADD_FAILURE() << "accepted a negative mass";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), error_of(bad));
  }
}

TEST(ComponentParams, BaseRefusesABadValueNamingItsKey) {
  const core::BaseUavParams ok = core::base_uav_params(paper());
  using P = core::BaseUavParams;
  expect_refused<P>(ok, [](P& p) { p.body.mass_kg = -1.0; }, "scenario.base.mass_kg = -1: must be > 0 and finite");
  expect_refused<P>(ok, [](P& p) { p.gains.k1 = kInf; }, "scenario.base.gains.k1_per_s2 = inf");
  expect_refused<P>(ok, [](P& p) { p.hover_position_m.x() = 2e4; },
                    "scenario.base.hover_position_m[0] = 20000: |x| must be <= 10000 m");
  expect_refused<P>(ok, [](P& p) { p.gravity_mps2 = kNaN; }, "scenario.g_mps2 = nan");
  expect_refused<P>(ok, [](P& p) { p.clock.dt_s = 0.0; }, "scenario.control_period_s = 0");
  expect_refused<P>(ok, [](P& p) { p.tilt_margin_rad = 0.0; }, "scenario.guard.tilt_margin_rad = 0");
  expect_refused<P>(ok, [](P& p) { p.cable_length_m = -1.0; }, "scenario.cable.length_m = -1");
  expect_refused<P>(ok, [](P& p) { p.disturbance.axis[1].amplitude = 50.0; },
                    "scenario.base.disturbance.y.amplitude_m = 50: |A| must be < cable.length_m = 10 m");
  P bad = ok;
  bad.disturbance.axis[0].start_s = -1.0;
  EXPECT_THROW(base_uav::BaseLogic<core::Planar>{bad}, std::invalid_argument);
}

TEST(ComponentParams, CableRefusesABadValueNamingItsKey) {
  const core::CableSimParams ok = core::cable_sim_params(paper());
  using P = core::CableSimParams;
  expect_refused<P>(ok, [](P& p) { p.cable.length_m = -1.0; }, "scenario.cable.length_m = -1: must be > 0 and finite");
  expect_refused<P>(ok, [](P& p) { p.cable.segments = 0; }, "scenario.cable.segments = 0");
  expect_refused<P>(ok, [](P& p) { p.cable.segments = core::limits::kMaxCableSegments + 1; },
                    "scenario.cable.segments = 257: must be <= 256");
  expect_refused<P>(ok, [](P& p) { p.cable.axial_stiffness_n = kInf; },
                    "scenario.cable.axial_stiffness_n = inf: must be finite for the dynamic cable");
  expect_refused<P>(ok, [](P& p) { p.cable.axial_stiffness_n = 1e15; }, "scenario.cable.axial_stiffness_n = 1e+15: needs");
  expect_refused<P>(ok, [](P& p) { p.cable.damping_ratio = -0.1; }, "scenario.cable.damping_ratio = -0.1");
  expect_refused<P>(ok, [](P& p) { p.gravity_mps2 = -9.81; }, "scenario.g_mps2 = -9.81");
  expect_refused<P>(ok, [](P& p) { p.clock.dt_s = kInf; }, "scenario.control_period_s = inf");
  expect_refused<P>(ok, [](P& p) { p.initial_tool_position_m.x() = kNaN; }, "scenario.tool.initial_position_m[0] = nan");
  P bad = ok;
  bad.cable.segments = 0;
  EXPECT_THROW(cable_sim::CableLogic<core::Planar>{bad}, std::invalid_argument);
}

TEST(ComponentParams, TheScenarioRefusesWithTheParamsMessage) {
  // validate(Scenario) is the params' validate(): the same message from the file as from the params.
  core::Scenario s = paper();
  s.tool.body.mass_kg = -1.0;
  core::ToolUavParams t = core::tool_uav_params(paper());
  t.body.mass_kg = -1.0;
  try {
    core::validate(s);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), error_of(t));
  }
}

// ---- one check per command kind: the logic refuses exactly what core::check_command refuses ----

TEST(CommandCheck, TheToolRefusesWithTheCoreCheck) {
  const core::Scenario s = paper();
  tool_uav::ToolLogic<core::Planar> tool(core::tool_uav_params(s), core::ControllerKind::kEhgo);
  core::TrajectoryCommand ok;
  ok.command_id = 1;
  ok.waypoints = {{Vec2(6.0, 3.0), 2.0}};
  std::vector<core::TrajectoryCommand> bad(5, ok);
  bad[0].command_id = 0;
  bad[1].waypoints.clear();
  bad[2].waypoints.assign(core::limits::kMaxWaypoints + 1, {Vec2(6.0, 3.0), 2.0});
  bad[3].waypoints[0].p_m.x() = kNaN;
  bad[4].hold = true;  // hold ignores the waypoints, but they must still be valid ones
  bad[4].waypoints[0].duration_s = 1e-4;
  const std::string expected[] = {"command_id = 0: must be > 0", "no waypoint given", "waypoints: 65 given, at most 64",
                                  "waypoints[0].position_m[0] = nan: must be finite",
                                  "waypoints[0].duration_s = 0.0001: must be >= control_period_s = 0.001 s"};
  for (std::size_t i = 0; i < bad.size(); ++i) {
    EXPECT_EQ(core::check_command(bad[i], s.control_period_s), expected[i]);
    const core::CommandResult r = tool.apply(bad[i], Vec2::Zero());
    EXPECT_FALSE(r.accepted) << i;
    EXPECT_EQ(r.reason, expected[i]);
  }
  EXPECT_EQ(tool.trajectory().segments().size(), 1u);  // nothing appended, nothing dropped
  EXPECT_EQ(core::check_command(ok, s.control_period_s), "");
  EXPECT_TRUE(tool.apply(ok, Vec2::Zero()).accepted);
}

TEST(CommandCheck, TheBaseRefusesWithTheCoreCheck) {
  const core::Scenario s = paper();
  base_uav::BaseLogic<core::Planar> base(core::base_uav_params(s));
  core::DisturbanceCommand ok;
  ok.command_id = 7;
  ok.axis = 1;
  ok.disturbance = {core::DisturbanceKind::kStep, 0.3, 0.0, 0.0, 2.0};
  std::vector<core::DisturbanceCommand> bad(3, ok);
  bad[0].command_id = 0;
  bad[1].axis = 2;
  bad[2].disturbance.amplitude = 50.0;
  const std::string expected[] = {"command_id = 0: must be > 0", "axis = 2: must be 0 (x) or 1 (y) in a dimension: 2 run (2 is z, a dimension: 3 axis)",
                                  "disturbance.y.amplitude_m = 50: |A| must be < cable.length_m = 10 m (peak displacement)"};
  const core::CommandLimits lim = core::command_limits(s);
  for (std::size_t i = 0; i < bad.size(); ++i) {
    EXPECT_EQ(core::check_command(bad[i], lim), expected[i]);
    EXPECT_EQ(base.apply(bad[i]).reason, expected[i]);
  }
  EXPECT_EQ(base.model().disturbance().axis[1].kind, core::DisturbanceKind::kSinusoid);  // unchanged
  EXPECT_TRUE(base.apply(ok).accepted);
  EXPECT_EQ(base.model().disturbance().axis[1].kind, core::DisturbanceKind::kStep);
}
