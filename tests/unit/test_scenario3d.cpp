// Scenario files with dimension: 3: the 3-D keys load as written (the dynamic base's too, with MODEL.md's
// defaults), the planar scenario stays as it was, and every refusal names its key (a planar-only key in a 3-D
// file, a 3-D-only key in a planar file, a vector of the wrong length, a bad 3-D value, a force where a
// displacement belongs).
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "scenario_text.hpp"
#include "tandem/io/scenario_yaml.hpp"

using namespace tandem;

namespace {

std::string text_of(const char* file) { return test::scenario_text(file); }

// Replaces the first match of `pattern` in the scenario file.
std::string mutate(const char* file, const std::string& pattern, const std::string& replacement) {
  return test::replace_first(text_of(file), pattern, replacement);
}

std::string error_of(const std::string& yaml) { return test::scenario_error(yaml); }

}  // namespace

TEST(Scenario3d, Paper3dLoadsWithTheIssuesValues) {
  const core::Scenario s = io::parse_scenario(text_of("paper3d.yaml"));
  EXPECT_EQ(s.dimension, 3);
  EXPECT_EQ(s.space.tool_initial_position_m, core::Vec3(5, 0, 0));
  ASSERT_EQ(s.space.waypoints.size(), 1u);
  EXPECT_EQ(s.space.waypoints[0].waypoint.p_m, core::Vec3(7, 1.5, 2));
  EXPECT_EQ(s.space.waypoints[0].waypoint.duration_s, 5.0);
  EXPECT_EQ(s.space.tool_inertia_kgm2, core::Vec3(0.03, 0.03, 0.05));
  EXPECT_EQ(s.space.tool_max_thrust_n, 60.0);
  EXPECT_EQ(s.space.tool_max_torque_nm, 2.0);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(s.space.base_disturbance.axis[i].kind, core::DisturbanceKind::kSinusoid) << i;
    EXPECT_EQ(s.space.base_disturbance.axis[i].amplitude, 0.1) << i;
  }
  EXPECT_TRUE(s.defaults_used.empty()) << io::join_keys(s.defaults_used);
  // The parameters record the 3-D forms; the hash tells paper3d from paper.
  const nlohmann::json j = io::scenario_to_json(s);
  EXPECT_EQ(j.at("dimension"), 3);
  EXPECT_EQ(j.at("tool").at("initial_position_m").size(), 3u);
  EXPECT_EQ(j.at("base").at("disturbance").count("z"), 1u);
  EXPECT_NE(io::scenario_hash(s), io::scenario_hash(io::parse_scenario(text_of("paper.yaml"))));
}

TEST(Scenario3d, APlanarScenarioIsDimensionTwoAndItsParametersHaveNoDimensionKey) {
  const core::Scenario s = io::parse_scenario(text_of("paper.yaml"));
  EXPECT_EQ(s.dimension, 2);
  EXPECT_EQ(io::scenario_to_json(s).count("dimension"), 0u);  // the planar hash is the one it always was
  // Writing dimension: 2 explicitly is the same scenario.
  const core::Scenario explicit2 = io::parse_scenario(mutate("paper.yaml", "name: paper", "name: paper\ndimension: 2"));
  EXPECT_EQ(io::scenario_hash(explicit2), io::scenario_hash(s));
}

TEST(Scenario3d, DynamicBase3dLoadsWithItsBodyAndForcesAndMapsToTheBasesModel) {
  const core::Scenario s = io::parse_scenario(text_of("dynamic_base3d.yaml"));
  EXPECT_EQ(s.base.mode, core::BaseMode::kDynamic);
  EXPECT_TRUE(s.defaults_used.empty()) << io::join_keys(s.defaults_used);
  const core::SpaceRunParams p = core::space_run_params(s);
  EXPECT_EQ(p.base_mode, core::BaseMode::kDynamic);
  EXPECT_EQ(p.base_body.mass_kg, 4.0);
  EXPECT_EQ(p.base_body.inertia_kgm2, core::Vec3(0.15, 0.15, 0.25));
  EXPECT_EQ(p.base_body.max_thrust_n, 150.0);
  EXPECT_EQ(p.base_body.max_torque_nm, 10.0);
  EXPECT_EQ(p.base_body.g_mps2, s.gravity_mps2);
  // The dynamic base starts on its hover point (the kinematic one where the disturbance puts it at t = 0).
  EXPECT_EQ(p.initial_base_position_m(), core::Vec3::Zero());
  const core::DynamicBase3dParams b = p.dynamic_base();
  EXPECT_EQ(b.period_s, s.control_period_s);
  EXPECT_EQ(b.max_tilt_rad, core::max_tilt_rad(s.guard.tilt_margin_rad));
  EXPECT_EQ(b.catenary.length_m, s.cable.length_m);
  EXPECT_EQ(b.catenary.lambda_kgpm, s.cable.lambda_kgpm);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(b.disturbance_n.axis[i].kind, core::DisturbanceKind::kSinusoid) << i;
    EXPECT_EQ(b.disturbance_n.axis[i].amplitude, 2.0) << i;  // newtons
  }
  const nlohmann::json j = io::scenario_to_json(s);
  EXPECT_EQ(j.at("base").at("inertia_kgm2").size(), 3u);
  EXPECT_EQ(j.at("base").at("max_thrust_n"), 150.0);
  EXPECT_EQ(j.at("base").at("disturbance").at("z").at("amplitude_n"), 2.0);
  // A key of the dynamic base enters the hash.
  const core::Scenario heavier = io::parse_scenario(
      mutate("dynamic_base3d.yaml", R"(inertia_kgm2: \[0.15, 0.15, 0.25\])", "inertia_kgm2: [0.15, 0.15, 0.3]"));
  EXPECT_NE(io::scenario_hash(heavier), io::scenario_hash(s));
}

// tool.controller_model.inertia_kgm2 in 3-D: the believed principal moments, the plant's when the file omits them
// (then the run's parameters and hash are what they were with the plant's written out), recorded as used.
TEST(Scenario3d, TheBelievedInertiaIsThePlantsUnlessGivenAndReachesTheControllersParams) {
  const core::Scenario plain = io::parse_scenario(text_of("paper3d.yaml"));
  EXPECT_FALSE(plain.space.tool_believed_inertia_kgm2.has_value());
  const core::SpaceRunParams p = core::space_run_params(plain);
  EXPECT_EQ(p.controller_inertia_kgm2, p.tool.inertia_kgm2);
  EXPECT_EQ(p.controller().inertia_kgm2, core::Vec3(0.03, 0.03, 0.05));
  const nlohmann::json j = io::scenario_to_json(plain);
  EXPECT_EQ(j.at("tool").at("controller_model").at("inertia_kgm2"), nlohmann::json::array({0.03, 0.03, 0.05}));
  const core::Scenario same = io::parse_scenario(
      mutate("paper3d.yaml", "controller: ehgo", "controller: ehgo\n  controller_model: {inertia_kgm2: [0.03, 0.03, 0.05]}"));
  EXPECT_EQ(io::scenario_hash(same), io::scenario_hash(plain));

  const core::Scenario wrong = io::parse_scenario(
      mutate("paper3d.yaml", "controller: ehgo", "controller: ehgo\n  controller_model: {inertia_kgm2: [0.036, 0.04, 0.06]}"));
  ASSERT_TRUE(wrong.space.tool_believed_inertia_kgm2.has_value());
  const core::SpaceRunParams q = core::space_run_params(wrong);
  EXPECT_EQ(q.tool.inertia_kgm2, core::Vec3(0.03, 0.03, 0.05));  // the plant keeps its own
  EXPECT_EQ(q.controller_inertia_kgm2, core::Vec3(0.036, 0.04, 0.06));
  EXPECT_EQ(q.controller().inertia_kgm2, core::Vec3(0.036, 0.04, 0.06));
  EXPECT_EQ(io::scenario_to_json(wrong).at("tool").at("controller_model").at("inertia_kgm2"),
            nlohmann::json::array({0.036, 0.04, 0.06}));
  EXPECT_NE(io::scenario_hash(wrong), io::scenario_hash(plain));
  // A controller_model section without it lists it among the defaults, as the planar keys.
  const core::Scenario mass_only = io::parse_scenario(
      mutate("paper3d.yaml", "controller: ehgo", "controller: ehgo\n  controller_model: {mass_kg: 1.4}"));
  EXPECT_NE(io::join_keys(mass_only.defaults_used).find("scenario.tool.controller_model.inertia_kgm2"), std::string::npos);
}

// base.hover_yaw_rad: the dynamic base's yaw reference, 0 by default (the reference runs), into its model's params.
TEST(Scenario3d, TheBasesYawReferenceReachesTheDynamicBaseAndItsParameters) {
  const core::Scenario s = io::parse_scenario(text_of("dynamic_base3d.yaml"));
  EXPECT_EQ(s.space.base_hover_yaw_rad, 0.0);
  EXPECT_EQ(core::space_run_params(s).dynamic_base().hover_yaw_rad, 0.0);
  const core::Scenario turned = io::parse_scenario(mutate("dynamic_base3d.yaml", "hover_yaw_rad: 0.0", "hover_yaw_rad: -1.2"));
  const core::SpaceRunParams p = core::space_run_params(turned);
  EXPECT_EQ(p.hover_yaw_rad, -1.2);
  EXPECT_EQ(p.dynamic_base().hover_yaw_rad, -1.2);
  EXPECT_EQ(io::scenario_to_json(turned).at("base").at("hover_yaw_rad"), -1.2);
  EXPECT_NE(io::scenario_hash(turned), io::scenario_hash(s));
  // Omitted: listed as a default of the dynamic base; a kinematic base has no attitude to turn and lists none.
  const core::Scenario omitted = io::parse_scenario(mutate("dynamic_base3d.yaml", "  hover_yaw_rad: 0.0[^\n]*\n", ""));
  EXPECT_NE(io::join_keys(omitted.defaults_used).find("scenario.base.hover_yaw_rad"), std::string::npos);
  EXPECT_EQ(io::scenario_hash(omitted), io::scenario_hash(s));
  EXPECT_EQ(io::join_keys(io::parse_scenario(text_of("paper3d.yaml")).defaults_used).find("hover_yaw_rad"), std::string::npos);
}

TEST(Scenario3d, TheDynamicBasesKeysDefaultToMODELmdsTableAndMatterOnlyInDynamicMode) {
  std::string yaml = text_of("dynamic_base3d.yaml");
  for (const char* line : {R"(  mass_kg: 4\.0\n)", R"(  inertia_kgm2: \[0\.15[^\n]*\n)",
                           R"(  max_thrust_n: 150\.0\n)", R"(  max_torque_nm: 10\.0\n)", R"(  gains: [^\n]*\n(?=  disturbance))"}) {
    const std::string before = yaml;
    yaml = std::regex_replace(yaml, std::regex(line), "", std::regex_constants::format_first_only);
    EXPECT_NE(yaml, before) << line;
  }
  const core::Scenario s = io::parse_scenario(yaml);
  const core::SpaceRunParams p = core::space_run_params(s);
  EXPECT_EQ(p.base_body.mass_kg, 4.0);
  EXPECT_EQ(p.base_body.inertia_kgm2, core::Vec3(0.15, 0.15, 0.25));
  EXPECT_EQ(p.base_body.max_thrust_n, 150.0);
  EXPECT_EQ(p.base_body.max_torque_nm, 10.0);
  EXPECT_EQ(p.base_gains.k1, 4.0);
  EXPECT_EQ(p.base_gains.k4, 40.0);
  const std::string listed = io::join_keys(s.defaults_used);
  for (const char* key : {"scenario.base.mass_kg", "scenario.base.inertia_kgm2", "scenario.base.max_thrust_n",
                          "scenario.base.max_torque_nm", "scenario.base.gains.k3_per_s2"})
    EXPECT_NE(listed.find(key), std::string::npos) << key << " not in " << listed;
  // The kinematic base does not read them: paper3d omits them, lists none, and writing one changes nothing of
  // the run (as the planar kinematic base: its parameters and hash stay paper3d's).
  const core::Scenario paper = io::parse_scenario(text_of("paper3d.yaml"));
  const core::Scenario with_mass = io::parse_scenario(mutate("paper3d.yaml", "mode: kinematic", "mode: kinematic\n  mass_kg: 5.0"));
  EXPECT_EQ(io::scenario_hash(with_mass), io::scenario_hash(paper));
  EXPECT_EQ(io::scenario_to_json(paper).at("base").count("mass_kg"), 0u);
}

TEST(Scenario3d, YawDefaultsToThePreviousWaypointsAndIsRampedOverEachSegment) {
  const std::string yaml = mutate("paper3d.yaml", R"(    - \{position_m: \[7.0, 1.5, 2.0\], duration_s: 5.0, yaw_rad: 0.0\})",
                                  "    - {position_m: [7.0, 1.5, 2.0], duration_s: 5.0, yaw_rad: 0.5}\n"
                                  "    - {position_m: [6.0, 1.0, 1.0], duration_s: 2.0}");
  const core::Scenario s = io::parse_scenario(yaml);
  ASSERT_EQ(s.space.waypoints.size(), 2u);
  EXPECT_EQ(s.space.waypoints[1].yaw_rad, 0.5);
  const core::SpaceRunParams p = core::space_run_params(s);
  EXPECT_EQ(p.yaw_at(0.0), 0.0);
  EXPECT_DOUBLE_EQ(p.yaw_at(2.5), 0.25);
  EXPECT_EQ(p.yaw_at(5.0), 0.5);
  EXPECT_EQ(p.yaw_at(9.0), 0.5);
}

struct Bad3d {
  const char* file;
  const char* pattern;
  const char* replacement;
  const char* expected;  // must appear in the message
};
void PrintTo(const Bad3d& b, std::ostream* os) { *os << b.file << ": " << b.replacement; }

class Scenario3dRejects : public ::testing::TestWithParam<Bad3d> {};

TEST_P(Scenario3dRejects, NamesTheKey) {
  const Bad3d& b = GetParam();
  const std::string msg = error_of(mutate(b.file, b.pattern, b.replacement));
  EXPECT_NE(msg.find(b.expected), std::string::npos) << "message: '" << msg << "'";
}

INSTANTIATE_TEST_SUITE_P(
    EveryKey, Scenario3dRejects,
    ::testing::Values(
        Bad3d{"paper3d.yaml", "dimension: 3", "dimension: 4", "scenario.dimension = '4': must be 2 (planar) or 3"},
        // Vectors of the wrong length.
        Bad3d{"paper3d.yaml", R"(initial_position_m: \[5.0, 0.0, 0.0\])", "initial_position_m: [5.0, 0.0]",
              "scenario.tool.initial_position_m = <list>: must be a list of 3 numbers [x, y, z]"},
        Bad3d{"paper3d.yaml", R"(inertia_kgm2: \[0.03, 0.03, 0.05\])", "inertia_kgm2: 0.03",
              "scenario.tool.inertia_kgm2 = '0.03': must be a list of 3 numbers"},
        Bad3d{"paper3d.yaml", R"(hover_position_m: \[0.0, 0.0, 0.0\])", "hover_position_m: [0.0, 0.0]",
              "scenario.base.hover_position_m = <list>: must be a list of 3 numbers"},
        Bad3d{"paper3d.yaml", R"(position_m: \[7.0, 1.5, 2.0\])", "position_m: [7.0, 1.5]",
              "scenario.tool.waypoints[0].position_m = <list>: must be a list of 3 numbers"},
        Bad3d{"paper.yaml", R"(initial_position_m: \[5.0, 0.0\])", "initial_position_m: [5.0, 0.0, 0.0]",
              "scenario.tool.initial_position_m = <list>: must be a list of 2 numbers [x, y]"},
        // Bad 3-D values.
        Bad3d{"paper3d.yaml", R"(inertia_kgm2: \[0.03, 0.03, 0.05\])", "inertia_kgm2: [0.03, 0.03, -1]",
              "scenario.tool.inertia_kgm2[2] = -1: must be > 0 and finite"},
        Bad3d{"paper3d.yaml", "max_thrust_n: 60.0", "max_thrust_n: 0", "scenario.tool.max_thrust_n = 0: must be > 0"},
        Bad3d{"paper3d.yaml", "max_torque_nm: 2.0", "max_torque_nm: .nan", "scenario.tool.max_torque_nm = nan"},
        Bad3d{"paper3d.yaml", "initial_yaw_rad: 0.0", "initial_yaw_rad: .inf", "scenario.tool.initial_yaw_rad = inf"},
        Bad3d{"paper3d.yaml", R"(initial_position_m: \[5.0, 0.0, 0.0\])", "initial_position_m: [5.0, 0.0, .nan]",
              "scenario.tool.initial_position_m[2] = nan: must be finite"},
        Bad3d{"paper3d.yaml", R"(initial_position_m: \[5.0, 0.0, 0.0\])", "initial_position_m: [5.0, 9.0, 0.0]",
              "scenario.tool.initial_position_m = "},  // beyond the guard's reach of the base
        Bad3d{"paper3d.yaml", R"(position_m: \[7.0, 1.5, 2.0\])", "position_m: [7.0, 6.5, 2.0]",
              "scenario.tool.waypoints[0].position_m = "},  // beyond L* of the base
        Bad3d{"paper3d.yaml", "yaw_rad: 0.0}", "yaw_rad: abc}", "scenario.tool.waypoints[0].yaw_rad = 'abc': must be a number"},
        Bad3d{"paper3d.yaml", "    z: \\{kind: sinusoid, amplitude_m: 0.1",
              "    z: {kind: sinusoid, amplitude_m: 20", "scenario.base.disturbance.z.amplitude_m = 20"},
        Bad3d{"paper3d.yaml", "    z: \\{kind: sinusoid", "    z: {kind: wobble", "scenario.base.disturbance.z.kind = 'wobble'"},
        // The believed inertia in its 3-D form, under the plant's rule.
        Bad3d{"paper3d.yaml", "controller: ehgo", "controller: ehgo\n  controller_model: {inertia_kgm2: 0.03}",
              "scenario.tool.controller_model.inertia_kgm2 = '0.03': must be a list of 3 numbers [x, y, z]"},
        Bad3d{"paper3d.yaml", "controller: ehgo", "controller: ehgo\n  controller_model: {inertia_kgm2: [0.03, 0, 0.05]}",
              "scenario.tool.controller_model.inertia_kgm2[1] = 0: must be > 0 and finite"},
        Bad3d{"paper3d.yaml", "controller: ehgo", "controller: ehgo\n  controller_model: {inertia_kgm2: [0.03, 0.03, 0.07]}",
              "scenario.tool.controller_model.inertia_kgm2[2] = 0.07: must not exceed the sum of the other two principal moments"},
        // The base's yaw reference.
        Bad3d{"dynamic_base3d.yaml", "hover_yaw_rad: 0.0", "hover_yaw_rad: 1e300",
              "scenario.base.hover_yaw_rad = 1e+300: |yaw| must be <= 1000 rad"},
        Bad3d{"dynamic_base3d.yaml", "hover_yaw_rad: 0.0", "hover_yaw_rad: .nan", "scenario.base.hover_yaw_rad = nan: must be finite"},
        Bad3d{"dynamic_base.yaml", "  mass_kg: 4.0", "  mass_kg: 4.0\n  hover_yaw_rad: 0.5",
              "scenario.base.hover_yaw_rad = '0.5': only in a 3-D scenario (dimension: 3)"},
        // 3-D-only keys in a planar scenario.
        Bad3d{"paper.yaml", "mass_kg: 1.5", "mass_kg: 1.5\n  max_thrust_n: 60",
              "scenario.tool.max_thrust_n = '60': only in a 3-D scenario (dimension: 3)"},
        Bad3d{"paper.yaml", "mass_kg: 1.5", "mass_kg: 1.5\n  max_torque_nm: 2",
              "scenario.tool.max_torque_nm = '2': only in a 3-D scenario"},
        Bad3d{"paper.yaml", "mass_kg: 1.5", "mass_kg: 1.5\n  initial_yaw_rad: 0",
              "scenario.tool.initial_yaw_rad = '0': only in a 3-D scenario"},
        Bad3d{"paper.yaml", R"(duration_s: 5.0\})", "duration_s: 5.0, yaw_rad: 1}",
              "scenario.tool.waypoints[0].yaw_rad = '1': only in a 3-D scenario"},
        Bad3d{"paper.yaml", "    y: \\{kind: sinusoid", "    z: {kind: off}\n    y: {kind: sinusoid",
              "scenario.base.disturbance.z = <map>: only in a 3-D scenario"},
        // The dynamic 3-D base: its vectors' length, its values, its forces.
        Bad3d{"dynamic_base3d.yaml", R"(inertia_kgm2: \[0.15, 0.15, 0.25\])", "inertia_kgm2: 0.15",
              "scenario.base.inertia_kgm2 = '0.15': must be a list of 3 numbers"},
        Bad3d{"dynamic_base3d.yaml", R"(inertia_kgm2: \[0.15, 0.15, 0.25\])", "inertia_kgm2: [0.15, 0.25]",
              "scenario.base.inertia_kgm2 = <list>: must be a list of 3 numbers"},
        Bad3d{"dynamic_base3d.yaml", R"(inertia_kgm2: \[0.15, 0.15, 0.25\])", "inertia_kgm2: [0.15, -1, 0.25]",
              "scenario.base.inertia_kgm2[1] = -1: must be > 0 and finite"},
        Bad3d{"dynamic_base3d.yaml", R"(inertia_kgm2: \[0.15, 0.15, 0.25\])", "inertia_kgm2: [0.15, 0.15, x]",
              "scenario.base.inertia_kgm2[2] = 'x': must be a number"},
        Bad3d{"dynamic_base3d.yaml", "  mass_kg: 4.0", "  mass_kg: 0", "scenario.base.mass_kg = 0: must be > 0"},
        Bad3d{"dynamic_base3d.yaml", "max_thrust_n: 150.0", "max_thrust_n: -150",
              "scenario.base.max_thrust_n = -150: must be > 0"},
        Bad3d{"dynamic_base3d.yaml", "max_torque_nm: 10.0", "max_torque_nm: .nan", "scenario.base.max_torque_nm = nan"},
        Bad3d{"dynamic_base3d.yaml", "k3_per_s2: 400.0, k4_per_s: 40.0\\}   # attitude: k_R = K3 J, k_Omega = K4 J\n  disturbance",
              "k3_per_s2: 0, k4_per_s: 40.0}\n  disturbance", "scenario.base.gains.k3_per_s2 = 0: must be > 0"},
        Bad3d{"dynamic_base3d.yaml", "    z: \\{kind: sinusoid, amplitude_n: 2.0", "    z: {kind: sinusoid, amplitude_n: 40",
              "scenario.base.disturbance.z.amplitude_n = 40: |A| must be < the base's weight M g = 39.24 N"},
        Bad3d{"dynamic_base3d.yaml", "    y: \\{kind: sinusoid, amplitude_n: 2.0", "    y: {kind: sinusoid, amplitude_m: 0.1",
              "scenario.base.disturbance.y.amplitude_m: not valid for base.mode = dynamic (use amplitude_n)"},
        Bad3d{"paper3d.yaml", "mode: kinematic", "mode: dynamic",  // paper3d's displacements with a dynamic base
              "scenario.base.disturbance.x.amplitude_m: not valid for base.mode = dynamic (use amplitude_n)"},
        Bad3d{"paper3d.yaml", "    z: \\{kind: sinusoid, amplitude_m: 0.1", "    z: {kind: sinusoid, amplitude_n: 1",
              "scenario.base.disturbance.z.amplitude_n: not valid for base.mode = kinematic (use amplitude_m)"},
        // The 3-D base's keys in a planar scenario, and the planar base's scalar inertia given as a 3-D one.
        Bad3d{"dynamic_base.yaml", "  mass_kg: 4.0", "  mass_kg: 4.0\n  max_thrust_n: 150",
              "scenario.base.max_thrust_n = '150': only in a 3-D scenario (dimension: 3)"},
        Bad3d{"dynamic_base.yaml", "  mass_kg: 4.0", "  mass_kg: 4.0\n  max_torque_nm: 10",
              "scenario.base.max_torque_nm = '10': only in a 3-D scenario (dimension: 3)"},
        Bad3d{"paper.yaml", "mode: kinematic", "mode: kinematic\n  max_thrust_n: 150",
              "scenario.base.max_thrust_n = '150': only in a 3-D scenario (dimension: 3)"},
        Bad3d{"dynamic_base.yaml", "inertia_kgm2: 0.15", "inertia_kgm2: [0.15, 0.15, 0.25]",
              "scenario.base.inertia_kgm2 = <list>: must be a number"}),
    [](const ::testing::TestParamInfo<Bad3d>& info) { return "case" + std::to_string(info.index); });
