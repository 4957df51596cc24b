#pragma once
/// @file recorder.hpp
/// Writes a run folder: tool.csv, base.csv, cable.csv (one row per control step), and computes the
/// tracking metrics. The same recorder serves tandem-sim and tandem-ground-station, so that their files
/// are byte-identical for identical samples. Numbers are written in shortest round-trip form.
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "tandem/core/samples.hpp"
#include "tandem/core/scenario.hpp"
#include "tandem/io/out_file.hpp"

namespace tandem::io {

struct TrackingMetrics {
  double rms_error_m{0.0};
  double max_error_m{0.0};
  double rms_error_5_10_m{0.0};
  double final_error_m{0.0};
  std::int64_t steps{0};
  std::int64_t non_finite_values{0};
};
nlohmann::json to_json(const TrackingMetrics& m);

/// Accumulates ||q1^d - q1|| over the whole run and over 5 s <= t <= 10 s. A step whose error, sigma_hat,
/// thrust, cable force on the tool or base position is not finite counts in non_finite_values instead.
class MetricsAccumulator {
 public:
  void add(const core::StepRecord& r);
  /// The same for a step whose cable sample or base sample is missing: the finiteness of the cable force on
  /// the tool (N) and of the base position (m) is checked only for the parts given.
  void add(const core::VehicleSample& tool, const core::ToolTelemetry& telemetry,
           const std::optional<core::Vec2>& cable_force_on_tool_n, const std::optional<core::Vec2>& p_base_m);
  TrackingMetrics result() const;

 private:
  double sum_sq_{0.0}, sum_sq_5_10_{0.0}, max_{0.0}, last_{0.0};
  std::int64_t n_{0}, n_5_10_{0}, non_finite_{0};
};

/// One step as far as it arrived (a participant may have stopped publishing). All parts belong to the same step.
struct PartialRecord {
  std::optional<core::VehicleSample> tool, base;
  std::optional<core::CableSample> cable;
  std::optional<core::ToolTelemetry> telemetry;
};

/// Steps whose row a recorder could not write, per file (record() calls with that row's parts missing).
struct RowGaps {
  std::int64_t tool{0}, base{0}, cable{0};
};

class RunRecorder {
 public:
  /// Creates dir (and parents) and the three CSV files with their headers (existing files are truncated).
  /// Throws std::runtime_error. Claiming the folder (io::claim_run_folder) is the caller's business.
  RunRecorder(const std::filesystem::path& dir, const core::Scenario& scenario);

  /// Continues the run folder dir written by a recorder for the same scenario: checks the three headers,
  /// cuts off a partial last line (a process killed mid-write), rebuilds the tracking metrics from the rows
  /// of tool.csv (the base-position check from base.csv, matched by step) and opens the files for appending.
  /// *last_step (if not null) receives the largest step in tool.csv, -1 if it has no rows. Throws
  /// std::runtime_error naming the folder or file when it is missing, its header differs, or a row of
  /// tool.csv / base.csv cannot be parsed (with the line number); the files are unchanged then.
  /// gaps() of the result counts only this recorder's own record() calls.
  static std::unique_ptr<RunRecorder> resume(const std::filesystem::path& dir, const core::Scenario& scenario,
                                             std::int64_t* last_step);
  ~RunRecorder();
  RunRecorder(const RunRecorder&) = delete;
  RunRecorder& operator=(const RunRecorder&) = delete;

  /// Appends one row to each file. Rows reach the disk at least every flush_every steps.
  /// A failed write throws std::runtime_error naming the file and the OS error ("cannot write
  /// 'runs/x/tool.csv': No space left on device"); the files then hold complete lines only.
  void record(const core::StepRecord& r);
  /// Writes what the parts allow, byte-identical to record(StepRecord) when all are present:
  /// - tool.csv iff tool and telemetry are present; cable_f{x,y}_on_tool_n left empty without cable;
  /// - base.csv iff base is present; cable_f{x,y}_on_base_n left empty without cable;
  /// - cable.csv iff cable is present.
  /// The metrics take the step iff tool and telemetry are present. Each row not written counts in gaps().
  void record(const PartialRecord& r);
  /// Writes the buffered rows; throws like record().
  void flush();
  /// flush() and close the three files, checked; throws like record(). The destructor closes too, unchecked.
  void close();
  TrackingMetrics metrics() const { return metrics_.result(); }
  RowGaps gaps() const { return gaps_; }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  struct Resumed {};
  RunRecorder(Resumed, const std::filesystem::path& dir, const core::Scenario& scenario);
  void count_row();

  std::filesystem::path dir_;
  int segments_;
  OutFile tool_, base_, cable_;
  std::string buf_;
  MetricsAccumulator metrics_;
  RowGaps gaps_;
  std::int64_t since_flush_{0};
};

/// summary.json: {"scenario", "scenario_hash", "controllers": {name: metrics}, "parameters", ...extra}.
/// Written whole or not at all (write_file_atomically); throws std::runtime_error naming the file and the OS error.
void write_summary(const std::filesystem::path& dir, const core::Scenario& scenario,
                   const std::map<std::string, TrackingMetrics>& per_controller, const nlohmann::json& extra);

/// tracking.png like the paper's Fig. 2 (x and y tracking; error of each controller), drawn by gnuplot
/// from the runs' tool.csv files (controller name -> folder holding tool.csv). Returns false with a
/// reason in *why when gnuplot is unavailable or fails, or when a path cannot be written into a gnuplot script
/// (a newline in it); the CSV and JSON files are unaffected. gnuplot runs without a shell, its script
/// (tracking.gp, beside png) quotes every path. Throws std::runtime_error when tracking.gp cannot be written.
bool write_tracking_plot(const std::filesystem::path& png, const std::map<std::string, std::filesystem::path>& runs,
                         std::string* why);

}  // namespace tandem::io
