#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "tandem/io/scenario_yaml.hpp"
#include "tandem/tool_uav/tool_logic.hpp"

using namespace tandem;

namespace {

std::string paper_text() {
  std::ifstream f(std::string(TANDEM_SOURCE_DIR) + "/deploy/scenarios/paper.yaml");
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// Replaces the first match of `pattern` in the paper scenario.
std::string mutate(const std::string& pattern, const std::string& replacement) {
  const std::string text = paper_text();
  const std::string out = std::regex_replace(text, std::regex(pattern), replacement, std::regex_constants::format_first_only);
  EXPECT_NE(out, text) << "pattern not found: " << pattern;
  return out;
}

std::string error_of(const std::string& yaml) {
  try {
    io::parse_scenario(yaml);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Scenario, PaperLoadsWithSectionVValues) {
  const core::Scenario s = io::parse_scenario(paper_text());
  EXPECT_EQ(s.cable.length_m, 10.0);
  EXPECT_EQ(s.cable.lambda_kgpm, 0.5);
  EXPECT_EQ(s.cable.segments, 10);
  EXPECT_EQ(s.steps(), 10000);
  EXPECT_EQ(s.tool.initial_position_m, core::Vec2(5, 0));
  ASSERT_EQ(s.tool.waypoints.size(), 1u);
  EXPECT_EQ(s.tool.waypoints[0].p_m, core::Vec2(7, 2));
  EXPECT_EQ(s.base.disturbance.axis[0].kind, core::DisturbanceKind::kSinusoid);
  EXPECT_EQ(io::scenario_hash(s), io::scenario_hash(io::parse_scenario(paper_text())));
}

struct BadField {
  const char* pattern;
  const char* replacement;
  const char* expected;  // must appear in the message
};

// The test name shows what is tried (gtest otherwise prints the struct's bytes, addresses included).
void PrintTo(const BadField& b, std::ostream* os) { *os << b.replacement; }

class ScenarioRejects : public ::testing::TestWithParam<BadField> {};

TEST_P(ScenarioRejects, NamesTheKeyAndValue) {
  const BadField& b = GetParam();
  const std::string msg = error_of(mutate(b.pattern, b.replacement));
  EXPECT_NE(msg.find(b.expected), std::string::npos) << "message: '" << msg << "'";
}

INSTANTIATE_TEST_SUITE_P(
    EveryField, ScenarioRejects,
    ::testing::Values(
        BadField{"duration_s: 10.0", "duration_s: -1", "scenario.duration_s = -1: must be > 0"},
        BadField{"control_period_s: 0.001", "control_period_s: 0", "scenario.control_period_s = 0"},
        BadField{"g_mps2: 9.81", "g_mps2: abc", "scenario.g_mps2 = 'abc': must be a number"},
        BadField{"length_m: 10.0", "length_m: -1", "scenario.cable.length_m = -1: must be > 0"},
        BadField{"lambda_kgpm: 0.5", "lambda_kgpm: 0", "scenario.cable.lambda_kgpm = 0"},
        BadField{"segments: 10", "segments: 2.5", "scenario.cable.segments = '2.5': must be an integer"},
        BadField{"segments: 10", "segments: 0", "scenario.cable.segments = 0"},
        BadField{"axial_stiffness_n: 1.0e5", "axial_stiffness_n: -3", "scenario.cable.axial_stiffness_n = -3"},
        BadField{"damping_ratio: 0.5 ", "damping_ratio: -0.1 ", "scenario.cable.damping_ratio = -0.1"},
        BadField{"max_distance_m: 9.5", "max_distance_m: 10.5", "scenario.guard.max_distance_m = 10.5: must be < cable.length_m"},
        BadField{"tilt_margin_rad: 0.2", "tilt_margin_rad: 2", "scenario.guard.tilt_margin_rad = 2"},
        BadField{"mass_kg: 1.5", "mass_kg: .nan", "scenario.tool.mass_kg = nan"},
        BadField{"inertia_kgm2: 0.03", "inertia_kgm2: 0", "scenario.tool.inertia_kgm2 = 0"},
        BadField{"initial_position_m: \\[5.0, 0.0\\]", "initial_position_m: [5.0]", "scenario.tool.initial_position_m = <list>"},
        BadField{"initial_position_m: \\[5.0, 0.0\\]", "initial_position_m: [9.9, 0.0]", "scenario.tool.initial_position_m = 9.9"},
        BadField{"controller: ehgo", "controller: pid", "scenario.tool.controller = 'pid'"},
        BadField{"k1_per_s2: 4.0", "k1_per_s2: -4", "scenario.tool.gains.k1 = -4"},
        BadField{"k4_per_s: 40.0", "k4_per_s: 0", "scenario.tool.gains.k4 = 0"},
        BadField{"epsilon_s: 0.01", "epsilon_s: 0", "scenario.tool.ehgo.epsilon_s = 0"},
        BadField{"rho3: 1.0", "rho3: 10", "scenario.tool.ehgo.rho3 = 10"},
        BadField{"max_sigma_mps2: 30.0", "max_sigma_mps2: -1", "scenario.tool.ehgo.max_sigma_mps2 = -1"},
        BadField{"duration_s: 5.0", "duration_s: 0", "scenario.tool.waypoints[0].duration_s = 0"},
        BadField{"position_m: \\[7.0, 2.0\\]", "position_m: [7.0, .inf]", "scenario.tool.waypoints[0].position_m[1] = inf"},
        BadField{"mode: kinematic", "mode: magic", "scenario.base.mode = 'magic'"},
        BadField{"hover_position_m: \\[0.0, 0.0\\]", "hover_position_m: 3", "scenario.base.hover_position_m = '3'"},
        BadField{"kind: sinusoid", "kind: square", "scenario.base.disturbance.x.kind = 'square'"},
        BadField{"amplitude_m: 0.1", "amplitude_n: 0.1", "scenario.base.disturbance.x.amplitude_n: not valid for base.mode = kinematic"},
        BadField{"angular_frequency_radps: 1.0", "angular_frequency_radps: -1", "scenario.base.disturbance.x.angular_frequency_radps = -1"},
        BadField{"start_s: 0.0", "start_s: -2", "scenario.base.disturbance.x.start_s = -2"},
        BadField{"name: paper", "name: paper\nspeed_mps: 3", "scenario.speed_mps: unknown key"},
        BadField{"lambda_kgpm: 0.5", "lambda_kgpm: 0.5\n  colour: red", "scenario.cable.colour: unknown key"},
        BadField{"rho1: 3.0", "rho1: 3.0\n    rho4: 1", "scenario.tool.ehgo.rho4: unknown key"}),
    [](const ::testing::TestParamInfo<BadField>& info) { return "case" + std::to_string(info.index); });

TEST(Scenario, SyntaxErrorsAreReported) {
  EXPECT_NE(error_of("cable: [unclosed").find("YAML syntax error"), std::string::npos);
  EXPECT_NE(error_of("").find("empty"), std::string::npos);
}

TEST(Scenario, WaypointBeyondReachIsRefusedAtLoadByTheGuard) {
  const core::Scenario s = io::parse_scenario(mutate("position_m: \\[7.0, 2.0\\]", "position_m: [9.4, 1.0]"));
  // 9.45 m from the base > L* = 9.5? No: sqrt(9.4^2 + 1) = 9.453 < 9.5 is inside; but the base is
  // displaced by the disturbance only later. Check the boundary on both sides explicitly instead.
  EXPECT_NO_THROW(tool_uav::ToolUavLogic(s, core::ControllerKind::kEhgo));
  const core::Scenario far = io::parse_scenario(mutate("position_m: \\[7.0, 2.0\\]", "position_m: [9.5, 1.0]"));
  try {
    tool_uav::ToolUavLogic logic(far, core::ControllerKind::kEhgo);
    FAIL() << "expected refusal";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("reaches L* = 9.5"), std::string::npos) << e.what();
  }
}
