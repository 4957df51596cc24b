// docs/MODEL.md's key tables against the scenario's key table (tandem/core/scenario_keys.hpp): the table of every
// key (key, dimensions, unit, default, what) is the key table rendered, row for row, and each key of the
// "Three dimensions" table is a key of a 3-D scenario. A key added, renamed or given another default or unit
// without its line in MODEL.md fails here (the expected table is printed, to paste).
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tandem/core/scenario_keys.hpp"

using namespace tandem;

namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}
std::string vec(const auto& v) {
  std::string out = "[";
  for (int i = 0; i < v.size(); ++i) out += (i ? ", " : "") + number(v[i]);
  return out + "]";
}

// A row's default, from Scenario{} (a believed value's: its plant's key).
std::string default_text(const core::KeyRow& r) {
  const core::Scenario s{};
  return std::visit(
      [&](const auto& f) -> std::string {
        using F = std::decay_t<decltype(f)>;
        if constexpr (std::is_same_v<F, core::Number>) return number(f.f.get(s));
        else if constexpr (std::is_same_v<F, core::Integer>) return std::to_string(f.f.get(s));
        else if constexpr (std::is_same_v<F, core::Text>) return f.f.get(s);
        else if constexpr (std::is_same_v<F, core::Point2> || std::is_same_v<F, core::Point3>) return vec(f.f.get(s));
        else if constexpr (std::is_same_v<F, core::Believed> || std::is_same_v<F, core::Believed3>)
          return "`" + std::string(f.plant_key) + "`";
        else if constexpr (std::is_same_v<F, core::Choice>) return std::string(f.names[static_cast<std::size_t>(f.get(s))]);
        else if constexpr (std::is_same_v<F, core::Interval>)
          return "[" + number(f.start.get(s)) + ", " + number(f.end.get(s)) + "]";
        else if constexpr (std::is_same_v<F, core::Axis>) return "off";
        else return "none";
      },
      r.field);
}

std::string dims_text(core::Dims d) {
  return d == core::Dims::kBoth ? "both" : d == core::Dims::kPlanar ? "planar" : "3-D";
}

std::vector<std::string> rendered() {
  std::vector<std::string> out{"| key | dimensions | unit | default | what |", "|---|---|---|---|---|"};
  for (const core::KeyRow& r : core::scenario_keys())
    out.push_back("| `" + std::string(r.path) + "` | " + dims_text(r.dims) + " | " + std::string(r.unit) + " | " +
                  default_text(r) + " | " + std::string(r.what) + " |");
  return out;
}

std::vector<std::string> model_md_lines() {
  std::ifstream f(std::string(TANDEM_SOURCE_DIR) + "/docs/MODEL.md");
  std::vector<std::string> lines;
  for (std::string line; std::getline(f, line);) lines.push_back(line);
  return lines;
}

// The lines of the table whose header is `header`, header included (empty when MODEL.md has none).
std::vector<std::string> table_at(const std::vector<std::string>& lines, const std::string& header) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < lines.size(); ++i)
    if (lines[i] == header) {
      for (std::size_t j = i; j < lines.size() && !lines[j].empty() && lines[j][0] == '|'; ++j) out.push_back(lines[j]);
      break;
    }
  return out;
}

}  // namespace

TEST(ScenarioKeysDocs, MODELmdsKeyTableIsTheKeyTable) {
  const std::vector<std::string> want = rendered();
  const std::vector<std::string> got = table_at(model_md_lines(), want.front());
  std::string table;
  for (const auto& line : want) table += line + "\n";
  ASSERT_FALSE(got.empty()) << "docs/MODEL.md has no table headed '" << want.front() << "'; it should read:\n" << table;
  EXPECT_EQ(got, want) << "docs/MODEL.md's key table should read:\n" << table;
}

TEST(ScenarioKeysDocs, EachKeyOfMODELmdsThreeDimensionsTableIsAKeyOfA3dScenario) {
  const std::vector<std::string> rows = table_at(model_md_lines(), "| key | 3-D form | default | rule |");
  ASSERT_GT(rows.size(), 10u);
  for (std::size_t i = 2; i < rows.size(); ++i) {
    const auto a = rows[i].find('`'), b = rows[i].find('`', a + 1);
    ASSERT_NE(b, std::string::npos) << rows[i];
    std::string key = rows[i].substr(a + 1, b - a - 1);
    if (const auto brace = key.find(".{"); brace != std::string::npos) key = key.substr(0, brace) + ".x";  // {x, y, z}
    EXPECT_EQ(core::classify_key_path(key, 3), core::PathKind::kKnown) << rows[i];
    // A key's default column gives the table's default, then nothing, a remark in parentheses, or the key's unit.
    const core::KeyRow* row = core::find_key(key, 3);
    if (!row || key != rows[i].substr(a + 1, b - a - 1)) continue;  // a section or an element: no row of its own
    std::vector<std::string> cells;
    for (std::size_t at = 1, bar; (bar = rows[i].find(" |", at)) != std::string::npos; at = bar + 2)
      cells.push_back(rows[i].substr(at + 1, bar - at - 1));
    ASSERT_EQ(cells.size(), 4u) << rows[i];
    const std::string want = default_text(*row), shown = cells[2];
    ASSERT_EQ(shown.substr(0, want.size()), want) << key << ": MODEL.md says '" << shown << "'";
    const std::string rest = shown.substr(want.size());
    if (!rest.empty() && rest.rfind(" (", 0) != 0) EXPECT_EQ(rest, " " + std::string(row->unit)) << key;
  }
}
