#pragma once
/// @file metrics.hpp
/// Tracking metrics of a run: RMS, maximum and final ||q1^d - q1||, accumulated step by step. The
/// recorder feeds it while it writes rows, its resume from the rows read back.
#include <cstdint>
#include <optional>

#include <nlohmann/json.hpp>

#include "tandem/core/samples.hpp"
#include "tandem/core/samples3d.hpp"

namespace tandem::io {

struct TrackingMetrics {
  double rms_error_m{0.0};
  double max_error_m{0.0};
  double rms_error_5_10_m{0.0};  ///< RMS over the window below (the paper's 5-10 s unless the scenario says else)
  double window_start_s{5.0};     ///< scenario.metrics.window_s
  double window_end_s{10.0};
  double final_error_m{0.0};
  std::int64_t steps{0};
  std::int64_t non_finite_values{0};
};
/// The metrics by name; the window RMS is "rms_error_5_10_m" for the paper's window, "rms_error_window_m"
/// for another, with its bounds beside it in "rms_window_s": [start, end].
nlohmann::json to_json(const TrackingMetrics& m);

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
  /// A 3-D step: the same metrics of |q1^d - q1| in space.
  void add(const core::StepRecord3& r);
  TrackingMetrics result() const;

 private:
  void add_error(double t_s, double error_m, bool finite);
  double window_start_s_{5.0}, window_end_s_{10.0};
  double sum_sq_{0.0}, sum_sq_5_10_{0.0}, max_{0.0}, last_{0.0};
  std::int64_t n_{0}, n_5_10_{0}, non_finite_{0};
};

}  // namespace tandem::io
