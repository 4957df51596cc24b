// Expansion against the base scenario: counts, order, values, and the loader's refusals naming the entry.
#include <gtest/gtest.h>

#include <set>

#include "sweep_test_util.hpp"
#include "tandem/io/scenario_yaml.hpp"
#include "tandem/sweep/plan.hpp"

using namespace tandem;
using namespace tandem::sweep;
using tandem::sweep_test::SweepDir;
namespace sweep_test = tandem::sweep_test;

namespace {

std::string plan_refusal(const SweepDir& d, const std::string& body) {
  try {
    SweepPlan p(load_sweep(d.sweep(body)));
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted:\n" << body;
  return "";
}

}  // namespace

TEST(SweepPlan, GridTimesDrawsInRowMajorOrder) {
  SweepDir d;
  const SweepPlan p(load_sweep(d.sweep(
      "grid:\n  tool.ehgo.epsilon_s: [0.01, 0.005, 0.003]\n  tool.controller: [sf, ehgo]\n"
      "monte_carlo: {runs: 4, seed: 7, vary: {tool.mass_kg: {uniform: [1.2, 1.8]}}}\n")));
  EXPECT_EQ(p.total_runs(), 24);
  EXPECT_EQ(p.value_columns(), (std::vector<std::string>{"tool.ehgo.epsilon_s", "tool.controller", "tool.mass_kg"}));
  // run = point * 4 + draw; point: epsilon slowest, controller fastest.
  const auto v = p.values(2 * 4 + 3);  // point 2 = (0.005, sf), draw 3
  EXPECT_EQ(v[0].text, "0.005");
  EXPECT_EQ(v[1].text, "sf");
  EXPECT_EQ(p.values(5 * 4)[0].text, "0.003");
  EXPECT_EQ(p.values(5 * 4)[1].text, "ehgo");
  // Draw j is the same at every grid point (paired runs), and differs between draws.
  std::set<std::string> draws;
  for (std::int64_t j = 0; j < 4; ++j) {
    draws.insert(p.values(j)[2].text);
    for (std::int64_t point = 1; point < 6; ++point) EXPECT_EQ(p.values(point * 4 + j)[2].text, p.values(j)[2].text);
  }
  EXPECT_EQ(draws.size(), 4u);
  EXPECT_THROW(p.values(24), std::out_of_range);
}

TEST(SweepPlan, DrawsDoNotDependOnTheRunCountOrOtherKeys) {
  SweepDir d;
  const SweepPlan a(load_sweep(d.sweep("monte_carlo: {runs: 10, seed: 3, vary: {tool.mass_kg: {uniform: [1.2, 1.8]}}}\n", "a.yaml")));
  const SweepPlan b(load_sweep(d.sweep(
      "grid:\n  tool.controller: [sf, ehgo]\n"
      "monte_carlo: {runs: 500, seed: 3, vary: {cable.lambda_kgpm: {uniform: [0.4, 0.6]}, tool.mass_kg: {uniform: [1.2, 1.8]}}}\n",
      "b.yaml")));
  for (std::int64_t j = 0; j < 10; ++j) EXPECT_EQ(a.values(j)[0].text, b.values(500 + j)[2].text) << j;
}

TEST(SweepPlan, RunScenariosCarryTheirValues) {
  SweepDir d;
  const SweepPlan p(load_sweep(d.sweep(
      "set:\n  tool.waypoints[0].duration_s: 4\n"  // block form: in a flow mapping '[' would open a list
      "grid:\n  cable.length_m: [9.6, 12]\n  metrics.window_s: [[1, 2], [3, 4]]\ncontrollers: [sf]\n")));
  EXPECT_EQ(p.value_columns().back(), "tool.controller");
  std::string why;
  const auto s = p.scenario(3, &why);  // length 12, window [3, 4], sf
  ASSERT_TRUE(s) << why;
  EXPECT_EQ(s->cable.length_m, 12.0);
  EXPECT_EQ(s->metrics.window_start_s, 3.0);
  EXPECT_EQ(s->tool.controller, core::ControllerKind::kStateFeedback);
  EXPECT_EQ(s->tool.waypoints[0].duration_s, 4.0);
  EXPECT_EQ(p.values(3)[1].text, "[3, 4]");
  EXPECT_EQ(p.window_column(), "rms_error_window_m");
  // Apart from its values, the run's scenario is the base file's, parameter for parameter.
  core::Scenario base = io::load_scenario(d.path() / "paper.yaml");
  base.cable.length_m = 12.0;
  base.metrics.window_start_s = 3.0;
  base.metrics.window_end_s = 4.0;
  base.tool.controller = s->tool.controller;
  base.tool.waypoints[0].duration_s = 4.0;
  EXPECT_EQ(io::scenario_to_json(*s), io::scenario_to_json(base));
}

TEST(SweepPlan, AnAxisWithKeysSetsEachOfThem) {
  SweepDir d;
  const SweepPlan p(load_sweep(d.sweep(
      "grid:\n  disturbance_m:\n    keys: [base.disturbance.x.amplitude_m, base.disturbance.y.amplitude_m]\n"
      "    from: 0\n    to: 0.3\n    steps: 4\n")));
  EXPECT_EQ(p.value_columns(), (std::vector<std::string>{"disturbance_m", "tool.controller"}));
  std::string why;
  const auto s = p.scenario(3, &why);
  ASSERT_TRUE(s) << why;
  EXPECT_EQ(s->base.disturbance.axis[0].amplitude, 0.3);
  EXPECT_EQ(s->base.disturbance.axis[1].amplitude, 0.3);
  EXPECT_EQ(p.values(1)[0].text, "0.1");
  // One of its keys not valid in this (planar) scenario: refused from the key table before any value is loaded,
  // naming the axis and the key as the sweep writes it.
  EXPECT_EQ(plan_refusal(d, "grid:\n  d:\n    keys: [base.disturbance.x.amplitude_m, base.disturbance.z.amplitude_m]\n"
                            "    values: [0.1]\n"),
            (d.path() / "s.yaml").string() +
                ": grid axis 'd': scenario.base.disturbance.z.amplitude_m: not a key of a dimension: 2 scenario (a sweep "
                "is over one dimension, its base scenario's)");
  EXPECT_EQ(plan_refusal(d, "set: {tool.max_thrust_n: 60}\ngrid:\n  cable.length_m: [10]\n"),
            (d.path() / "s.yaml").string() +
                ": set 'tool.max_thrust_n': scenario.tool.max_thrust_n: not a key of a dimension: 2 scenario (a sweep "
                "is over one dimension, its base scenario's)");
}

TEST(SweepPlan, TheControllerColumnIsTheBaseScenarioOneWhenNotSwept) {
  SweepDir d;
  const SweepPlan p(load_sweep(d.sweep("grid:\n  cable.length_m: [10, 11]\n")));
  EXPECT_EQ(p.value_columns(), (std::vector<std::string>{"cable.length_m", "tool.controller"}));
  EXPECT_EQ(p.values(1)[1].text, "ehgo");
  EXPECT_EQ(p.window_column(), "rms_error_5_10_m");
}

TEST(SweepPlan, AKeyTheLoaderDoesNotKnowIsRefusedNamingTheAxis) {
  SweepDir d;
  EXPECT_EQ(plan_refusal(d, "grid:\n  tool.mas_kg: [1.5, 1.6]\n"),
            (d.path() / "s.yaml").string() + ": grid axis 'tool.mas_kg': scenario.tool.mas_kg: unknown key");
  EXPECT_EQ(plan_refusal(d, "monte_carlo: {runs: 3, seed: 1, vary: {cable.lenght_m: {uniform: [9, 11]}}}\n"),
            (d.path() / "s.yaml").string() +
                ": monte_carlo.vary 'cable.lenght_m': scenario.cable.lenght_m: unknown key");
  EXPECT_EQ(plan_refusal(d, "controllers: [sf, pid]\n"),
            (d.path() / "s.yaml").string() + ": controllers: value 'pid': scenario.tool.controller = 'pid': must be sf or ehgo");
  EXPECT_EQ(plan_refusal(d, "set: {tool.inertia: 1}\ngrid:\n  cable.length_m: [10]\n"),
            (d.path() / "s.yaml").string() + ": set 'tool.inertia': scenario.tool.inertia: unknown key");
  // From the key table alone: with no base scenario file, before any tree is built.
  const SweepSpec spec = parse_sweep("scenario: none.yaml\ngrid:\n  tool.waypoints[0].speed_mps: [1]\n", "dir/s.yaml");
  try {
    check_scenario_keys(spec, 3);
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "dir/s.yaml: grid axis 'tool.waypoints[0].speed_mps': scenario.tool.waypoints[0].speed_mps: unknown key");
  }
  // Sections, list and point elements of the dimension's keys pass; a 3-D key passes a 3-D base only.
  const SweepSpec fine = parse_sweep(
      "scenario: none.yaml\nset: {tool.ehgo: {epsilon_s: 0.02}, base.hover_yaw_rad: 0.1}\n"
      "grid:\n  tool.waypoints[0].position_m[1]: [1, 2]\n  base.disturbance.z.amplitude_m: [0.1]\n",
      "dir/s.yaml");
  EXPECT_NO_THROW(check_scenario_keys(fine, 3));
  EXPECT_THROW(check_scenario_keys(fine, 2), std::invalid_argument);
}

TEST(SweepPlan, AValueTheLoaderRefusesStopsTheSweepNamingIt) {
  SweepDir d;
  const std::string file = (d.path() / "s.yaml").string();
  EXPECT_EQ(plan_refusal(d, "grid:\n  tool.mass_kg: [1.5, -1]\n"),
            file + ": grid axis 'tool.mass_kg': value '-1': scenario.tool.mass_kg = -1: must be > 0 and finite");
  // A distribution whose range reaches a value the loader refuses: its bound is named.
  EXPECT_EQ(plan_refusal(d, "monte_carlo: {runs: 3, seed: 1, vary: {tool.mass_kg: {uniform: [-0.1, 1.8]}}}\n"),
            file + ": monte_carlo.vary 'tool.mass_kg': lower bound '-0.1': scenario.tool.mass_kg = -0.1: must be > 0 and finite");
  EXPECT_EQ(plan_refusal(d, "monte_carlo: {runs: 3, seed: 1, vary: {tool.mass_kg: {normal: {mean: 1.5, std: 1, min: -1, max: 3}}}}\n"),
            file + ": monte_carlo.vary 'tool.mass_kg': min '-1': scenario.tool.mass_kg = -1: must be > 0 and finite");
  EXPECT_EQ(plan_refusal(d, "grid:\n  cable.length_m.x: [1]\n"),
            file + ": grid axis 'cable.length_m.x': 'cable.length_m' is not a section (a mapping): it has no key 'x'");
}

TEST(SweepPlan, ABaseScenarioTheLoaderRefusesIsNamed) {
  SweepDir d;
  sweep_test::write_file(d.path() / "bad.yaml", "name: x\ncable: {length_m: -1}\n");
  sweep_test::write_file(d.path() / "s.yaml", "scenario: bad.yaml\ngrid:\n  tool.mass_kg: [1.5]\n");
  try {
    SweepPlan p(load_sweep(d.path() / "s.yaml"));
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), (d.path() / "s.yaml").string() + ": scenario: " + (d.path() / "bad.yaml").string() +
                                         ": scenario.cable.length_m = -1: must be > 0 and finite");
  }
  sweep_test::write_file(d.path() / "s.yaml", "scenario: none.yaml\ngrid:\n  tool.mass_kg: [1.5]\n");
  EXPECT_THROW(SweepPlan(load_sweep(d.path() / "s.yaml")), std::runtime_error);
}

TEST(SweepPlan, ACombinationTheChecksRefuseIsARefusedRun) {
  // Each value passes alone with the base (guard 9.5 m, waypoint (7, 2) 7.28 m from the base), but together a
  // guard of 7.5 m and the waypoint moved to (7.5, 2.5), 7.91 m away, are refused by the domain guard's check.
  SweepDir d;
  const SweepPlan p(load_sweep(d.sweep(
      "grid:\n  guard.max_distance_m: [9.5, 7.5]\n  tool.waypoints[0].position_m: [[7, 2], [7.5, 2.5]]\n")));
  std::string why;
  EXPECT_TRUE(p.scenario(0, &why)) << why;
  EXPECT_TRUE(p.scenario(2, &why)) << why;  // 7.5 with (7, 2): 7.28 m < 7.5
  EXPECT_FALSE(p.scenario(3, &why));          // 7.5 with (7.5, 2.5): 7.9 m
  EXPECT_EQ(why.rfind("scenario.tool.waypoints[0].position_m = 7.90569: distance to the base must be < "
                      "guard.max_distance_m = 7.5 m", 0), 0u) << why;
}

TEST(SweepPlan, TheHashIdentifiesTheSweep) {
  SweepDir d;
  const std::string h1 = SweepPlan(load_sweep(d.sweep("grid:\n  cable.length_m: [10, 11]\n"))).sweep_hash();
  EXPECT_EQ(SweepPlan(load_sweep(d.sweep("grid:\n  cable.length_m: [10, 11]   # a comment\n"))).sweep_hash(), h1);
  EXPECT_NE(SweepPlan(load_sweep(d.sweep("grid:\n  cable.length_m: [10, 12]\n"))).sweep_hash(), h1);
  EXPECT_NE(SweepPlan(load_sweep(d.sweep("grid:\n  cable.length_m: [10, 11]\nlimits: {max_error_m: 2}\n"))).sweep_hash(), h1);
  // The base scenario is part of it: the same sweep file over an edited scenario is another sweep.
  sweep_test::write_file(d.path() / "paper.yaml",
                         std::regex_replace(sweep_test::read_file(d.path() / "paper.yaml"), std::regex("mass_kg: 1.5"), "mass_kg: 1.6"));
  EXPECT_NE(SweepPlan(load_sweep(d.sweep("grid:\n  cable.length_m: [10, 11]\n"))).sweep_hash(), h1);
}

// The model-error study as committed: its keys are the loader's, each run's controller believes the drawn values and
// the plant keeps paper.yaml's.
TEST(SweepPlan, TheModelErrorStudyVariesWhatTheControllerBelieves) {
  const SweepPlan p(load_sweep(std::string(TANDEM_SOURCE_DIR) + "/deploy/sweeps/model_error.yaml"));
  EXPECT_EQ(p.total_runs(), 1000);
  EXPECT_EQ(p.value_columns(),
            (std::vector<std::string>{"tool.controller", "tool.controller_model.mass_kg", "tool.controller_model.inertia_kgm2",
                                      "tool.controller_model.cable_lambda_kgpm"}));
  for (const std::int64_t run : {std::int64_t{0}, std::int64_t{321}, std::int64_t{999}}) {
    std::string refusal;
    const std::optional<core::Scenario> s = p.scenario(run, &refusal);
    ASSERT_TRUE(s) << refusal;
    const auto v = p.values(run);
    const core::ControllerModel m = core::tool_controller_model(*s);
    EXPECT_EQ(m.mass_kg, v[1].number.value());
    EXPECT_EQ(m.inertia_kgm2, v[2].number.value());
    EXPECT_EQ(m.cable_lambda_kgpm, v[3].number.value());
    EXPECT_EQ(m.cable_length_m, 10.0);  // not varied: the plant's
    EXPECT_GE(m.mass_kg, 1.2);
    EXPECT_LE(m.mass_kg, 1.8);
    EXPECT_EQ(s->tool.body.mass_kg, 1.5);
    EXPECT_EQ(s->cable.lambda_kgpm, 0.5);
  }
}
