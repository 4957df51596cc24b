#include "tandem/sweep/evaluate.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "tandem/io/metrics.hpp"

namespace tandem::sweep {

namespace {

struct Diverged {
  std::int64_t step;
  std::string reason;
};
struct Stopped {};

std::string g(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// The first limit the step's control reached, or nullptr. Each estimate is clamped by the law at its limit
// (EhgoController::update), so reaching it means |value| == limit.
const char* saturation(const core::ToolTelemetry& t, bool ehgo, const core::EhgoParams& e, double max_tilt_rad) {
  if (ehgo) {
    if (std::abs(t.sigma_hat_mps2.x()) >= e.max_sigma_mps2 || std::abs(t.sigma_hat_mps2.y()) >= e.max_sigma_mps2)
      return "the sigma estimate at its limit tool.ehgo.max_sigma_mps2";
    if (std::abs(t.velocity_error_hat_mps.x()) >= e.max_velocity_error_mps ||
        std::abs(t.velocity_error_hat_mps.y()) >= e.max_velocity_error_mps)
      return "the velocity error estimate at its limit tool.ehgo.max_velocity_error_mps";
    if (std::abs(t.sigma_beta_hat_radps2) >= e.max_sigma_beta_radps2)
      return "the sigma_beta estimate at its limit tool.ehgo.max_sigma_beta_radps2";
  }
  if (std::abs(t.beta_c_rad) >= max_tilt_rad) return "the commanded tilt at its limit pi/2 - guard.tilt_margin_rad";
  return nullptr;
}

}  // namespace

RunOutcome execute_run(const core::Scenario& scenario, const Limits& limits, const std::atomic<bool>* stop,
                       const sim::StepSinkOf<core::Planar>& also) {
  RunOutcome out;
  const core::ControllerKind kind = scenario.tool.controller;
  const bool ehgo = kind == core::ControllerKind::kEhgo;
  const double max_tilt = core::max_tilt_rad(scenario.guard.tilt_margin_rad);
  const double period = scenario.control_period_s;
  io::MetricsAccumulator acc(scenario.metrics.window_start_s, scenario.metrics.window_end_s);
  std::int64_t first_saturated = -1, saturated_steps = 0;
  const char* saturated_what = nullptr;

  const auto sink = [&](const core::StepRecord& r) {
    const std::int64_t k = r.tool.step;
    if (stop && (k & 255) == 0 && stop->load(std::memory_order_relaxed)) throw Stopped{};
    const double err = (r.telemetry.p_desired_m - r.tool.p_m).norm();
    if (!std::isfinite(err) || !std::isfinite(r.telemetry.thrust_n) || !r.cable.force_on_tool_n.allFinite() ||
        !r.telemetry.sigma_hat_mps2.allFinite() || !r.base.p_m.allFinite())
      throw Diverged{k, "non-finite tracking error, thrust, sigma estimate, cable force or base position at step " + std::to_string(k) + " (t = " +
                            g(static_cast<double>(k) * period) + " s)"};
    if (err > limits.max_error_m)
      throw Diverged{k, "tracking error " + g(err) + " m > limits.max_error_m = " + g(limits.max_error_m) +
                            " m at step " + std::to_string(k) + " (t = " + g(static_cast<double>(k) * period) + " s)"};
    acc.add(r);
    out.peak_tension_n = std::max(out.peak_tension_n, r.cable.force_on_tool_n.norm());
    out.peak_thrust_n = std::max(out.peak_thrust_n, r.telemetry.thrust_n);
    out.peak_tilt_rad = std::max(out.peak_tilt_rad, std::abs(r.tool.beta_rad));
    if (const char* what = saturation(r.telemetry, ehgo, scenario.tool.ehgo, max_tilt)) {
      if (first_saturated < 0) {
        first_saturated = k;
        saturated_what = what;
      }
      ++saturated_steps;
    }
    if (also) also(r);
  };
  const auto saturation_note = [&] {
    return std::string(saturated_what) + " from step " + std::to_string(first_saturated) + " (t = " +
           g(static_cast<double>(first_saturated) * period) + " s)";
  };

  try {
    const sim::RunResult res = sim::run_in_process<core::Planar>(scenario, kind, sink);
    out.steps = res.steps;
    if (!res.ok) {
      out.status = RunStatus::kDiverged;
      out.event_step = res.steps - 1;
      out.reason = res.error;
    }
  } catch (const Diverged& d) {
    out.status = RunStatus::kDiverged;
    out.event_step = d.step;
    out.steps = d.step + 1;
    out.reason = d.reason;
  } catch (const Stopped&) {
    throw RunInterrupted{};
  } catch (const std::exception& e) {
    out.status = RunStatus::kError;
    out.reason = e.what();
    return out;
  }
  if (out.status == RunStatus::kDiverged) {
    if (first_saturated >= 0) out.reason += "; before it, " + saturation_note();
    return out;
  }
  out.metrics = acc.result();
  if (first_saturated >= 0) {
    out.status = RunStatus::kSaturated;
    out.event_step = first_saturated;
    out.reason = saturation_note() + ", " + std::to_string(saturated_steps) + " steps in all";
  }
  return out;
}

}  // namespace tandem::sweep
