#pragma once
/// @file plan.hpp
/// A sweep expanded against its base scenario: run i's values and scenario. Runs are numbered 0..N-1: the grid
/// points in row-major order (the first axis varies slowest), each followed by its Monte Carlo draws:
/// run = point * draws_per_point + draw. Draw j is the same at every grid point (a paired comparison: the
/// controllers of one draw meet the same model error) and depends only on (seed, j, key).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "tandem/core/scenario.hpp"
#include "tandem/sweep/spec.hpp"

namespace tandem::sweep {

class SweepPlan {
 public:
  /// Loads the base scenario with the scenario loader (io::load_scenario), applies `set`, then checks each
  /// value of each grid axis, each bound of each distribution and each choice alone on that base, through the
  /// loader: a value it refuses stops the sweep before anything runs. Throws std::invalid_argument naming the
  /// sweep file, the entry and the value, then the loader's message ("eps.yaml: grid axis 'tool.mass_kg':
  /// value '-1': scenario.tool.mass_kg = -1: must be > 0 and finite"; an unknown key: "... scenario.tool.mas_kg:
  /// unknown key"), std::runtime_error when the base scenario cannot be read.
  explicit SweepPlan(SweepSpec spec);

  const SweepSpec& spec() const { return spec_; }
  /// The base scenario with `set` applied.
  const core::Scenario& base() const { return base_; }
  std::int64_t total_runs() const { return spec_.total_runs(); }

  /// The columns of the swept values in results.csv: the grid axes, the varied keys, then tool.controller when
  /// neither sweeps it (every row names the controller it ran).
  const std::vector<std::string>& value_columns() const { return columns_; }
  /// Run `run`'s values, one per column.
  std::vector<Value> values(std::int64_t run) const;
  /// Run `run`'s scenario through the loader. A combination of values that the scenario checks refuse although
  /// each value passes alone (the domain guard refusing a waypoint out of a short cable's reach) is a refused
  /// run: nullopt, with the loader's message in *refusal. Not thread-safe (it edits a YAML tree).
  std::optional<core::Scenario> scenario(std::int64_t run, std::string* refusal) const;

  /// The name results.csv gives the window RMS: rms_error_5_10_m for the paper's window (unless swept),
  /// rms_error_window_m otherwise (as summary.json names it).
  std::string window_column() const;
  /// 16 hex digits identifying the sweep: its canonical JSON, the base scenario's every parameter and the
  /// tool's version. A resume or a merge refuses results of another sweep.
  std::string sweep_hash() const;
  /// The canonical JSON the hash is taken of.
  nlohmann::json identity() const;

 private:
  core::Scenario load(const YAML::Node& tree) const;

  SweepSpec spec_;
  YAML::Node base_tree_;  // the base scenario's tree with `set` applied
  core::Scenario base_;
  int base_dimension_{2};  // the base scenario file's: every run's (a sweep is over one dimension)
  std::vector<std::string> columns_;
  bool controller_column_{false};  // tool.controller is a column of its own (not swept)
};

/// The tool's version (the project's), in sweep.json and in the sweep's hash.
const char* version();

}  // namespace tandem::sweep
