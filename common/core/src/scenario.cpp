#include "tandem/core/scenario.hpp"

#include <cmath>
#include <string>

#include "tandem/core/limits.hpp"
#include "validate_util.hpp"

namespace tandem::core {

const char* to_string(BaseMode m) { return m == BaseMode::kKinematic ? "kinematic" : "dynamic"; }

long long Scenario::steps() const { return std::llround(duration_s / control_period_s); }

ControllerParams Scenario::tool_controller_params() const {
  ControllerParams p;
  p.mass_kg = tool.body.mass_kg;
  p.inertia_kgm2 = tool.body.inertia_kgm2;
  p.g_mps2 = g_mps2;
  p.period_s = control_period_s;
  p.max_tilt_rad = M_PI / 2.0 - guard.tilt_margin_rad;
  p.gains = tool.gains;
  p.ehgo = tool.ehgo;
  return p;
}

CatenaryParams Scenario::catenary() const { return CatenaryParams{cable.length_m, cable.lambda_kgpm, cable.g_mps2}; }

Vec2 initial_base_position(const Scenario& s) {
  Vec2 p = s.base.hover_position_m;
  if (s.base.mode == BaseMode::kKinematic) p += s.base.disturbance.value(0.0);
  return p;
}

namespace {
void require_point(const std::string& path, const Vec2& p) {
  for (int i = 0; i < 2; ++i) {
    const std::string key = path + (i == 0 ? "[0]" : "[1]");
    if (!std::isfinite(p[i])) detail::fail(key, p[i], "must be finite");
    if (!(std::abs(p[i]) <= limits::kMaxAbsPositionM))
      detail::fail(key, p[i], "|x| must be <= " + detail::fmt_value(limits::kMaxAbsPositionM) + " m");
  }
}
void require(const std::string& why) {
  if (!why.empty()) throw std::invalid_argument(why);
}
}  // namespace

void validate(const Scenario& s) {
  using detail::fail;
  detail::require_positive("scenario", "duration_s", s.duration_s);
  detail::require_positive("scenario", "control_period_s", s.control_period_s);
  if (s.control_period_s > 0.1) fail("scenario.control_period_s", s.control_period_s, "must be <= 0.1");
  if (s.duration_s / s.control_period_s > limits::kMaxSteps)
    fail("scenario.duration_s", s.duration_s, "gives more than 1e+09 control steps");
  if (s.steps() < 1)
    fail("scenario.duration_s", s.duration_s,
         "gives 0 control steps of control_period_s = " + detail::fmt_value(s.control_period_s) +
             " s; must give at least 1");
  detail::require_positive("scenario", "g_mps2", s.g_mps2);
  validate(s.cable, "scenario.cable");
  if (s.cable.g_mps2 != s.g_mps2) fail("scenario.cable.g_mps2", s.cable.g_mps2, "must equal scenario.g_mps2");
  if (!std::isfinite(s.cable.axial_stiffness_n))
    fail("scenario.cable.axial_stiffness_n", s.cable.axial_stiffness_n, "must be finite for the dynamic cable");
  require(check_cable_substeps(s.cable, s.control_period_s, "scenario.cable"));

  detail::require_positive("scenario.guard", "max_distance_m", s.guard.max_distance_m);
  if (!(s.guard.max_distance_m < s.cable.length_m))
    fail("scenario.guard.max_distance_m", s.guard.max_distance_m, "must be < cable.length_m");
  detail::require_positive("scenario.guard", "tilt_margin_rad", s.guard.tilt_margin_rad);
  if (!(s.guard.tilt_margin_rad < M_PI / 2.0))
    fail("scenario.guard.tilt_margin_rad", s.guard.tilt_margin_rad, "must be < pi/2");

  validate(s.tool.body, "scenario.tool");
  validate(s.tool.gains, "scenario.tool.gains");
  validate(s.tool.ehgo, "scenario.tool.ehgo");
  require_point("scenario.tool.initial_position_m", s.tool.initial_position_m);
  if (s.tool.waypoints.size() > limits::kMaxWaypoints)
    fail("scenario.tool.waypoints", static_cast<double>(s.tool.waypoints.size()),
         "at most " + std::to_string(limits::kMaxWaypoints) + " waypoints (TrajectoryCommand's bound)");
  for (std::size_t i = 0; i < s.tool.waypoints.size(); ++i)
    require(check_waypoint(s.tool.waypoints[i], "scenario.tool.waypoints[" + std::to_string(i) + "]", s.control_period_s));

  require_point("scenario.base.hover_position_m", s.base.hover_position_m);
  validate(s.base.body, "scenario.base");
  validate(s.base.gains, "scenario.base.gains");
  const CommandLimits lim = command_limits(s);
  require(check_disturbance(s.base.disturbance.axis[0], "scenario.base.disturbance.x", lim));
  require(check_disturbance(s.base.disturbance.axis[1], "scenario.base.disturbance.y", lim));

  // A window reaching past the end of the run measures the steps the run has (none: 0); shortened copies of
  // a scenario keep its window.
  const double w0 = s.metrics.window_start_s, w1 = s.metrics.window_end_s;
  if (!std::isfinite(w0) || w0 < 0.0) fail("scenario.metrics.window_s[0]", w0, "must be >= 0 and finite");
  if (!std::isfinite(w1) || !(w1 > w0))
    fail("scenario.metrics.window_s[1]", w1, "must be finite and > window_s[0] = " + detail::fmt_value(w0) + " s");

  const double d0 = (s.tool.initial_position_m - initial_base_position(s)).norm();
  if (!(d0 < s.guard.max_distance_m))
    fail("scenario.tool.initial_position_m", d0, "distance to the base must be < guard.max_distance_m");
  // The tool's domain guard applies the same rule to the scenario's waypoints at start-up (the base where
  // it is at t = 0); checked here so that every runner refuses the file before it starts.
  const Vec2 base0 = initial_base_position(s);
  for (std::size_t i = 0; i < s.tool.waypoints.size(); ++i) {
    const double d = (s.tool.waypoints[i].p_m - base0).norm();
    if (!(d < s.guard.max_distance_m))
      fail("scenario.tool.waypoints[" + std::to_string(i) + "].position_m", d,
           "distance to the base must be < guard.max_distance_m = " + detail::fmt_value(s.guard.max_distance_m) + " m");
  }
  // And the rest of the guard, the predicted tilt along the segments (the tool's start-up check, so that
  // tandem-sim and every participant refuse such a file alike, before they start).
  if (!s.tool.waypoints.empty()) {
    GuardContext g;
    g.base_m = base0;
    g.catenary = s.catenary();
    g.mass_kg = s.tool.body.mass_kg;
    g.g_mps2 = s.g_mps2;
    g.max_distance_m = s.guard.max_distance_m;
    g.max_tilt_rad = M_PI / 2.0 - s.guard.tilt_margin_rad;
    const std::string why = check_guard(Trajectory(s.tool.initial_position_m), s.tool.waypoints, 0.0, g, nullptr);
    if (!why.empty()) throw std::invalid_argument("scenario.tool.waypoints: " + why);
  }
}

}  // namespace tandem::core
