#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <unistd.h>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "scenario_text.hpp"
#include "tandem/io/scenario_yaml.hpp"
#include "tandem/tool_uav/tool_logic.hpp"

using namespace tandem;

namespace {

std::string paper_text() { return test::scenario_text("paper.yaml"); }

// Replaces the first match of `pattern` in the paper scenario.
std::string mutate(const std::string& pattern, const std::string& replacement) {
  return test::replace_first(paper_text(), pattern, replacement);
}

std::string error_of(const std::string& yaml) { return test::scenario_error(yaml); }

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
        BadField{"k1_per_s2: 4.0", "k1_per_s2: -4", "scenario.tool.gains.k1_per_s2 = -4: must be > 0 and finite"},
        BadField{"k4_per_s: 40.0", "k4_per_s: 0", "scenario.tool.gains.k4_per_s = 0"},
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
  // sqrt(9.4^2 + 1) = 9.453 < L* = 9.5: inside, and the tool's guard agrees.
  const core::Scenario s = io::parse_scenario(mutate("position_m: \\[7.0, 2.0\\]", "position_m: [9.4, 1.0]"));
  EXPECT_NO_THROW(tool_uav::ToolLogic<core::Planar>(core::tool_uav_params(s), core::ControllerKind::kEhgo));
  // sqrt(9.5^2 + 1) = 9.55: refused by the scenario's validation already (every runner, before it starts).
  const std::string msg = error_of(mutate("position_m: \\[7.0, 2.0\\]", "position_m: [9.5, 1.0]"));
  EXPECT_EQ(msg, "scenario.tool.waypoints[0].position_m = 9.55249: distance to the base must be < guard.max_distance_m = 9.5 m");
}

// ---- the loader: keys as written, duplicates, documents, size, defaults ----

namespace {

std::string dynamic_text() {
  std::ifstream f(std::string(TANDEM_SOURCE_DIR) + "/deploy/scenarios/dynamic_base.yaml");
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// Every scalar leaf of a YAML mapping tree: (key path as the loader names it, the node).
void leaves(const YAML::Node& n, const std::string& path, std::vector<std::pair<std::string, YAML::Node>>* out) {
  if (n.IsMap()) {
    for (const auto& kv : n) leaves(kv.second, path + "." + kv.first.Scalar(), out);
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) leaves(n[i], path + "[" + std::to_string(i) + "]", out);
  } else {
    out->push_back({path, n});
  }
}

bool is_number(const std::string& s) {
  char* end = nullptr;
  std::strtod(s.c_str(), &end);
  return !s.empty() && end == s.c_str() + s.size();
}

}  // namespace

TEST(ScenarioLoader, EveryNumericKeyIsNamedExactlyAsWritten) {
  for (const std::string& text : {paper_text(), dynamic_text()}) {
    std::vector<std::pair<std::string, YAML::Node>> all;
    leaves(YAML::Load(text), "scenario", &all);
    int checked = 0;
    for (std::size_t k = 0; k < all.size(); ++k) {
      if (!is_number(all[k].second.Scalar())) continue;
      const std::string& path = all[k].first;
      for (const char* bad : {".nan", "-1e300", "abc"}) {
        YAML::Node root = YAML::Load(text);
        std::vector<std::pair<std::string, YAML::Node>> copy;
        leaves(root, "scenario", &copy);
        copy[k].second = std::string(bad);  // nodes share the tree: this edits root
        YAML::Emitter e;
        e << root;
        const std::string msg = error_of(e.c_str());
        EXPECT_EQ(msg.rfind(path + " = ", 0), 0u) << path << " = " << bad << " -> '" << msg << "'";
      }
      ++checked;
    }
    EXPECT_GT(checked, 30);
  }
}

TEST(ScenarioLoader, DuplicateKeysAreRefusedAtEveryLevel) {
  struct Dup {
    const char* pattern;
    const char* replacement;
    const char* expected;
  };
  const Dup dups[] = {
      {"duration_s: 10.0", "duration_s: 10.0\nduration_s: 20.0", "scenario.duration_s: duplicate key (line "},
      {"length_m: 10.0", "length_m: 10.0\n  length_m: 5.0", "scenario.cable.length_m: duplicate key"},
      {"max_distance_m: 9.5", "max_distance_m: 9.5\n  max_distance_m: 9.0", "scenario.guard.max_distance_m: duplicate key"},
      {"mass_kg: 1.5", "mass_kg: 1.5\n  mass_kg: 2.5", "scenario.tool.mass_kg: duplicate key"},
      {"k2_per_s: 4.0", "k2_per_s: 4.0, k2_per_s: 5.0", "scenario.tool.gains.k2_per_s: duplicate key"},
      {"rho1: 3.0", "rho1: 3.0\n    rho1: 2.0", "scenario.tool.ehgo.rho1: duplicate key"},
      {"duration_s: 5.0\\}", "duration_s: 5.0, duration_s: 6.0}", "scenario.tool.waypoints[0].duration_s: duplicate key"},
      {"mode: kinematic", "mode: kinematic\n  mode: dynamic", "scenario.base.mode: duplicate key"},
      {"phase_rad: 0.0,", "phase_rad: 0.0, phase_rad: 1.0,", "scenario.base.disturbance.x.phase_rad: duplicate key"},
      {"  y: \\{kind", "  x: {kind: off}\n    y: {kind", "scenario.base.disturbance.x: duplicate key"},
      {"\ncable:", "\ncable: {segments: 3}\ncable:", "scenario.cable: duplicate key"},
  };
  for (const Dup& d : dups) {
    const std::string msg = error_of(mutate(d.pattern, d.replacement));
    EXPECT_NE(msg.find(d.expected), std::string::npos) << d.replacement << " -> '" << msg << "'";
  }
}

TEST(ScenarioLoader, ASecondDocumentIsRefused) {
  EXPECT_EQ(error_of(paper_text() + "---\nname: other\n").rfind("scenario: 2 YAML documents: a scenario file holds exactly one", 0), 0u)
      << error_of(paper_text() + "---\nname: other\n");
  EXPECT_NE(error_of(paper_text() + "---\n---\n").find("YAML documents"), std::string::npos);
  EXPECT_EQ(error_of("---\n" + paper_text()), "");  // an explicit start of the one document is fine
  EXPECT_EQ(error_of(paper_text() + "...\n"), "");  // and its explicit end
}

namespace {
std::filesystem::path temp_file(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("tandem-scenario-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir / name;
}
std::string load_error(const std::filesystem::path& p) {
  try {
    io::load_scenario(p);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(ScenarioLoader, OversizedFileIsRefusedFromItsSizeAlone) {
  // 50 MB, sparse: reading or parsing it would take seconds and hundreds of MB; its size says enough. Its
  // content (NUL bytes) would be a YAML error if it were parsed.
  const auto big = temp_file("big.yaml");
  {
    std::ofstream f(big, std::ios::binary);
  }
  std::filesystem::resize_file(big, 50u * 1000u * 1000u);
  const auto t0 = std::chrono::steady_clock::now();
  const std::string msg = load_error(big);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(msg, big.string() + ": scenario file of 50000000 bytes: at most 1048576 (1 MiB)");
  EXPECT_LT(s, 0.5) << "refused after " << s << " s: it was read";

  // At the limit: the paper padded with a comment to exactly 1 MiB loads; one byte more does not.
  std::string text = paper_text();
  text += "#" + std::string(io::kMaxScenarioBytes - text.size() - 2, 'x') + "\n";
  ASSERT_EQ(text.size(), io::kMaxScenarioBytes);
  const auto edge = temp_file("edge.yaml");
  {
    std::ofstream f(edge, std::ios::binary);
    f << text;
  }
  EXPECT_EQ(load_error(edge), "");
  {
    std::ofstream f(edge, std::ios::binary | std::ios::app);
    f << "\n";
  }
  EXPECT_NE(load_error(edge).find("scenario file of 1048577 bytes: at most 1048576"), std::string::npos);
  // A huge value under an unknown key in text (not a file) is refused from its size as well.
  EXPECT_EQ(error_of(paper_text() + "junk: '" + std::string(2u << 20, 'j') + "'\n").rfind("scenario: ", 0), 0u);
  std::filesystem::remove_all(big.parent_path());
}

TEST(ScenarioLoader, LongValuesAreQuotedBounded) {
  const std::string msg = error_of(mutate("g_mps2: 9.81", "g_mps2: " + std::string(100000, '9') + "x"));
  EXPECT_EQ(msg.rfind("scenario.g_mps2 = '9999", 0), 0u) << msg.substr(0, 200);
  EXPECT_LT(msg.size(), 120u);
  const std::string key = error_of(mutate("name: paper", "name: paper\n" + std::string(1000, 'k') + ": 1"));
  EXPECT_EQ(key, "scenario." + std::string(40, 'k') + "\u2026: unknown key");
  // Beyond 1024 bytes YAML has no plain key: a syntax error, also bounded.
  const std::string longer = error_of(mutate("name: paper", "name: paper\n" + std::string(5000, 'k') + ": 1"));
  EXPECT_NE(longer.find("YAML syntax error"), std::string::npos);
  EXPECT_LT(longer.size(), 200u) << longer.substr(0, 300);
  EXPECT_EQ(error_of(mutate("g_mps2: 9.81", "g_mps2: 1e999")), "scenario.g_mps2 = '1e999': is beyond the range of a double");
}

TEST(ScenarioLoader, DefaultsUsedAreListed) {
  EXPECT_TRUE(io::parse_scenario(paper_text()).defaults_used.empty());
  EXPECT_TRUE(io::parse_scenario(dynamic_text()).defaults_used.empty());
  const core::Scenario s = io::parse_scenario(mutate("  damping_ratio: 0.5 .*\n", ""));
  EXPECT_EQ(s.defaults_used, std::vector<std::string>{"scenario.cable.damping_ratio"});
  const core::Scenario g = io::parse_scenario(mutate("guard:\n.*\n.*\n", ""));
  EXPECT_EQ(g.defaults_used, (std::vector<std::string>{"scenario.guard.max_distance_m", "scenario.guard.tilt_margin_rad"}));
  // A minimal file: every key that matters is listed (kinematic base: its mass and gains do not).
  const core::Scenario m = io::parse_scenario("name: minimal\n");
  const auto& d = m.defaults_used;
  for (const char* key : {"scenario.duration_s", "scenario.cable.segments", "scenario.tool.gains.k1_per_s2",
                          "scenario.tool.ehgo.epsilon_s", "scenario.tool.waypoints", "scenario.base.mode",
                          "scenario.base.disturbance.x", "scenario.base.disturbance.y"})
    EXPECT_NE(std::find(d.begin(), d.end(), key), d.end()) << key;
  for (const char* key : {"scenario.name", "scenario.base.mass_kg", "scenario.base.gains.k1_per_s2"})
    EXPECT_EQ(std::find(d.begin(), d.end(), key), d.end()) << key;
  // The hash does not depend on where the values came from.
  core::Scenario same = io::parse_scenario(paper_text());
  same.defaults_used = {"scenario.x"};
  EXPECT_EQ(io::scenario_hash(same), io::scenario_hash(io::parse_scenario(paper_text())));
}

TEST(ScenarioLoader, MetricsWindowIsAKeyWithThePapersValue) {
  const core::Scenario p = io::parse_scenario(paper_text());
  EXPECT_EQ(p.metrics.window_start_s, 5.0);
  EXPECT_EQ(p.metrics.window_end_s, 10.0);
  EXPECT_EQ(io::scenario_to_json(p).at("metrics").at("window_s"), nlohmann::json::array({5.0, 10.0}));
  // Omitted: today's 5-10 s, listed among the defaults; the same hash as the paper's explicit value.
  const core::Scenario d = io::parse_scenario(mutate("metrics:\n.*\n", ""));
  EXPECT_EQ(d.metrics.window_start_s, 5.0);
  EXPECT_EQ(d.metrics.window_end_s, 10.0);
  EXPECT_NE(std::find(d.defaults_used.begin(), d.defaults_used.end(), "scenario.metrics.window_s"), d.defaults_used.end());
  EXPECT_EQ(io::scenario_hash(d), io::scenario_hash(p));
  const core::Scenario o = io::parse_scenario(mutate("window_s: \\[5.0, 10.0\\]", "window_s: [2.5, 4]"));
  EXPECT_EQ(o.metrics.window_start_s, 2.5);
  EXPECT_EQ(o.metrics.window_end_s, 4.0);
  EXPECT_NE(io::scenario_hash(o), io::scenario_hash(p));
  // Refused: not finite, start >= end, negative start, not a pair.
  EXPECT_EQ(error_of(mutate("window_s: \\[5.0, 10.0\\]", "window_s: [6, 6]")),
            "scenario.metrics.window_s[1] = 6: must be finite and > window_s[0] = 6 s");
  EXPECT_EQ(error_of(mutate("window_s: \\[5.0, 10.0\\]", "window_s: [5, .inf]")),
            "scenario.metrics.window_s[1] = inf: must be finite and > window_s[0] = 5 s");
  EXPECT_EQ(error_of(mutate("window_s: \\[5.0, 10.0\\]", "window_s: [-1, 10]")),
            "scenario.metrics.window_s[0] = -1: must be >= 0 and finite");
  EXPECT_EQ(error_of(mutate("window_s: \\[5.0, 10.0\\]", "window_s: 5")),
            "scenario.metrics.window_s = '5': must be a list of 2 numbers [x, y]");
  EXPECT_EQ(error_of(mutate("window_s: \\[5.0, 10.0\\]", "window_s: [5, 10]\n  other_s: 1")),
            "scenario.metrics.other_s: unknown key");
}
