#pragma once
/// @file recorder.hpp
/// Writes a run folder: tool.csv, base.csv, cable.csv (one row per control step), and computes the
/// tracking metrics. The same recorder serves tandem-sim and tandem-ground-station, so that their files
/// are byte-identical for identical samples. Numbers are written in shortest round-trip form.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "tandem/core/samples.hpp"
#include "tandem/core/scenario.hpp"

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

/// Accumulates ||q1^d - q1|| over the whole run and over 5 s <= t <= 10 s.
class MetricsAccumulator {
 public:
  void add(const core::StepRecord& r);
  TrackingMetrics result() const;

 private:
  double sum_sq_{0.0}, sum_sq_5_10_{0.0}, max_{0.0}, last_{0.0};
  std::int64_t n_{0}, n_5_10_{0}, non_finite_{0};
};

class RunRecorder {
 public:
  /// Creates dir (and parents) and the three CSV files with their headers. Throws std::runtime_error.
  RunRecorder(const std::filesystem::path& dir, const core::Scenario& scenario);
  ~RunRecorder();
  RunRecorder(const RunRecorder&) = delete;
  RunRecorder& operator=(const RunRecorder&) = delete;

  /// Appends one row to each file. Rows reach the disk at least every flush_every steps.
  void record(const core::StepRecord& r);
  void flush();
  TrackingMetrics metrics() const { return metrics_.result(); }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  int segments_;
  std::ofstream tool_, base_, cable_;
  std::string buf_;
  MetricsAccumulator metrics_;
  std::int64_t since_flush_{0};
};

/// summary.json: {"scenario", "scenario_hash", "controllers": {name: metrics}, "parameters", ...extra}.
void write_summary(const std::filesystem::path& dir, const core::Scenario& scenario,
                   const std::map<std::string, TrackingMetrics>& per_controller, const nlohmann::json& extra);

/// tracking.png like the paper's Fig. 2 (x and y tracking; error of each controller), drawn by gnuplot
/// from the runs' tool.csv files (controller name -> folder holding tool.csv). Returns false with a
/// reason in *why when gnuplot is unavailable or fails (the CSV and JSON files are unaffected).
bool write_tracking_plot(const std::filesystem::path& png, const std::map<std::string, std::filesystem::path>& runs,
                         std::string* why);

}  // namespace tandem::io
