#include <gtest/gtest.h>

#include <yaml-cpp/yaml.h>

#include "tandem/sweep/key_path.hpp"

using namespace tandem::sweep;

TEST(KeyPath, ParsesKeysAndIndices) {
  const auto p = parse_key_path("tool.waypoints[0].position_m[1]");
  ASSERT_EQ(p.size(), 5u);
  EXPECT_EQ(std::get<std::string>(p[0]), "tool");
  EXPECT_EQ(std::get<std::string>(p[1]), "waypoints");
  EXPECT_EQ(std::get<std::size_t>(p[2]), 0u);
  EXPECT_EQ(std::get<std::string>(p[3]), "position_m");
  EXPECT_EQ(std::get<std::size_t>(p[4]), 1u);
  EXPECT_EQ(parse_key_path("duration_s").size(), 1u);
}

TEST(KeyPath, RefusesMalformedPathsNamingThem) {
  for (const char* bad : {"", "tool..mass_kg", ".tool", "tool.", "tool.mass kg", "tool[x]", "tool[", "tool[]", "a.b-c"}) {
    try {
      parse_key_path(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("key path '") + bad + "'"), std::string::npos) << e.what();
    }
  }
}

TEST(KeyPath, SetsExistingAndCreatesMissingSections) {
  YAML::Node root = YAML::Load("tool: {mass_kg: 1.5, waypoints: [{position_m: [7, 2]}]}\n");
  set_key(root, parse_key_path("tool.mass_kg"), YAML::Node("1.6"));
  set_key(root, parse_key_path("metrics.window_s"), YAML::Load("[1, 2]"));
  set_key(root, parse_key_path("tool.waypoints[0].position_m[1]"), YAML::Node("3"));
  EXPECT_EQ(root["tool"]["mass_kg"].Scalar(), "1.6");
  EXPECT_EQ(root["metrics"]["window_s"][1].Scalar(), "2");
  EXPECT_EQ(root["tool"]["waypoints"][0]["position_m"][1].Scalar(), "3");
  EXPECT_EQ(root["tool"]["waypoints"][0]["position_m"][0].Scalar(), "7");  // its neighbour untouched
}

TEST(KeyPath, RefusesStepsThroughValuesAndMissingElements) {
  YAML::Node root = YAML::Load("cable: {length_m: 10}\ntool: {waypoints: [{duration_s: 5}]}\n");
  EXPECT_THROW(set_key(root, parse_key_path("cable.length_m.x"), YAML::Node("1")), std::invalid_argument);
  EXPECT_THROW(set_key(root, parse_key_path("tool.waypoints[1].duration_s"), YAML::Node("1")), std::invalid_argument);
  EXPECT_THROW(set_key(root, parse_key_path("cable[0]"), YAML::Node("1")), std::invalid_argument);
  try {
    set_key(root, parse_key_path("cable.length_m.x"), YAML::Node("1"));
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "'cable.length_m' is not a section (a mapping): it has no key 'x'");
  }
}

TEST(KeyPath, TheValueIsCopiedNotShared) {
  YAML::Node root = YAML::Load("a: 1\nb: 2\n");
  YAML::Node v = YAML::Load("[1, 2]");
  set_key(root, parse_key_path("a"), v);
  v[0] = "9";
  EXPECT_EQ(root["a"][0].Scalar(), "1");
}

TEST(KeyPath, Overlap) {
  EXPECT_TRUE(paths_overlap(parse_key_path("tool.ehgo"), parse_key_path("tool.ehgo.epsilon_s")));
  EXPECT_TRUE(paths_overlap(parse_key_path("tool.mass_kg"), parse_key_path("tool.mass_kg")));
  EXPECT_FALSE(paths_overlap(parse_key_path("tool.mass_kg"), parse_key_path("tool.inertia_kgm2")));
  EXPECT_FALSE(paths_overlap(parse_key_path("tool.waypoints[0]"), parse_key_path("tool.waypoints[1]")));
}
