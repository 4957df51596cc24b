// The shared input limits (tandem/core/limits.hpp): each rule at, just inside and just beyond its limit, and
// the same rule reached through the scenario's validate().
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include "tandem/core/cable.hpp"
#include "tandem/core/limits.hpp"
#include "tandem/core/scenario.hpp"
#include "tandem/io/scenario_yaml.hpp"
#include "axis_disturbances.hpp"

using namespace tandem;
using core::AxisDisturbance;
using core::DisturbanceKind;

namespace {

core::Scenario paper() {
  std::ifstream f(std::string(TANDEM_SOURCE_DIR) + "/deploy/scenarios/paper.yaml");
  std::stringstream ss;
  ss << f.rdbuf();
  return io::parse_scenario(ss.str());
}

std::string validate_error(const core::Scenario& s) {
  try {
    core::validate(s);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

using tandem_test::sinusoid;
using tandem_test::step;

}  // namespace

TEST(Limits, KinematicAmplitudeBelowTheCableLength) {
  const core::CommandLimits lim = core::command_limits(paper());  // L = 10 m
  for (auto make : {+[](double a) { return step(a); }, +[](double a) { return sinusoid(a, 1.0); }}) {
    EXPECT_EQ(core::check_disturbance(make(9.999), "d", lim), "");
    EXPECT_EQ(core::check_disturbance(make(-9.999), "d", lim), "");
    EXPECT_EQ(core::check_disturbance(make(10.0), "d", lim),
              "d.amplitude_m = 10: |A| must be < cable.length_m = 10 m (peak displacement)");
    EXPECT_TRUE(has(core::check_disturbance(make(-10.001), "d", lim), "d.amplitude_m = -10.001"));
    EXPECT_TRUE(has(core::check_disturbance(make(50.0), "d", lim), "d.amplitude_m = 50"));
    EXPECT_TRUE(has(core::check_disturbance(make(1e5), "d", lim), "= 100000: |A| must be < cable.length_m"));
    EXPECT_EQ(core::check_disturbance(make(1e300), "d", lim),
              "d.amplitude_m = 1e+300: |A| must be < cable.length_m = 10 m (peak displacement)");
  }
  // Off: the amplitude does not act (but must still be a number).
  AxisDisturbance off = step(1e300);
  off.kind = DisturbanceKind::kOff;
  EXPECT_EQ(core::check_disturbance(off, "d", lim), "");
  off.amplitude = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(core::check_disturbance(off, "d", lim), "d.amplitude_m = nan: must be finite");
}

TEST(Limits, DynamicAmplitudeBelowTheBaseWeight) {
  core::Scenario s = paper();
  s.base.mode = core::BaseMode::kDynamic;
  const core::CommandLimits lim = core::command_limits(s);
  const double weight = s.base.body.mass_kg * s.gravity_mps2;  // 39.24 N
  EXPECT_EQ(core::check_disturbance(step(std::nextafter(weight, 0.0)), "d", lim), "");
  EXPECT_EQ(core::check_disturbance(step(-std::nextafter(weight, 0.0)), "d", lim), "");
  EXPECT_EQ(core::check_disturbance(step(weight), "d", lim),
            "d.amplitude_n = 39.24: |A| must be < the base's weight M g = 39.24 N");
  EXPECT_TRUE(has(core::check_disturbance(sinusoid(weight + 0.01, 1.0), "d", lim), "d.amplitude_n = 39.25"));
  // A force of 20 N is fine for the dynamic base although 20 m would not be for the kinematic one.
  EXPECT_EQ(core::check_disturbance(step(20.0), "d", lim), "");
}

TEST(Limits, FrequencyUpToNyquistOfTheControlRate) {
  const core::CommandLimits lim = core::command_limits(paper());  // T = 1 ms
  const double nyquist = M_PI / 0.001;
  EXPECT_EQ(core::check_disturbance(sinusoid(0.1, nyquist), "d", lim), "");
  EXPECT_EQ(core::check_disturbance(sinusoid(0.1, std::nextafter(nyquist, 0.0)), "d", lim), "");
  EXPECT_EQ(core::check_disturbance(sinusoid(0.1, std::nextafter(nyquist, 1e9)), "d", lim),
            "d.angular_frequency_radps = 3141.59: must be <= pi / control_period_s = 3141.59 rad/s (Nyquist)");
  EXPECT_TRUE(has(core::check_disturbance(sinusoid(0.1, 1e12), "d", lim), "d.angular_frequency_radps = 1e+12"));
  EXPECT_TRUE(has(core::check_disturbance(sinusoid(0.1, -1e-9), "d", lim), "must be >= 0"));
  // A step has no frequency.
  AxisDisturbance s = step(0.1);
  s.angular_frequency_radps = 1e12;
  EXPECT_EQ(core::check_disturbance(s, "d", lim), "");
}

TEST(Limits, PhaseAndStartTime) {
  const core::CommandLimits lim = core::command_limits(paper());
  EXPECT_EQ(core::check_disturbance(sinusoid(0.1, 1.0, 2.0 * M_PI), "d", lim), "");
  EXPECT_EQ(core::check_disturbance(sinusoid(0.1, 1.0, -2.0 * M_PI), "d", lim), "");
  EXPECT_EQ(core::check_disturbance(sinusoid(0.1, 1.0, 2.0 * M_PI + 1e-9), "d", lim),
            "d.phase_rad = 6.28319: |phase| must be <= 2 pi");
  AxisDisturbance d = step(0.1);
  d.start_s = core::limits::kMaxTimeS;
  EXPECT_EQ(core::check_disturbance(d, "d", lim), "");
  d.start_s = std::nextafter(core::limits::kMaxTimeS, 1e300);
  EXPECT_EQ(core::check_disturbance(d, "d", lim), "d.start_s = 1e+06: must be <= 1e+06 s");
  d.start_s = -1e-12;
  EXPECT_EQ(core::check_disturbance(d, "d", lim), "d.start_s = -1e-12: must be >= 0 and finite");
  d.start_s = 1e300;
  EXPECT_EQ(core::check_disturbance(d, "d", lim), "d.start_s = 1e+300: must be <= 1e+06 s");
}

TEST(Limits, WaypointPositionAndDuration) {
  const double T = 0.001;
  const double p_max = core::limits::kMaxAbsPositionM;
  EXPECT_EQ(core::check_waypoint({core::Vec2(p_max, -p_max), 1.0}, "w", T), "");
  EXPECT_EQ(core::check_waypoint({core::Vec2(std::nextafter(p_max, 1e300), 0.0), 1.0}, "w", T),
            "w.position_m[0] = 10000: |x| must be <= 10000 m");
  EXPECT_EQ(core::check_waypoint({core::Vec2(0.0, -1e300), 1.0}, "w", T), "w.position_m[1] = -1e+300: |x| must be <= 10000 m");
  EXPECT_EQ(core::check_waypoint({core::Vec2(0.0, std::nan("")), 1.0}, "w", T), "w.position_m[1] = nan: must be finite");
  EXPECT_EQ(core::check_waypoint({core::Vec2(1, 1), T}, "w", T), "");
  EXPECT_EQ(core::check_waypoint({core::Vec2(1, 1), std::nextafter(T, 0.0)}, "w", T),
            "w.duration_s = 0.001: must be >= control_period_s = 0.001 s");
  EXPECT_EQ(core::check_waypoint({core::Vec2(1, 1), 0.0}, "w", T), "w.duration_s = 0: must be > 0 and finite");
  EXPECT_EQ(core::check_waypoint({core::Vec2(1, 1), core::limits::kMaxTimeS}, "w", T), "");
  EXPECT_EQ(core::check_waypoint({core::Vec2(1, 1), std::nextafter(core::limits::kMaxTimeS, 1e300)}, "w", T),
            "w.duration_s = 1e+06: must be <= 1e+06 s");
  EXPECT_EQ(core::check_waypoint({core::Vec2(1, 1), 1e300}, "w", T), "w.duration_s = 1e+300: must be <= 1e+06 s");
}

TEST(Limits, SegmentsAsManyAsCableStateCarries) {
  core::CableParams p;
  p.segments = core::limits::kMaxCableSegments;
  EXPECT_NO_THROW(core::validate(p, "scenario.cable"));
  p.segments = core::limits::kMaxCableSegments + 1;
  try {
    core::validate(p, "scenario.cable");
    FAIL() << "257 segments accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "scenario.cable.segments = 257: must be <= 256 (CableState carries at most 257 nodes)");
  }
  for (int n : {300, 1000, 100000}) {
    p.segments = n;
    EXPECT_THROW(core::validate(p), std::invalid_argument) << n;
  }
}

TEST(Limits, SubstepPredictionIsTheCablesOwn) {
  for (int n : {1, 10, 77, 256}) {
    for (double ea : {1e3, 1e5, 1e7, 1e9}) {
      for (double zeta : {0.0, 0.5, 0.7, 3.0}) {
        core::CableParams p;
        p.segments = n;
        p.axial_stiffness_n = ea;
        p.damping_ratio = zeta;
        for (double dt : {1e-4, 1e-3, 1e-2}) {
          const double predicted = core::cable_substeps_needed(p, dt);
          if (predicted > 1e6) continue;  // beyond any limit; constructing it is fine, stepping is not
          EXPECT_EQ(predicted, core::LumpedMassCable(p).substeps(dt)) << n << " " << ea << " " << zeta << " " << dt;
        }
      }
    }
  }
}

TEST(Limits, SubstepsAtTheLimit) {
  const double T = 0.001;
  core::CableParams p;  // L = 10, lambda = 0.5, N = 10
  p.damping_ratio = 0.5;
  // The paper's cable: one sub-step, far below the limit.
  p.axial_stiffness_n = 1e5;
  EXPECT_EQ(core::cable_substeps_needed(p, T), 1.0);
  // Bisect the stiffness for the last one that needs at most the limit.
  double lo = 1e5, hi = 1e20;
  for (int i = 0; i < 200; ++i) {
    const double mid = std::sqrt(lo * hi);
    p.axial_stiffness_n = mid;
    (core::cable_substeps_needed(p, T) <= core::limits::kMaxCableSubsteps ? lo : hi) = mid;
  }
  p.axial_stiffness_n = lo;
  EXPECT_EQ(core::cable_substeps_needed(p, T), core::limits::kMaxCableSubsteps);
  EXPECT_EQ(core::check_cable_substeps(p, T, "scenario.cable"), "");
  p.axial_stiffness_n = hi;
  EXPECT_EQ(core::cable_substeps_needed(p, T), core::limits::kMaxCableSubsteps + 1.0);
  const std::string why = core::check_cable_substeps(p, T, "scenario.cable");
  EXPECT_TRUE(has(why, "scenario.cable.axial_stiffness_n = ")) << why;
  EXPECT_TRUE(has(why, "needs 10001 RK4 sub-steps per control step")) << why;
  EXPECT_TRUE(has(why, "the limit is 10000")) << why;
  // Absurd values: named, and no overflow into INT_MAX.
  p.axial_stiffness_n = 1e20;
  EXPECT_TRUE(has(core::check_cable_substeps(p, T, "c"), "c.axial_stiffness_n = 1e+20: needs 1.26269e+07 RK4"));
  p.axial_stiffness_n = 1e5;
  p.damping_ratio = 1e300;
  EXPECT_TRUE(has(core::check_cable_substeps(p, T, "c"), "c.damping_ratio = 1e+300: needs inf RK4"));
  p.damping_ratio = 1e4;
  EXPECT_TRUE(has(core::check_cable_substeps(p, T, "c"), "c.damping_ratio = 10000: needs"));
}

TEST(Limits, ScenarioDurationGivesAtLeastOneStep) {
  core::Scenario s = paper();
  s.duration_s = 0.0005;  // round(0.5) = 1 step
  EXPECT_EQ(validate_error(s), "");
  s.duration_s = 0.0004;
  EXPECT_EQ(validate_error(s),
            "scenario.duration_s = 0.0004: gives 0 control steps of control_period_s = 0.001 s; must give at least 1");
  s.duration_s = 1e6;  // 1e9 steps
  EXPECT_EQ(validate_error(s), "");
  s.duration_s = 1.0000001e6;
  EXPECT_TRUE(has(validate_error(s), "scenario.duration_s = 1e+06: gives more than 1e+09 control steps"));
}

TEST(Limits, ScenarioUsesTheSameRulesAsCommands) {
  core::Scenario s = paper();
  const core::CommandLimits lim = core::command_limits(s);
  s.base.disturbance.axis[0] = step(50.0);
  EXPECT_EQ(validate_error(s), core::check_disturbance(step(50.0), "scenario.base.disturbance.x", lim));
  s = paper();
  s.base.disturbance.axis[1] = sinusoid(0.1, 1e12);
  EXPECT_EQ(validate_error(s), core::check_disturbance(sinusoid(0.1, 1e12), "scenario.base.disturbance.y", lim));
  s = paper();
  s.tool.waypoints[0].duration_s = 1e300;
  EXPECT_EQ(validate_error(s), core::check_waypoint(s.tool.waypoints[0], "scenario.tool.waypoints[0]", 0.001));
  s = paper();
  s.cable.axial_stiffness_n = 1e20;
  EXPECT_EQ(validate_error(s), core::check_cable_substeps(core::cable_sim_params(s).model(), 0.001, "scenario.cable"));
  s = paper();
  s.tool.waypoints[0].p_m = core::Vec2(9.0, 3.0);  // 9.49 m from the base: inside L* = 9.5
  EXPECT_EQ(validate_error(s), "");
  s.tool.waypoints[0].p_m = core::Vec2(9.0, 3.1);  // 9.52 m
  EXPECT_EQ(validate_error(s),
            "scenario.tool.waypoints[0].position_m = 9.51893: distance to the base must be < guard.max_distance_m = 9.5 m");
}

TEST(Limits, MessagesPrintBoundedNumbers) {
  EXPECT_EQ(core::fmt_limited(1e300), "1e+300");
  EXPECT_EQ(core::fmt_limited(-1.0 / 3.0), "-0.333333");
  EXPECT_EQ(core::fmt_limited(0.1), "0.1");
  core::Scenario s = paper();
  s.duration_s = 1e300;
  EXPECT_LT(validate_error(s).size(), 120u) << validate_error(s);
}

// The states' one rule (core::check_state): a field is named as the sample and the IDL name it, a non-finite value
// anywhere is reported before any value out of range, and a value exactly at its bound is valid.
TEST(Limits, StateRefusalsNameTheFieldFiniteFirst) {
  const core::StateLimits lim;
  core::VehicleSample v;
  v.p_m = {1.0, 2.0};
  EXPECT_TRUE(core::check_state(v, lim).ok());
  v.v_mps.y() = lim.max_abs_velocity_mps;
  EXPECT_TRUE(core::check_state(v, lim).ok());
  v.v_mps.y() = std::nextafter(lim.max_abs_velocity_mps, 2e3);
  EXPECT_EQ(core::check_state(v, lim).why, "v_mps.y = 1000.0000000000001: beyond +-1000");
  v.omega_radps = std::numeric_limits<double>::quiet_NaN();
  const core::StateCheck nan = core::check_state(v, lim);
  EXPECT_EQ(nan.fault, core::StateCheck::Fault::kNonFinite);
  EXPECT_EQ(nan.why, "omega_radps = nan: not finite");

  core::CableSample c;
  c.nodes_m.assign(5, Eigen::Vector2d::Zero());
  c.nodes_m[3].y() = -2e4;
  EXPECT_EQ(core::check_state(c, lim).why, "nodes_m[3].y = -20000: beyond +-10000");
  c.force_on_tool_n.x() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(core::check_state(c, lim).why, "force_on_tool_n.x = inf: not finite");

  core::CableSample3 c3;
  c3.nodes_m.assign(4, Eigen::Vector3d::Zero());
  c3.nodes_m[2].z() = 1e5;
  EXPECT_EQ(core::check_state(c3, lim).why, "nodes_m[2].z = 1e+05: beyond +-10000");
  c3.nodes_m.assign(lim.max_cable_nodes + 1, Eigen::Vector3d::Zero());
  EXPECT_EQ(core::check_state(c3, lim).why,
            "nodes_m: " + std::to_string(lim.max_cable_nodes + 1) + " nodes: at most " +
                std::to_string(lim.max_cable_nodes));

  core::VehicleSample3 v3;
  EXPECT_TRUE(core::check_state(v3, lim).ok());
  v3.omega_radps.z() = -2e4;
  EXPECT_EQ(core::check_state(v3, lim).why, "omega_radps.z = -20000: beyond +-10000");
}
