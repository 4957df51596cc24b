#include "tandem/core/scenario.hpp"

#include <cmath>
#include <string>

#include "tandem/core/component_params.hpp"
#include "tandem/core/limits.hpp"
#include "validate_util.hpp"

namespace tandem::core {

long long Scenario::steps() const { return std::llround(duration_s / control_period_s); }

CatenaryParams Scenario::catenary() const { return CatenaryParams{cable.length_m, cable.lambda_kgpm, gravity_mps2}; }

void validate(const Scenario& s) {
  using detail::fail;
  // The run-wide keys first: every component's params carry the clock and the gravity.
  if (s.dimension != 2 && s.dimension != 3) fail("scenario.dimension", s.dimension, "must be 2 or 3");
  detail::require_positive("scenario", "duration_s", s.duration_s);
  validate(s.clock());
  if (s.duration_s / s.control_period_s > limits::kMaxSteps)
    fail("scenario.duration_s", s.duration_s, "gives more than 1e+09 control steps");
  if (s.steps() < 1)
    fail("scenario.duration_s", s.duration_s,
         "gives 0 control steps of control_period_s = " + detail::fmt_value(s.control_period_s) +
             " s; must give at least 1");
  validate_gravity(s.gravity_mps2);

  // A window reaching past the end of the run measures the steps the run has (none: 0); shortened copies of
  // a scenario keep its window.
  const double w0 = s.metrics.window_start_s, w1 = s.metrics.window_end_s;
  if (!std::isfinite(w0) || w0 < 0.0) fail("scenario.metrics.window_s[0]", w0, "must be >= 0 and finite");
  if (!std::isfinite(w1) || !(w1 > w0))
    fail("scenario.metrics.window_s[1]", w1, "must be finite and > window_s[0] = " + detail::fmt_value(w0) + " s");

  // Then each component's params, exactly as the runners build them. The base first: the cable and the tool
  // start from where it is at t = 0 (its hover point and its disturbance, which it checks). Then the cable (its
  // sub-step bound) and the tool (the guard on the scenario's waypoints).
  if (s.dimension == 3) return space_run_params(s).validate();
  base_uav_params(s).validate();
  cable_sim_params(s).validate();
  tool_uav_params(s).validate();
}

}  // namespace tandem::core
