#pragma once
/// @file metrics.hpp
/// Tracking metrics of a run: RMS, maximum and final ||q1^d - q1||, accumulated step by step. The
/// recorder feeds it while it writes rows, its resume from the rows read back.
#include <cstdint>
#include <optional>

#include <nlohmann/json.hpp>

#include "tandem/core/samples.hpp"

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

}  // namespace tandem::io
