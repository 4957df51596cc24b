#include "tandem/sweep/plan.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "tandem/core/controller.hpp"
#include "tandem/io/scenario_node.hpp"
#include "tandem/io/scenario_yaml.hpp"
#include "tandem/sweep/draws.hpp"

#ifndef TANDEM_VERSION
#define TANDEM_VERSION "unknown"
#endif

namespace tandem::sweep {

const char* version() { return TANDEM_VERSION; }

namespace {

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open scenario file '" + p.string() + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string shown(const std::string& text) { return "'" + (text.size() > 40 ? text.substr(0, 40) + "\u2026" : text) + "'"; }

}  // namespace

core::Scenario SweepPlan::load(const YAML::Node& tree) const {
  // The one scenario loader: exactly what a scenario file with these values would meet.
  core::Scenario s = io::parse_scenario_node(tree);
  // A sweep is over one dimension, the base scenario's (spec.cpp refuses a `dimension` key; this keeps any
  // other way out): the runner and results.csv's metrics are of that dimension.
  if (s.dimension != base_dimension_)
    throw std::invalid_argument("scenario.dimension = " + std::to_string(s.dimension) +
                                ": a sweep is over one dimension, the base scenario's (" +
                                std::to_string(base_dimension_) + ")");
  s.defaults_used.clear();  // a record of the file, not a parameter; runs are kept in memory by the thousand
  return s;
}

SweepPlan::SweepPlan(SweepSpec spec) : spec_(std::move(spec)) {
  const std::string file = spec_.file.string();
  // The base scenario alone, with the loader's own message (file name, key, line).
  try {
    base_dimension_ = io::load_scenario(spec_.scenario_path).dimension;
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(file + ": scenario: " + e.what());
  }
  check_scenario_keys(spec_, base_dimension_);  // before any tree: the key table
  base_tree_ = YAML::Load(read_text(spec_.scenario_path));
  const auto apply = [&](YAML::Node tree, const std::string& entry, const std::vector<PathStep>& path, const Value& v) {
    try {
      set_key(tree, path, v.node);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(file + ": " + entry + ": " + e.what());
    }
  };
  const auto check = [&](const YAML::Node& tree, const std::string& entry, const std::string& what) {
    try {
      return load(tree);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(file + ": " + entry + ": " + what + e.what());
    }
  };
  for (const auto& f : spec_.set) apply(base_tree_, f.entry, f.path, f.value);
  base_ = check(base_tree_, spec_.set.empty() ? "scenario" : "set", "");
  const auto check_alone = [&](const std::string& entry, const std::vector<std::vector<PathStep>>& paths,
                               const Value& v, const std::string& what) {
    YAML::Node tree = YAML::Clone(base_tree_);
    for (const auto& path : paths) apply(tree, entry, path, v);
    check(tree, entry, what + " " + shown(v.text) + ": ");
  };
  for (const auto& a : spec_.grid)
    for (const auto& v : a.values) check_alone(a.entry, a.paths, v, "value");
  if (spec_.monte_carlo) {
    for (const auto& m : spec_.monte_carlo->vary) {
      const Distribution& d = m.dist;
      if (d.kind == Distribution::Kind::kChoice) {
        for (const auto& v : d.choices) check_alone(m.entry, {m.path}, v, "choice");
      } else {
        check_alone(m.entry, {m.path}, distribution_value(d, d.lo), d.kind == Distribution::Kind::kUniform ? "lower bound" : "min");
        check_alone(m.entry, {m.path}, distribution_value(d, d.hi), d.kind == Distribution::Kind::kUniform ? "upper bound" : "max");
      }
    }
  }

  for (const auto& a : spec_.grid) columns_.push_back(a.key);
  if (spec_.monte_carlo)
    for (const auto& m : spec_.monte_carlo->vary) columns_.push_back(m.key);
  controller_column_ = true;
  for (const auto& a : spec_.grid)
    for (const auto& k : a.keys)
      if (k == "tool.controller") controller_column_ = false;
  if (spec_.monte_carlo)
    for (const auto& m : spec_.monte_carlo->vary)
      if (m.key == "tool.controller") controller_column_ = false;
  if (controller_column_) columns_.push_back("tool.controller");
}

std::vector<Value> SweepPlan::values(std::int64_t run) const {
  if (run < 0 || run >= total_runs()) throw std::out_of_range("run " + std::to_string(run) + " is not in the sweep");
  const std::int64_t draws = spec_.draws_per_point();
  std::int64_t point = run / draws;
  const std::int64_t draw = run % draws;
  std::vector<Value> out(spec_.grid.size());
  for (std::size_t a = spec_.grid.size(); a-- > 0;) {  // the last axis varies fastest
    const auto n = static_cast<std::int64_t>(spec_.grid[a].values.size());
    out[a] = spec_.grid[a].values[static_cast<std::size_t>(point % n)];
    point /= n;
  }
  if (spec_.monte_carlo)
    for (const auto& m : spec_.monte_carlo->vary) out.push_back(draw_value(m.dist, spec_.monte_carlo->seed, draw, m.key));
  if (controller_column_) {
    Value v;
    v.text = core::to_string(base_.tool.controller);
    v.node = YAML::Node(v.text);
    out.push_back(v);
  }
  return out;
}

std::optional<core::Scenario> SweepPlan::scenario(std::int64_t run, std::string* refusal) const {
  const std::vector<Value> vals = values(run);
  YAML::Node tree = YAML::Clone(base_tree_);
  std::size_t i = 0;
  for (const auto& a : spec_.grid) {
    for (const auto& path : a.paths) set_key(tree, path, vals[i].node);
    ++i;
  }
  if (spec_.monte_carlo)
    for (const auto& m : spec_.monte_carlo->vary) set_key(tree, m.path, vals[i++].node);
  try {
    return load(tree);
  } catch (const std::invalid_argument& e) {
    if (refusal) *refusal = e.what();
    return std::nullopt;
  }
}

std::string SweepPlan::window_column() const {
  for (const auto& a : spec_.grid)
    for (const auto& k : a.keys)
      if (k.rfind("metrics", 0) == 0) return "rms_error_window_m";
  if (spec_.monte_carlo)
    for (const auto& m : spec_.monte_carlo->vary)
      if (m.key.rfind("metrics", 0) == 0) return "rms_error_window_m";
  return base_.metrics.window_start_s == 5.0 && base_.metrics.window_end_s == 10.0 ? "rms_error_5_10_m"
                                                                                  : "rms_error_window_m";
}

nlohmann::json SweepPlan::identity() const {
  return {{"version", version()}, {"sweep", to_json(spec_)}, {"base_parameters", io::scenario_to_json(base_)}};
}

std::string SweepPlan::sweep_hash() const { return io::fnv1a64_hex(identity().dump()); }

}  // namespace tandem::sweep
