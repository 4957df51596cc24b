#pragma once
/// @file metrics.hpp
/// Tracking metrics of a run: RMS, maximum and final ||q1^d - q1||, accumulated step by step. The
/// recorder feeds it while it writes rows, its resume from the rows read back.
#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "tandem/core/samples.hpp"
#include "tandem/core/samples3d.hpp"

namespace tandem::io {

/// rms, max and final are of the tracked steps (steps - non_finite_values) and mean nothing without one; the
/// window RMS is of the window_steps among them and means nothing without one (a run shorter than the window, or
/// stopped before it): there they stay 0 and the JSON and the console say null / n/a.
struct TrackingMetrics {
  double rms_error_m{0.0};
  double max_error_m{0.0};
  double rms_error_5_10_m{0.0};  ///< RMS over the window below (the paper's 5-10 s unless the scenario says else)
  double window_start_s{5.0};     ///< scenario.metrics.window_s
  double window_end_s{10.0};
  double final_error_m{0.0};
  std::int64_t steps{0};
  std::int64_t non_finite_values{0};
  std::int64_t window_steps{0};  ///< tracked steps in the window

  bool tracked() const { return steps > non_finite_values; }
  bool window_tracked() const { return window_steps > 0; }
};
/// The metrics by name; the window RMS is "rms_error_5_10_m" for the paper's window, "rms_error_window_m"
/// for another, with its bounds beside it in "rms_window_s": [start, end]. A value that means nothing is null.
nlohmann::json to_json(const TrackingMetrics& m);
/// The console line of a controller's metrics ("  ehgo rms 0.00783 m  max ... rms(5-10 s) ... final ...", each
/// value that means nothing "n/a"), with its newline: tandem-sim's and the ground station's report.
std::string metrics_line(const std::string& controller, const TrackingMetrics& m);

/// Accumulates ||q1^d - q1|| over the whole run and over a window start <= t <= end (the paper's 5-10 s by
/// default; the recorder takes scenario.metrics.window_s). A step whose error, sigma_hat,
/// thrust, cable force on the tool or base position is not finite counts in non_finite_values instead.
class MetricsAccumulator {
 public:
  MetricsAccumulator() = default;
  MetricsAccumulator(double window_start_s, double window_end_s)
      : window_start_s_(window_start_s), window_end_s_(window_end_s) {}
  void add(const core::StepRecord& r);
  /// The same for a step whose cable sample or base sample is missing: the finiteness of the cable force on
  /// the tool (N) and of the base position (m) is checked only for the parts given.
  void add(const core::VehicleSample& tool, const core::ToolTelemetry& telemetry,
           const std::optional<core::Vec2>& cable_force_on_tool_n, const std::optional<core::Vec2>& p_base_m);
  /// A 3-D step: the same metrics of |q1^d - q1| in space. with_cable / with_base false: a real-time step whose
  /// cable or base sample is missing, whose finiteness is then not checked.
  void add(const core::StepRecord3& r, bool with_cable = true, bool with_base = true);
  TrackingMetrics result() const;

 private:
  void add_error(double t_s, double error_m, bool finite);
  double window_start_s_{5.0}, window_end_s_{10.0};
  double sum_sq_{0.0}, sum_sq_5_10_{0.0}, max_{0.0}, last_{0.0};
  std::int64_t n_{0}, n_5_10_{0}, non_finite_{0};
};

}  // namespace tandem::io
