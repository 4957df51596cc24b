#pragma once
/// @file spec.hpp
/// A sweep file (YAML): a base scenario and the values its keys take across the runs.
/// ```yaml
/// scenario: ../scenarios/paper.yaml        # relative to the sweep file
/// name: eps                                # optional; default the file's stem
/// set: {guard.max_distance_m: 5.5}         # optional: fixed overrides of every run (not columns)
/// grid:                                    # optional: the runs are the product of the axes, first axis slowest
///   tool.ehgo.epsilon_s: {from: 0.1, to: 0.001, steps: 9, scale: log}    # or linear (the default)
///   control_period_s: {values: [0.002, 0.001], scale: log}               # or a plain list
///   tool.controller: [sf, ehgo]
///   disturbance_m:                         # several keys set to the same values: a name for the column and
///     keys: [base.disturbance.x.amplitude_m, base.disturbance.y.amplitude_m]      # the keys
///     values: [0, 0.1, 0.2]                # (or from, to, steps)
/// controllers: [sf, ehgo]                  # optional: the same as a last grid axis tool.controller
/// monte_carlo:                             # optional; with a grid, every grid point gets these runs
///   runs: 500
///   seed: 7
///   vary:
///     tool.mass_kg: {uniform: [1.2, 1.8]}
///     cable.length_m: {normal: {mean: 10, std: 0.5, min: 8, max: 12}}
///     base.mode: {choice: [kinematic, dynamic]}
///     tool.controller_model.inertia_kgm2: {scale: {uniform: [0.8, 1.2]}, of: [0.03, 0.03, 0.05]}  # a list
///                                          # times one drawn factor > 0 (3-D: the believed inertia vector)
/// limits: {max_error_m: 1.0}               # optional: a tracking error beyond this is a diverged run
/// ```
/// Every refusal names the file and the entry: "eps.yaml: grid axis 'tool.ehgo.epsilon_s': steps = 1: must be
/// an integer >= 2".
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "tandem/sweep/key_path.hpp"

namespace tandem::sweep {

/// Largest sweep file [bytes] and largest number of runs in one sweep.
inline constexpr std::size_t kMaxSweepFileBytes = 1024 * 1024;
inline constexpr std::int64_t kMaxRuns = 1'000'000;
/// Most nodes a sweep file's YAML may expand to, each alias counted as the nodes of its anchor's: about as many
/// as a file of kMaxSweepFileBytes can spell without aliases. Nested aliases expand exponentially (ten times a
/// level: 800 bytes spelled 10^7 nodes, which took 10 s to walk); a file past the limit is refused unwalked.
inline constexpr std::uint64_t kMaxSweepNodes = 1u << 20;

/// One value a key takes: the YAML node written into the scenario, its text in results.csv (the scalar as the
/// sweep file writes it, a generated number in shortest round-trip form, a list in YAML flow form), and its
/// number when it is one.
struct Value {
  YAML::Node node;
  std::string text;
  std::optional<double> number;
};
/// A value from a YAML node of the sweep file (the node is copied).
Value value_of(const YAML::Node& node);
/// A generated number: text in shortest round-trip form, which parses back to exactly v.
Value number_value(double v);

enum class Scale { kLinear, kLog };

struct Axis {
  std::string entry;  ///< how messages name it: "grid axis 'cable.length_m'", "controllers"
  std::string key;    ///< its name in the sweep file: the key path it sets, or its column's name with `keys`
  std::vector<std::string> keys;  ///< the key paths it sets (each to the same value): [key] unless `keys` lists them
  std::vector<std::vector<PathStep>> paths;
  std::vector<Value> values;
  Scale scale{Scale::kLinear};
  bool numeric() const;  ///< every value is a number
};

struct Distribution {
  enum class Kind { kUniform, kNormal, kChoice };
  Kind kind{Kind::kUniform};
  double lo{0.0}, hi{0.0};       ///< uniform: [lo, hi]; normal: truncated to [lo, hi] (min, max)
  double mean{0.0}, std{0.0};    ///< normal
  std::vector<Value> choices;    ///< choice: drawn with equal probability
  /// {scale: <uniform or normal>, of: [...]}: the value is this list times the drawn factor (one factor for all
  /// the elements, so their ratios are kept; see draws.hpp). Empty: the value is the drawn number.
  std::vector<double> of;
};

/// A key the sweep sets, a Fixed value or a Varied one: how messages name its entry ("set 'guard.max_distance_m'",
/// "monte_carlo.vary 'tool.mass_kg'"), the key path as the file writes it and its steps.
struct KeyEntry {
  std::string entry;
  std::string key;
  std::vector<PathStep> path;
};

struct Varied : KeyEntry {
  Distribution dist;
};

struct MonteCarlo {
  std::int64_t runs{0};
  std::uint64_t seed{0};
  std::vector<Varied> vary;
};

struct Fixed : KeyEntry {
  Value value;
};

struct Limits {
  double max_error_m{1.0};  ///< a step whose ||q1^d - q1|| exceeds this ends the run as diverged
};

struct SweepSpec {
  std::filesystem::path file;           ///< the sweep file as given (messages)
  std::filesystem::path scenario_path;  ///< the base scenario, resolved against the sweep file's folder
  std::string scenario_entry;           ///< the scenario entry as the file writes it
  std::string name;
  std::vector<Fixed> set;
  std::vector<Axis> grid;               ///< file order; `controllers` is the last axis
  std::optional<MonteCarlo> monte_carlo;
  Limits limits;

  std::int64_t grid_points() const;     ///< product of the axis sizes (1 without a grid)
  std::int64_t draws_per_point() const; ///< monte_carlo.runs (1 without)
  std::int64_t total_runs() const { return grid_points() * draws_per_point(); }
};

/// Reads and parses a sweep file. Throws std::invalid_argument naming the file and the entry (syntax, unknown or
/// duplicate key, empty axis, inverted or empty range, a normal without min and max, more than kMaxRuns runs
/// (refused at the axis that crosses the limit, before its values are made), aliases expanding past
/// kMaxSweepNodes, two entries setting one key, a `dimension` key: a sweep is over one dimension, its base scenario's; a scale factor that can be <= 0), std::runtime_error when it cannot be read. The scenario keys are checked
/// with the base scenario's dimension (check_scenario_keys) and their values by its loader (SweepPlan).
SweepSpec load_sweep(const std::filesystem::path& path);
/// The same from text; `file` names it in messages and anchors the relative scenario path.
SweepSpec parse_sweep(const std::string& text, const std::filesystem::path& file);

/// Checks every key path of the sweep (set, grid, monte_carlo.vary) against the scenario's key table
/// (core::scenario_keys) for a base scenario of `dimension`, before any run's tree is built: a path that no scenario
/// has ("<file>: grid axis 'tool.mas_kg': scenario.tool.mas_kg: unknown key") and a key that only the other
/// dimension's scenarios have ("... scenario.base.disturbance.z.amplitude_m: not a key of a dimension: 2 scenario
/// (a sweep is over one dimension, its base scenario's)") are refused naming the entry and the path. SweepPlan
/// calls it with its base scenario's dimension; loading each value stays the final check.
void check_scenario_keys(const SweepSpec& s, int dimension);

/// Canonical JSON of the sweep (as sweep.json records it; its hash identifies the sweep).
nlohmann::json to_json(const SweepSpec& s);

}  // namespace tandem::sweep
