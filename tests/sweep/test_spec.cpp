// The sweep file's own refusals: each names the file and the entry, and nothing is parsed further.
#include <gtest/gtest.h>

#include "tandem/sweep/spec.hpp"

using namespace tandem::sweep;

namespace {

SweepSpec parse(const std::string& body) { return parse_sweep("scenario: paper.yaml\n" + body, "dir/s.yaml"); }

// The message of the refusal of body (fails the test when body is accepted).
std::string refusal(const std::string& body) {
  try {
    parse(body);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted:\n" << body;
  return "";
}

}  // namespace

TEST(SweepSpec, TheIssueExampleParses) {
  const SweepSpec s = parse(
      "grid:\n"
      "  tool.ehgo.epsilon_s: {from: 0.1, to: 0.001, steps: 9, scale: log}\n"
      "  tool.controller: [sf, ehgo]\n"
      "monte_carlo:\n"
      "  runs: 500\n"
      "  seed: 7\n"
      "  vary:\n"
      "    tool.mass_kg: {uniform: [1.2, 1.8]}\n"
      "    cable.length_m: {normal: {mean: 10, std: 0.5, min: 8, max: 12}}\n");
  EXPECT_EQ(s.scenario_path, std::filesystem::path("dir/paper.yaml"));  // relative to the sweep file
  EXPECT_EQ(s.name, "s");
  ASSERT_EQ(s.grid.size(), 2u);
  EXPECT_EQ(s.grid[0].key, "tool.ehgo.epsilon_s");
  EXPECT_EQ(s.grid[0].scale, Scale::kLog);
  ASSERT_EQ(s.grid[0].values.size(), 9u);
  // Log steps: the decades exactly, a quarter-decade between them.
  EXPECT_EQ(*s.grid[0].values[0].number, 0.1);
  EXPECT_EQ(*s.grid[0].values[4].number, 0.01);
  EXPECT_EQ(*s.grid[0].values[8].number, 0.001);
  EXPECT_NEAR(*s.grid[0].values[1].number, 0.1 * std::pow(10.0, -0.25), 1e-13);  // 12 significant digits
  EXPECT_EQ(s.grid[0].values[1].text, "0.056234132519");
  EXPECT_FALSE(s.grid[1].numeric());
  EXPECT_EQ(s.grid[1].values[1].text, "ehgo");
  ASSERT_TRUE(s.monte_carlo);
  EXPECT_EQ(s.monte_carlo->runs, 500);
  EXPECT_EQ(s.monte_carlo->seed, 7u);
  EXPECT_EQ(s.grid_points(), 18);
  EXPECT_EQ(s.total_runs(), 9000);
}

TEST(SweepSpec, LinearRangesListsAndControllers) {
  const SweepSpec s = parse(
      "grid:\n  cable.length_m: {from: 6, to: 14, steps: 5}\n"
      "  control_period_s: {values: [0.002, 0.001, 0.0005], scale: log}\n"
      "controllers: [sf, ehgo]\n");
  ASSERT_EQ(s.grid.size(), 3u);
  const SweepSpec t = parse("grid:\n  a: {from: 0, to: 0.3, steps: 7}\n");
  std::vector<std::string> texts;
  for (const auto& v : t.grid[0].values) texts.push_back(v.text);
  EXPECT_EQ(texts, (std::vector<std::string>{"0", "0.05", "0.1", "0.15", "0.2", "0.25", "0.3"}));
  std::vector<double> want = {6, 8, 10, 12, 14};
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_EQ(*s.grid[0].values[i].number, want[i]);
  EXPECT_EQ(s.grid[0].values[1].text, "8");
  EXPECT_EQ(s.grid[1].values[2].text, "0.0005");
  EXPECT_EQ(s.grid[1].scale, Scale::kLog);
  EXPECT_EQ(s.grid[2].key, "tool.controller");
  EXPECT_EQ(s.grid[2].entry, "controllers");
  EXPECT_EQ(s.total_runs(), 30);
}

TEST(SweepSpec, GeneratedNumbersReadBackExactly) {
  const SweepSpec s = parse("grid:\n  tool.ehgo.epsilon_s: {from: 0.1, to: 0.001, steps: 61, scale: log}\n");
  for (const auto& v : s.grid[0].values) EXPECT_EQ(std::stod(v.text), *v.number) << v.text;
}

TEST(SweepSpec, RefusalsNameTheEntry) {
  const struct {
    const char* body;
    const char* message;
  } cases[] = {
      {"grid:\n  cable.length_m: []\n", "dir/s.yaml: grid axis 'cable.length_m': empty axis: the list has no values"},
      {"grid:\n  cable.length_m: {values: []}\n", "dir/s.yaml: grid axis 'cable.length_m': empty axis: the list has no values"},
      {"controllers: []\n", "dir/s.yaml: controllers: empty axis: the list has no values"},
      {"grid:\n  cable.length_m: {from: 6, to: 6, steps: 3}\n",
       "dir/s.yaml: grid axis 'cable.length_m': from = to = 6: an empty range (write one value as a list)"},
      {"grid:\n  cable.length_m: {from: 6, to: 14, steps: 1}\n",
       "dir/s.yaml: grid axis 'cable.length_m': steps = '1': must be an integer in 2..1000000"},
      {"grid:\n  cable.length_m: {from: 6, to: 14}\n",
       "dir/s.yaml: grid axis 'cable.length_m': a range needs from, to and steps (steps is missing)"},
      {"grid:\n  cable.length_m: {from: -1, to: 14, steps: 3, scale: log}\n",
       "dir/s.yaml: grid axis 'cable.length_m': a log range needs from and to > 0"},
      {"grid:\n  cable.length_m: {from: 1, to: 14, steps: 3, scale: logarithmic}\n",
       "dir/s.yaml: grid axis 'cable.length_m': scale = 'logarithmic': must be linear or log"},
      {"grid:\n  cable.length_m: {from: 1, to: 14, step: 3}\n",
       "dir/s.yaml: grid axis 'cable.length_m': 'step': unknown key (expected from, keys, scale, steps, to)"},
      {"grid:\n  cable.length_m: [6, 8, 6]\n", "dir/s.yaml: grid axis 'cable.length_m': value '6' appears twice"},
      {"grid:\n  cable.length_m: 6\n",
       "dir/s.yaml: grid axis 'cable.length_m': must be a list of values, {values: [...], scale: ...} or {from, to, steps, scale}"},
      {"grid:\n  cable..length_m: [6]\n", "dir/s.yaml: grid axis 'cable..length_m': key path 'cable..length_m': a key must be a word"},
      {"monte_carlo: {runs: 10, seed: 1, vary: {tool.mass_kg: {uniform: [1.8, 1.2]}}}\n",
       "dir/s.yaml: monte_carlo.vary 'tool.mass_kg': inverted range: uniform [1.8, 1.2] (lo > hi)"},
      {"monte_carlo: {runs: 10, seed: 1, vary: {tool.mass_kg: {uniform: [1.2, 1.2]}}}\n",
       "dir/s.yaml: monte_carlo.vary 'tool.mass_kg': empty range: uniform [1.2, 1.2]"},
      {"monte_carlo: {runs: 10, seed: 1, vary: {tool.mass_kg: {normal: {mean: 1.5, std: 0.3}}}}\n",
       "dir/s.yaml: monte_carlo.vary 'tool.mass_kg': normal without bounds: min and max are required (an unbounded "
       "normal can draw any value, such as a negative mass)"},
      {"monte_carlo: {runs: 10, seed: 1, vary: {tool.mass_kg: {normal: {mean: 1.5, std: 0.3, min: 1}}}}\n",
       "dir/s.yaml: monte_carlo.vary 'tool.mass_kg': normal without bounds"},
      {"monte_carlo: {runs: 10, seed: 1, vary: {tool.mass_kg: {normal: {mean: 1.5, std: 0.3, min: 2, max: 1}}}}\n",
       "dir/s.yaml: monte_carlo.vary 'tool.mass_kg': inverted range: min = 2 > max = 1"},
      {"monte_carlo: {runs: 10, seed: 1, vary: {tool.mass_kg: {normal: {mean: 1.5, std: 0, min: 1, max: 2}}}}\n",
       "dir/s.yaml: monte_carlo.vary 'tool.mass_kg': std = 0: must be > 0"},
      {"monte_carlo: {runs: 10, seed: 1, vary: {tool.mass_kg: {normal: {mean: 0, std: 0.01, min: 1, max: 2}}}}\n",
       "dir/s.yaml: monte_carlo.vary 'tool.mass_kg': [min, max] lies so far in the normal's tail"},
      {"monte_carlo: {runs: 10, seed: 1, vary: {tool.mass_kg: {gauss: [1, 2]}}}\n",
       "dir/s.yaml: monte_carlo.vary 'tool.mass_kg': 'gauss': unknown distribution (expected uniform, normal or choice)"},
      {"monte_carlo: {runs: 10, seed: 1, vary: {tool.controller: {choice: []}}}\n",
       "dir/s.yaml: monte_carlo.vary 'tool.controller': empty axis"},
      {"monte_carlo: {runs: 10, vary: {tool.mass_kg: {uniform: [1, 2]}}}\n",
       "dir/s.yaml: monte_carlo: seed is missing: every draw comes from an explicit seed"},
      {"monte_carlo: {runs: 10, seed: -3, vary: {tool.mass_kg: {uniform: [1, 2]}}}\n",
       "dir/s.yaml: monte_carlo: seed = '-3': must be an integer in 0..18446744073709551615"},
      {"monte_carlo: {runs: 0, seed: 1, vary: {tool.mass_kg: {uniform: [1, 2]}}}\n",
       "dir/s.yaml: monte_carlo: runs = '0': must be an integer in 1..1000000"},
      {"monte_carlo: {runs: 10, seed: 1, vary: {}}\n",
       "dir/s.yaml: monte_carlo.vary: must be a mapping of key paths to distributions (at least one)"},
      {"grid:\n  tool.mass_kg: [1, 2]\nmonte_carlo: {runs: 10, seed: 1, vary: {tool.mass_kg: {uniform: [1, 2]}}}\n",
       "dir/s.yaml: monte_carlo.vary 'tool.mass_kg': sets the same key as grid axis 'tool.mass_kg'"},
      {"grid:\n  tool.controller: [sf]\ncontrollers: [sf, ehgo]\n",
       "dir/s.yaml: controllers: sets the same key as grid axis 'tool.controller'"},
      {"set: {tool.ehgo: {epsilon_s: 0.01}}\ngrid:\n  tool.ehgo.epsilon_s: [0.01, 0.02]\n",
       "dir/s.yaml: grid axis 'tool.ehgo.epsilon_s': sets the same key as set 'tool.ehgo'"},
      {"grid:\n  cable.length_m: [6]\n  cable.length_m: [7]\n", "dir/s.yaml: grid.cable.length_m: duplicate key (line 4)"},
      {"gird:\n  cable.length_m: [6]\n",
       "dir/s.yaml: sweep: 'gird': unknown key (expected controllers, grid, limits, monte_carlo, name, scenario, set)"},
      {"name: x\n", "dir/s.yaml: sweep: nothing to sweep: give a grid, controllers or monte_carlo"},
      {"grid:\n  a: {from: 0, to: 1, steps: 1000}\n  b: {from: 0, to: 1, steps: 1001}\n",
       "dir/s.yaml: grid axis 'b': 1001 values make 1001000 runs: at most 1000000"},
      {"grid:\n  a: {from: 0, to: 1, steps: 1000}\nmonte_carlo: {runs: 1001, seed: 1, vary: {tool.mass_kg: {uniform: [1, 2]}}}\n",
       "dir/s.yaml: monte_carlo: 1001 runs at each of 1000 grid points make 1001000 runs: at most 1000000"},
      {"limits: {max_error_m: 0}\ngrid:\n  cable.length_m: [6]\n", "dir/s.yaml: limits: max_error_m must be > 0"},
      {"grid: [\n", "dir/s.yaml: sweep: YAML syntax error"},
      {"grid:\n  d: {keys: [], values: [1]}\n", "dir/s.yaml: grid axis 'd': keys must be a list of key paths (at least one)"},
      {"grid:\n  d: {keys: [tool.mass_kg, tool.mass_kg], values: [1]}\n", "dir/s.yaml: grid axis 'd': sets the same key as itself"},
      {"grid:\n  d: {keys: [tool.mass_kg], values: [1]}\n  tool.mass_kg: [2]\n",
       "dir/s.yaml: grid axis 'tool.mass_kg': sets the same key as grid axis 'd'"},
      {"grid:\n  status: {keys: [tool.mass_kg], values: [1]}\n", "dir/s.yaml: grid axis 'status': the name is taken by another column"},
  };
  for (const auto& c : cases) {
    const std::string m = refusal(c.body);
    EXPECT_EQ(m.rfind(c.message, 0), 0u) << "body:\n" << c.body << "message: " << m << "\nwanted: " << c.message;
  }
}

TEST(SweepSpec, ScenarioIsRequired) {
  try {
    parse_sweep("grid:\n  cable.length_m: [6]\n", "s.yaml");
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "s.yaml: scenario: missing: the base scenario file, relative to the sweep file");
  }
}

TEST(SweepSpec, CanonicalJsonHoldsTheValuesAsWritten) {
  const SweepSpec s = parse("grid:\n  cable.length_m: [6, 8.0]\nmonte_carlo: {runs: 3, seed: 9, vary: {tool.mass_kg: {uniform: [1, 2]}}}\n");
  const nlohmann::json j = to_json(s);
  EXPECT_EQ(j["grid"][0]["values"], nlohmann::json::array({"6", "8.0"}));
  EXPECT_EQ(j["monte_carlo"]["seed"], 9);
  EXPECT_EQ(j["monte_carlo"]["vary"][0]["uniform"], nlohmann::json::array({1.0, 2.0}));
}

// The size of the plan is bounded before it is allocated: the axis that takes the runs past the limit is refused
// before its values are made (three axes of a million steps each made 3 million values, 2 GB, before the total
// was checked), and a list axis before its values are read.
TEST(SweepSpec, TheRunCountIsBoundedAsEachAxisIsRead) {
  EXPECT_EQ(refusal("grid:\n  a: {from: 0, to: 1, steps: 1000}\n  b: {from: 0, to: 1, steps: 1000}\n"
                    "  c: {from: 0, to: 1, steps: 1000}\n"),
            "dir/s.yaml: grid axis 'c': 1000 values make 1000000000 runs: at most 1000000");
  EXPECT_EQ(refusal("grid:\n  a: {from: 0, to: 1, steps: 2}\n  b: {from: 0, to: 1, steps: 1000000}\n"
                    "  c: {from: 0, to: 1, steps: 1000000}\n"),
            "dir/s.yaml: grid axis 'b': 1000000 values make 2000000 runs: at most 1000000");
  EXPECT_EQ(refusal("grid:\n  a: {from: 0, to: 1, steps: 1000}\n  b: {from: 0, to: 1, steps: 1000}\ncontrollers: [sf, ehgo]\n"),
            "dir/s.yaml: controllers: 2 values make 2000000 runs: at most 1000000");
}

// Nested YAML aliases expand exponentially (each level ten times the last: an 800-byte file spelled 10^7 nodes
// and took 10 s to walk): a document that expands past the limit is refused before it is walked.
TEST(SweepSpec, AliasesThatExpandPastTheLimitAreRefused) {
  std::string bomb = "set:\n  name: {l0: &l0 [x, x, x, x, x, x, x, x, x, x]";
  for (int i = 1; i < 7; ++i) {
    bomb += ", l" + std::to_string(i) + ": &l" + std::to_string(i) + " [";
    for (int j = 0; j < 10; ++j) bomb += (j ? ", *l" : "*l") + std::to_string(i - 1);
    bomb += "]";
  }
  bomb += "}\ngrid:\n  cable.length_m: [6]\n";
  ASSERT_LT(bomb.size(), 800u);
  const std::string m = refusal(bomb);
  EXPECT_EQ(m.rfind("dir/s.yaml: sweep: YAML aliases expand the file to more than 1048576 nodes (line 3)", 0), 0u) << m;
  // A few aliases that stay within the limit are a sweep file like any other.
  const SweepSpec s = parse("grid:\n  cable.length_m: &v [6, 8]\n  tool.mass_kg: *v\n");
  EXPECT_EQ(s.total_runs(), 4);
}

// {scale: <factor>, of: [...]}: a list times one drawn factor (the believed 3-D inertia); the factor's distribution
// as any number's, the list in the canonical JSON (so it is part of the sweep's hash); a planar sweep's JSON has
// no scale_of (its hash is unchanged).
TEST(SweepSpec, AScaledListParsesWithItsFactorAndList) {
  const SweepSpec s = parse(
      "monte_carlo: {runs: 2, seed: 1, vary: {tool.controller_model.inertia_kgm2: "
      "{scale: {normal: {mean: 1, std: 0.1, min: 0.8, max: 1.2}}, of: [0.03, 0.03, 0.05]}}}\n");
  const Distribution& d = s.monte_carlo->vary.at(0).dist;
  EXPECT_EQ(d.kind, Distribution::Kind::kNormal);
  EXPECT_EQ(d.lo, 0.8);
  EXPECT_EQ(d.hi, 1.2);
  EXPECT_EQ(d.of, (std::vector<double>{0.03, 0.03, 0.05}));
  const nlohmann::json j = to_json(s)["monte_carlo"]["vary"][0];
  EXPECT_EQ(j["scale_of"], nlohmann::json::array({0.03, 0.03, 0.05}));
  EXPECT_EQ(j["normal"]["min"], 0.8);
  EXPECT_FALSE(to_json(parse("monte_carlo: {runs: 2, seed: 1, vary: {tool.mass_kg: {uniform: [1, 2]}}}\n"))
                   ["monte_carlo"]["vary"][0]
                       .contains("scale_of"));
  EXPECT_EQ(refusal("monte_carlo: {runs: 2, seed: 1, vary: {k: {scale: {uniform: [1, 2]}, of: [1, x]}}}\n"),
            "dir/s.yaml: monte_carlo.vary 'k': of[1] = 'x': must be a finite number");
  EXPECT_EQ(refusal("monte_carlo: {runs: 2, seed: 1, vary: {k: {scale: {uniform: [1, 2]}, of: [1], by: 2}}}\n"),
            "dir/s.yaml: monte_carlo.vary 'k': 'by': unknown key (expected of, scale)");
  EXPECT_EQ(refusal("monte_carlo: {runs: 2, seed: 1, vary: {k: {scale: {uniform: [-1, 2]}, of: [1]}}}\n"),
            "dir/s.yaml: monte_carlo.vary 'k': scale factor's lower bound -1: must be > 0");
}
