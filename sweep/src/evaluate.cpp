#include "tandem/sweep/evaluate.hpp"

#include <algorithm>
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

// What a run measures of its steps, per dimension: the tracking error ||q1^d - q1|| (in the plane, in space),
// the step's finiteness, the thrust, the tool's tilt and the first limit the step's control reached (nullptr:
// none). Each EHGO estimate is clamped by the law at its limit (EhgoController::update, EhgoController3d), so
// reaching it means |value| == limit.
template <class D>
struct Measure;

template <>
struct Measure<core::Planar> {
  static double error(const core::StepRecord& r) { return (r.telemetry.p_desired_m - r.tool.p_m).norm(); }
  static bool finite(const core::StepRecord& r) {
    return std::isfinite(r.telemetry.thrust_n) && r.cable.force_on_tool_n.allFinite() &&
           r.telemetry.sigma_hat_mps2.allFinite() && r.base.p_m.allFinite();
  }
  static double thrust(const core::StepRecord& r) { return r.telemetry.thrust_n; }
  static double tilt(const core::StepRecord& r) { return std::abs(r.tool.beta_rad); }  // |beta|
  static const char* saturation(const core::StepRecord& r, bool ehgo, const core::EhgoParams& e, double max_tilt_rad) {
    const core::ToolTelemetry& t = r.telemetry;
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
};

template <>
struct Measure<core::Spatial> {
  static double error(const core::StepRecord3& r) { return (r.telemetry.p_desired_m - r.tool.p_m).norm(); }
  static bool finite(const core::StepRecord3& r) {
    return std::isfinite(r.telemetry.actuation.thrust_n) && r.cable.force_on_tool_n.allFinite() &&
           r.telemetry.sigma_hat_mps2.allFinite() && r.base.p_m.allFinite();
  }
  static double thrust(const core::StepRecord3& r) { return r.telemetry.actuation.thrust_n; }
  // The angle of the tool's thrust axis (body z) from the vertical: acos of R_WB's (z, z) entry.
  static double tilt(const core::StepRecord3& r) {
    return std::acos(std::clamp(r.tool.q_wb.toRotationMatrix()(2, 2), -1.0, 1.0));
  }
  static const char* saturation(const core::StepRecord3& r, bool ehgo, const core::EhgoParams& e, double) {
    const core::ToolTelemetry3& t = r.telemetry;
    if (ehgo) {
      if (t.sigma_hat_mps2.cwiseAbs().maxCoeff() >= e.max_sigma_mps2)
        return "the sigma estimate at its limit tool.ehgo.max_sigma_mps2";
      if (t.velocity_error_hat_mps.cwiseAbs().maxCoeff() >= e.max_velocity_error_mps)
        return "the velocity error estimate at its limit tool.ehgo.max_velocity_error_mps";
    }
    if (t.actuation.saturation.thrust) return "the thrust at its bound tool.max_thrust_n";
    if (t.actuation.saturation.torque) return "a torque at its bound tool.max_torque_nm";
    if (t.actuation.tilt_clamped) return "the commanded tilt at its limit pi/2 - guard.tilt_margin_rad";
    return nullptr;
  }
};

}  // namespace

template <class D>
RunOutcome execute_run_of(const core::Scenario& scenario, const Limits& limits, const std::atomic<bool>* stop,
                          const sim::StepSinkOf<D>& also) {
  using M = Measure<D>;
  RunOutcome out;
  const core::ControllerKind kind = scenario.tool.controller;
  const bool ehgo = kind == core::ControllerKind::kEhgo;
  const double max_tilt = core::max_tilt_rad(scenario.guard.tilt_margin_rad);
  const double period = scenario.control_period_s;
  io::MetricsAccumulator acc(scenario.metrics.window_start_s, scenario.metrics.window_end_s);
  std::int64_t first_saturated = -1, saturated_steps = 0;
  const char* saturated_what = nullptr;

  const auto sink = [&](const typename D::StepRecord& r) {
    const std::int64_t k = r.tool.step;
    if (stop && (k & 255) == 0 && stop->load(std::memory_order_relaxed)) throw Stopped{};
    const double err = M::error(r);
    if (!std::isfinite(err) || !M::finite(r))
      throw Diverged{k, "non-finite tracking error, thrust, sigma estimate, cable force or base position at step " + std::to_string(k) + " (t = " +
                            g(static_cast<double>(k) * period) + " s)"};
    if (err > limits.max_error_m)
      throw Diverged{k, "tracking error " + g(err) + " m > limits.max_error_m = " + g(limits.max_error_m) +
                            " m at step " + std::to_string(k) + " (t = " + g(static_cast<double>(k) * period) + " s)"};
    acc.add(r);
    out.peak_tension_n = std::max(out.peak_tension_n, r.cable.force_on_tool_n.norm());
    out.peak_thrust_n = std::max(out.peak_thrust_n, M::thrust(r));
    out.peak_tilt_rad = std::max(out.peak_tilt_rad, M::tilt(r));
    if (const char* what = M::saturation(r, ehgo, scenario.tool.ehgo, max_tilt)) {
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
    const sim::RunResult res = sim::run_in_process<D>(scenario, kind, sink);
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

template RunOutcome execute_run_of<core::Planar>(const core::Scenario&, const Limits&, const std::atomic<bool>*,
                                                 const sim::StepSinkOf<core::Planar>&);
template RunOutcome execute_run_of<core::Spatial>(const core::Scenario&, const Limits&, const std::atomic<bool>*,
                                                  const sim::StepSinkOf<core::Spatial>&);

}  // namespace tandem::sweep
