#include "tandem/io/metrics.hpp"

#include <cmath>
#include <cstdio>

namespace tandem::io {

void MetricsAccumulator::add(const core::StepRecord& r) {
  add(r.tool, r.telemetry, r.cable.force_on_tool_n, r.base.p_m);
}

void MetricsAccumulator::add(const core::VehicleSample& tool, const core::ToolTelemetry& telemetry,
                             const std::optional<core::Vec2>& cable_force_on_tool_n,
                             const std::optional<core::Vec2>& p_base_m) {
  const double e = (telemetry.p_desired_m - tool.p_m).norm();
  add_error(tool.t_s, e,
            std::isfinite(e) && telemetry.sigma_hat_mps2.allFinite() && std::isfinite(telemetry.thrust_n) &&
                (!cable_force_on_tool_n || cable_force_on_tool_n->allFinite()) && (!p_base_m || p_base_m->allFinite()));
}

void MetricsAccumulator::add(const core::StepRecord3& r, bool with_cable, bool with_base) {
  const double e = (r.telemetry.p_desired_m - r.tool.p_m).norm();
  add_error(r.t_s, e,
            std::isfinite(e) && r.telemetry.sigma_hat_mps2.allFinite() && std::isfinite(r.telemetry.actuation.thrust_n) &&
                (!with_cable || r.cable.force_on_tool_n.allFinite()) && (!with_base || r.base.p_m.allFinite()));
}

void MetricsAccumulator::add_error(double t_s, double e, bool finite) {
  if (!finite) {
    ++non_finite_;
    return;
  }
  sum_sq_ += e * e;
  ++n_;
  if (e > max_) max_ = e;
  last_ = e;
  // The window, robust to rounding of k * T.
  if (t_s >= window_start_s_ - 1e-9 && t_s <= window_end_s_ + 1e-9) {
    sum_sq_5_10_ += e * e;
    ++n_5_10_;
  }
}

TrackingMetrics MetricsAccumulator::result() const {
  TrackingMetrics m;
  m.steps = n_ + non_finite_;
  m.non_finite_values = non_finite_;
  m.rms_error_m = n_ ? std::sqrt(sum_sq_ / static_cast<double>(n_)) : 0.0;
  m.rms_error_5_10_m = n_5_10_ ? std::sqrt(sum_sq_5_10_ / static_cast<double>(n_5_10_)) : 0.0;
  m.window_steps = n_5_10_;
  m.window_start_s = window_start_s_;
  m.window_end_s = window_end_s_;
  m.max_error_m = max_;
  m.final_error_m = last_;
  return m;
}

nlohmann::json to_json(const TrackingMetrics& m) {
  const bool paper_window = m.window_start_s == 5.0 && m.window_end_s == 10.0;
  const auto value = [](bool meant, double v) { return meant ? nlohmann::json(v) : nlohmann::json(nullptr); };
  return {{"rms_error_m", value(m.tracked(), m.rms_error_m)},
          {"max_error_m", value(m.tracked(), m.max_error_m)},
          {paper_window ? "rms_error_5_10_m" : "rms_error_window_m", value(m.window_tracked(), m.rms_error_5_10_m)},
          {"rms_window_s", {m.window_start_s, m.window_end_s}},
          {"final_error_m", value(m.tracked(), m.final_error_m)},
          {"steps", m.steps},
          {"non_finite_values", m.non_finite_values}};
}

std::string metrics_line(const std::string& controller, const TrackingMetrics& m) {
  const auto value = [](bool meant, double v) {
    if (!meant) return std::string("n/a");
    char b[48];
    std::snprintf(b, sizeof b, "%.5f m", v);
    return std::string(b);
  };
  char b[256];
  std::snprintf(b, sizeof b, "  %-4s rms %s  max %s  rms(%g-%g s) %s  final %s\n", controller.c_str(),
                value(m.tracked(), m.rms_error_m).c_str(), value(m.tracked(), m.max_error_m).c_str(), m.window_start_s,
                m.window_end_s, value(m.window_tracked(), m.rms_error_5_10_m).c_str(),
                value(m.tracked(), m.final_error_m).c_str());
  return b;
}

}  // namespace tandem::io
