// The table of scenario keys (tandem/core/scenario_keys.hpp) against the loader: every row is a key the loader
// takes in its dimensions and refuses in the other, every key the loader lists as defaulted is a row, in the
// table's order, and each row's unit is its name's.
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "scenario_text.hpp"
#include "tandem/core/scenario_keys.hpp"
#include "tandem/io/scenario_yaml.hpp"

using namespace tandem;
using core::KeyRow;

namespace {

std::vector<std::string> split(const std::string_view path) {
  std::vector<std::string> out;
  std::string part;
  std::istringstream in{std::string(path)};
  while (std::getline(in, part, '.')) out.push_back(part);
  return out;
}

// The row's default (Scenario{}'s field; a believed value's is the plant's) as a YAML value.
std::string default_yaml(const KeyRow& r) {
  const core::Scenario s{};
  std::ostringstream o;
  o.precision(17);
  std::visit(
      [&](const auto& f) {
        using F = std::decay_t<decltype(f)>;
        if constexpr (std::is_same_v<F, core::Number> || std::is_same_v<F, core::Integer>) o << f.f.get(s);
        else if constexpr (std::is_same_v<F, core::Text>) o << f.f.get(s);
        else if constexpr (std::is_same_v<F, core::Point2>) o << "[" << f.f.get(s).x() << ", " << f.f.get(s).y() << "]";
        else if constexpr (std::is_same_v<F, core::Point3>)
          o << "[" << f.f.get(s).x() << ", " << f.f.get(s).y() << ", " << f.f.get(s).z() << "]";
        else if constexpr (std::is_same_v<F, core::Believed>) o << f.plant(s);
        else if constexpr (std::is_same_v<F, core::Believed3>)
          o << "[" << f.plant(s).x() << ", " << f.plant(s).y() << ", " << f.plant(s).z() << "]";
        else if constexpr (std::is_same_v<F, core::Choice>) o << f.names[static_cast<std::size_t>(f.get(s))];
        else if constexpr (std::is_same_v<F, core::Interval>) o << "[" << f.start.get(s) << ", " << f.end.get(s) << "]";
        else if constexpr (std::is_same_v<F, core::Axis>) o << "{kind: off}";
        else o << "[]";  // a waypoint list
      },
      r.field);
  return o.str();
}

// A scenario of `dimension` (a dynamic base, so that the base's keys matter) with `path` set to `value`.
std::string with_key(int dimension, std::string_view path, const std::string& value) {
  YAML::Node root = YAML::Load("{name: keys, base: {mode: dynamic}}");
  if (dimension == 3) root["dimension"] = 3;
  const auto parts = split(path);
  YAML::Node n = root;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    if (!n[parts[i]]) n[parts[i]] = YAML::Node(YAML::NodeType::Map);
    n.reset(n[parts[i]]);  // rebinds (operator= would assign the mapping's content)
  }
  n[parts.back()] = YAML::Load(value);
  YAML::Emitter e;
  e << root;
  return e.c_str();
}

std::vector<std::string> rows_listed_as_defaults(int dimension) {
  std::vector<std::string> out;
  for (const KeyRow& r : core::scenario_keys())
    if (core::has_dimension(r.dims, dimension) && r.matters != core::Matters::kNever &&
        r.matters != core::Matters::kSectionGiven && r.path != "name" &&
        r.path != "base.mode")  // the two keys with_key writes
      out.push_back("scenario." + std::string(r.path));
  return out;
}

}  // namespace

// Each row, set to its default in a file of each of its dimensions, is taken (no longer listed as defaulted, the
// same hash as the file without it); in a file of the other dimension, a key that dimension lacks is refused.
TEST(ScenarioKeys, EveryRowIsAKeyTheLoaderTakesInItsDimensionsAndRefusesInTheOther) {
  for (const KeyRow& r : core::scenario_keys()) {
    for (const int dim : {2, 3}) {
      const std::string text = with_key(dim, r.path, default_yaml(r));
      SCOPED_TRACE(std::string(r.path) + " in dimension " + std::to_string(dim) + ":\n" + text);
      if (core::has_dimension(r.dims, dim)) {
        const core::Scenario s = io::parse_scenario(text);
        const std::string key = "scenario." + std::string(r.path);
        EXPECT_EQ(std::find(s.defaults_used.begin(), s.defaults_used.end(), key), s.defaults_used.end());
        const core::Scenario plain = io::parse_scenario(with_key(dim, "name", "keys"));
        if (r.path != "dimension" && r.path != "name" && r.path != "base.mode") EXPECT_EQ(io::scenario_hash(s), io::scenario_hash(plain));
      } else if (!core::find_key(r.path, dim)) {
        EXPECT_NE(test::scenario_error(text).find("scenario." + std::string(r.path) + " = "), std::string::npos)
            << test::scenario_error(text);
        EXPECT_NE(test::scenario_error(text).find("only in a 3-D scenario"), std::string::npos);
      }
    }
  }
}

// A file that omits everything lists every key whose default matters, each a row, in the table's order.
TEST(ScenarioKeys, TheKeysAFileOmitsAreTheTablesRowsInItsOrder) {
  for (const int dim : {2, 3}) {
    const core::Scenario s = io::parse_scenario(with_key(dim, "name", "keys"));
    EXPECT_EQ(io::join_keys(s.defaults_used), io::join_keys(rows_listed_as_defaults(dim))) << "dimension " << dim;
  }
  // tool.controller_model.*: listed only when the file has the section.
  const core::Scenario given = io::parse_scenario(with_key(3, "tool.controller_model.mass_kg", "1.5"));
  EXPECT_NE(io::join_keys(given.defaults_used).find("scenario.tool.controller_model.inertia_kgm2"), std::string::npos);
}

// Every key of the committed scenario files, which write nearly all of them, is a row of its dimension.
TEST(ScenarioKeys, EveryKeyOfTheCommittedScenariosIsARow) {
  const std::function<void(const YAML::Node&, const std::string&, int)> walk = [&](const YAML::Node& n,
                                                                                 const std::string& path, int dim) {
    if (n.IsMap() && (path.empty() || core::classify_key_path(path, dim) != core::PathKind::kKnown || !core::find_key(path, dim))) {
      for (const auto& kv : n) walk(kv.second, path.empty() ? kv.first.Scalar() : path + "." + kv.first.Scalar(), dim);
      return;
    }
    if (n.IsSequence() && core::find_key(path, dim) == nullptr) return;  // inside a point: its key was classified
    EXPECT_EQ(core::classify_key_path(path, dim), core::PathKind::kKnown) << path << " (dimension " << dim << ")";
    if (n.IsSequence())
      for (std::size_t i = 0; i < n.size(); ++i)
        if (n[i].IsMap())
          for (const auto& kv : n[i]) {
            const std::string element = path + "[" + std::to_string(i) + "]." + kv.first.Scalar();
            EXPECT_EQ(core::classify_key_path(element, dim), core::PathKind::kKnown) << element;
          }
  };
  for (const char* file : {"paper.yaml", "paper_model_error.yaml", "dynamic_base.yaml", "paper3d.yaml", "dynamic_base3d.yaml"}) {
    const YAML::Node root = YAML::Load(test::scenario_text(file));
    walk(root, "", root["dimension"] ? root["dimension"].as<int>() : 2);
  }
}

TEST(ScenarioKeys, PathsAreClassifiedAsASweepWritesThem) {
  using core::PathKind;
  EXPECT_EQ(core::classify_key_path("tool.ehgo.epsilon_s", 2), PathKind::kKnown);
  EXPECT_EQ(core::classify_key_path("tool.ehgo", 3), PathKind::kKnown);  // a section
  EXPECT_EQ(core::classify_key_path("tool.waypoints[0].position_m[1]", 2), PathKind::kKnown);
  EXPECT_EQ(core::classify_key_path("tool.waypoints[0].yaw_rad", 3), PathKind::kKnown);
  EXPECT_EQ(core::classify_key_path("tool.waypoints[0].yaw_rad", 2), PathKind::kOtherDimension);
  EXPECT_EQ(core::classify_key_path("base.disturbance.z.amplitude_m", 2), PathKind::kOtherDimension);
  EXPECT_EQ(core::classify_key_path("base.disturbance.y.amplitude_n", 2), PathKind::kKnown);
  EXPECT_EQ(core::classify_key_path("base.max_thrust_n", 2), PathKind::kOtherDimension);
  EXPECT_EQ(core::classify_key_path("tool.inertia_kgm2[2]", 3), PathKind::kKnown);
  EXPECT_EQ(core::classify_key_path("metrics.window_s[1]", 2), PathKind::kKnown);
  EXPECT_EQ(core::classify_key_path("tool.mass", 2), PathKind::kUnknown);
  EXPECT_EQ(core::classify_key_path("tool.ehgo.epsilon", 3), PathKind::kUnknown);
  EXPECT_EQ(core::classify_key_path("tool.waypoints[0].speed_mps", 3), PathKind::kUnknown);
  EXPECT_EQ(core::classify_key_path("base.disturbance.w", 3), PathKind::kUnknown);
  EXPECT_EQ(core::classify_key_path("cable.length_mm", 2), PathKind::kUnknown);
}

// Units in names: each row's and each part key's unit is what its name's suffix says.
TEST(ScenarioKeys, EachRowsUnitIsItsNamesSuffix) {
  for (const KeyRow& r : core::scenario_keys()) {
    const std::string_view name = r.path.substr(r.path.rfind('.') == std::string_view::npos ? 0 : r.path.rfind('.') + 1);
    EXPECT_EQ(r.unit, core::unit_of_name(name)) << r.path;
    EXPECT_FALSE(r.what.empty()) << r.path;
  }
  for (const auto parts : {core::waypoint_keys(), core::disturbance_axis_keys()})
    for (const core::PartKey& p : parts) EXPECT_EQ(p.unit, core::unit_of_name(p.key)) << p.key;
  EXPECT_EQ(core::unit_of_name("k1_per_s2"), "1/s^2");
  EXPECT_EQ(core::unit_of_name("max_sigma_beta_radps2"), "rad/s^2");
  EXPECT_EQ(core::unit_of_name("rho1"), "");
}
