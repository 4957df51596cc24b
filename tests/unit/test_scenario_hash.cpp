// The scenario's canonical JSON and its hash, pinned: the hashes below were computed from the JSON writer and
// the parser as they were before the scenario keys were declared in one table (common/core scenario_keys), so
// the switch to the table's walk is shown to leave every run's identity (summary.json's scenario_hash, the
// DDS run hash) unchanged. Each case is a committed scenario file, or one with keys the files do not exercise
// (the other disturbance kinds, the believed 3-D inertia, defaults only).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "scenario_text.hpp"
#include "tandem/io/scenario_yaml.hpp"

using namespace tandem;

namespace {

struct Pinned {
  const char* what;
  std::string yaml;
  const char* hash;
};

std::string file(const char* name) { return test::scenario_text(name); }

std::vector<Pinned> pinned() {
  const std::string p3 = file("paper3d.yaml"), d3 = file("dynamic_base3d.yaml"), p2 = file("paper.yaml");
  return {
      {"paper.yaml", p2, "8877bd1fd2470570"},
      {"paper_model_error.yaml", file("paper_model_error.yaml"), "7e2203ebbea51c39"},
      {"dynamic_base.yaml", file("dynamic_base.yaml"), "8dc01df797e5c253"},
      {"paper3d.yaml", p3, "9f2f81dc76858599"},
      {"dynamic_base3d.yaml", d3, "cd6bcb47545a28e0"},
      {"defaults only, planar", "name: d\n", "23e5e74c5d4229c2"},
      {"defaults only, 3-D", "name: d\ndimension: 3\n", "31796572202e765e"},
      {"dynamic base, defaults only, planar", "name: d\nbase: {mode: dynamic}\n", "22e4cc2adc68121c"},
      {"dynamic base, defaults only, 3-D", "name: d\ndimension: 3\nbase: {mode: dynamic}\n", "bb280fd5998217e7"},
      {"paper3d, a believed inertia and mass",
       test::replace_first(p3, "controller: ehgo",
                           "controller: sf\n  controller_model: {mass_kg: 1.4, inertia_kgm2: [0.036, 0.04, 0.06]}"),
       "fec295e592e8a042"},
      {"paper3d, steps on y and z",
       test::replace_first(
           test::replace_first(p3, "y: \\{kind: sinusoid[^}]*\\}", "y: {kind: step, amplitude_m: 0.05, start_s: 1.0}"),
           "z: \\{kind: sinusoid[^}]*\\}", "z: {kind: off}"),
       "0f8e21e97d9303ae"},
      {"dynamic_base3d, a turned base and two yawed waypoints",
       test::replace_first(test::replace_first(d3, "hover_yaw_rad: 0.0", "hover_yaw_rad: 0.5"),
                           "- \\{position_m: \\[7.0, 1.5, 2.0\\], duration_s: 5.0, yaw_rad: 0.0\\}",
                           "- {position_m: [7.0, 1.5, 2.0], duration_s: 3.0, yaw_rad: 0.3}\n"
                           "    - {position_m: [6.0, 1.0, 2.0], duration_s: 2.0}"),
       "783ab07515812c3a"},
      {"paper, a step on x and y off, sf, two waypoints",
       test::replace_first(
           test::replace_first(
               test::replace_first(p2, "x: \\{kind: sinusoid[^}]*\\}", "x: {kind: step, amplitude_m: 0.05, start_s: 2.0}"),
               "y: \\{kind: sinusoid[^}]*\\}", "y: {kind: off}"),
           "- \\{position_m: \\[7.0, 2.0\\], duration_s: 5.0\\}",
           "- {position_m: [7.0, 2.0], duration_s: 3.0}\n    - {position_m: [6.0, 1.0], duration_s: 2.0}"),
       "7affb441a08467de"},
  };
}

}  // namespace

TEST(ScenarioHash, TheCanonicalJsonOfEachScenarioIsPinnedAcrossTheKeyTable) {
  for (const Pinned& p : pinned()) {
    const core::Scenario s = io::parse_scenario(p.yaml);
    EXPECT_EQ(io::scenario_hash(s), p.hash) << p.what << ": " << io::scenario_to_json(s).dump();
  }
}

// The hash is of the JSON's text: equal hashes are equal JSON (the test above would catch a changed value).
TEST(ScenarioHash, TheHashIsTheFnv1aOfTheDumpedJson) {
  const core::Scenario s = io::parse_scenario(file("paper.yaml"));
  EXPECT_EQ(io::scenario_hash(s), io::fnv1a64_hex(io::scenario_to_json(s).dump()));
}
