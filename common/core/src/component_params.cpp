/// @file component_params.cpp
/// The one place where the scenario's keys become the components' parameters, and the rules each component's
/// parameters are checked by, named by those keys.
#include "tandem/core/component_params.hpp"

#include <cmath>
#include <string>

#include "param_rules.hpp"
#include "tandem/core/scenario.hpp"

namespace tandem::core {

const char* to_string(BaseMode m) { return m == BaseMode::kKinematic ? "kinematic" : "dynamic"; }

double max_tilt_rad(double tilt_margin_rad) { return M_PI / 2.0 - tilt_margin_rad; }

using namespace detail;  // the rules (param_rules.hpp)

void validate(const SimClock& clock) {
  detail::require_positive("scenario", "control_period_s", clock.dt_s);
  if (clock.dt_s > 0.1) fail("scenario.control_period_s", clock.dt_s, "must be <= 0.1");
}

void validate_gravity(double g_mps2) {
  detail::require_positive("scenario", "g_mps2", g_mps2);
  if (!(g_mps2 <= limits::kMaxGravityMps2))
    fail("scenario.g_mps2", g_mps2, "must be <= " + detail::fmt_value(limits::kMaxGravityMps2) + " m/s^2");
}

CatenaryParams ControllerModel::catenary(double g_mps2) const {
  return CatenaryParams{cable_length_m, cable_lambda_kgpm, g_mps2};
}

void validate(const ControllerModel& m, const char* prefix) {
  detail::require_positive(prefix, "mass_kg", m.mass_kg);
  require_mass(prefix, m.mass_kg);
  require_inertia(detail::join(prefix, "inertia_kgm2"), m.inertia_kgm2);
  detail::require_positive(prefix, "cable_lambda_kgpm", m.cable_lambda_kgpm);
  detail::require_positive(prefix, "cable_length_m", m.cable_length_m);
}

ControllerParams controller_params(const BodyParams& body, double gravity_mps2, const SimClock& clock,
                                   double tilt_margin_rad, const TrackingGains& gains, const EhgoParams& ehgo) {
  ControllerParams p;
  p.mass_kg = body.mass_kg;
  p.inertia_kgm2 = body.inertia_kgm2;
  p.g_mps2 = gravity_mps2;
  p.period_s = clock.dt_s;
  p.max_tilt_rad = max_tilt_rad(tilt_margin_rad);
  p.gains = gains;
  p.ehgo = ehgo;
  return p;
}

// ---- base ----

void BaseUavParams::validate() const {
  core::validate(clock);
  validate_gravity(gravity_mps2);
  require_point("scenario.base.hover_position_m", hover_position_m);
  require_body("scenario.base", body);
  core::validate(gains, "scenario.base.gains");
  require_tilt_margin(tilt_margin_rad);
  require_catenary_cable(cable_length_m, cable_lambda_kgpm);
  require_point("scenario.tool.initial_position_m", initial_tool_position_m);
  const CommandLimits lim = command_limits();
  require(check_disturbance(disturbance.axis[0], "scenario.base.disturbance.x", lim));
  require(check_disturbance(disturbance.axis[1], "scenario.base.disturbance.y", lim));
}

Vec2 BaseUavParams::initial_position_m() const {
  Vec2 p = hover_position_m;
  if (mode == BaseMode::kKinematic) p += disturbance.value(0.0);
  return p;
}

PlanarUavParams BaseUavParams::uav() const { return PlanarUavParams{body.mass_kg, body.inertia_kgm2, gravity_mps2}; }

CatenaryParams BaseUavParams::catenary() const { return CatenaryParams{cable_length_m, cable_lambda_kgpm, gravity_mps2}; }

ControllerParams BaseUavParams::hover_controller() const {
  return controller_params(body, gravity_mps2, clock, tilt_margin_rad, gains);
}

CommandLimits BaseUavParams::command_limits() const {
  CommandLimits l;
  l.dynamic_base = mode == BaseMode::kDynamic;
  l.cable_length_m = cable_length_m;
  l.base_weight_n = body.mass_kg * gravity_mps2;
  l.control_period_s = clock.dt_s;
  return l;
}

// ---- tool ----

void ToolUavParams::validate() const {
  core::validate(clock);
  validate_gravity(gravity_mps2);
  require_catenary_cable(cable_length_m, cable_lambda_kgpm);
  require_tool(guard, cable_length_m, [&] { require_body("scenario.tool", body); }, controller_model);
  core::validate(gains, "scenario.tool.gains");
  core::validate(ehgo, "scenario.tool.ehgo");
  require_point("scenario.tool.initial_position_m", initial_position_m);
  if (waypoints.size() > limits::kMaxWaypoints)
    fail("scenario.tool.waypoints", static_cast<double>(waypoints.size()),
         "at most " + std::to_string(limits::kMaxWaypoints) + " waypoints (TrajectoryCommand's bound)");
  for (std::size_t i = 0; i < waypoints.size(); ++i)
    require(check_waypoint(waypoints[i], "scenario.tool.waypoints[" + std::to_string(i) + "]", clock.dt_s));
  // The base's position at t = 0 comes from its hover point (and the kinematic disturbance at t = 0).
  require_point("scenario.base.hover_position_m", initial_base_position_m);

  const double d0 = (initial_position_m - initial_base_position_m).norm();
  if (!(d0 < guard.max_distance_m))
    fail("scenario.tool.initial_position_m", d0, "distance to the base must be < guard.max_distance_m");
  // The domain guard, as the tool applies it to the scenario's waypoints at start-up (the base where it is at
  // t = 0); part of the params' validity so that every runner refuses such a file before it starts.
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    const double d = (waypoints[i].p_m - initial_base_position_m).norm();
    if (!(d < guard.max_distance_m))
      fail("scenario.tool.waypoints[" + std::to_string(i) + "].position_m", d,
           "distance to the base must be < guard.max_distance_m = " + detail::fmt_value(guard.max_distance_m) + " m");
  }
  // And the rest of the guard, the predicted tilt along the segments.
  if (!waypoints.empty()) {
    const std::string why =
        check_guard(Trajectory(initial_position_m), waypoints, 0.0, guard_context(initial_base_position_m), nullptr);
    if (!why.empty()) throw std::invalid_argument("scenario.tool.waypoints: " + why);
  }
}

PlanarUavParams ToolUavParams::uav() const { return PlanarUavParams{body.mass_kg, body.inertia_kgm2, gravity_mps2}; }

CatenaryParams ToolUavParams::catenary() const { return CatenaryParams{cable_length_m, cable_lambda_kgpm, gravity_mps2}; }

ControllerParams ToolUavParams::controller() const {
  const BodyParams believed{controller_model.mass_kg, controller_model.inertia_kgm2};
  return controller_params(believed, gravity_mps2, clock, guard.tilt_margin_rad, gains, ehgo);
}

CatenaryParams ToolUavParams::controller_catenary() const { return controller_model.catenary(gravity_mps2); }

GuardContext ToolUavParams::guard_context(const Vec2& base_m) const {
  return guard_context_of<GuardContext>(base_m, controller_model, gravity_mps2, guard);
}

// ---- cable ----

void CableSimParams::validate() const {
  core::validate(clock);
  validate_gravity(gravity_mps2);
  require_dynamic_cable(model(), clock);
  require_point("scenario.base.hover_position_m", initial_base_position_m);
  require_point("scenario.tool.initial_position_m", initial_tool_position_m);
}

CableParams CableSimParams::model() const { return cable_params(cable, gravity_mps2); }

// ---- from the scenario: every key once ----

BaseUavParams base_uav_params(const Scenario& s) {
  BaseUavParams p;
  p.clock = s.clock();
  p.gravity_mps2 = s.gravity_mps2;
  p.mode = s.base.mode;
  p.hover_position_m = s.base.hover_position_m;
  p.body = s.base.body;
  p.gains = s.base.gains;
  p.tilt_margin_rad = s.guard.tilt_margin_rad;
  p.disturbance = s.base.disturbance;
  p.cable_length_m = s.cable.length_m;
  p.cable_lambda_kgpm = s.cable.lambda_kgpm;
  p.initial_tool_position_m = s.tool.initial_position_m;
  return p;
}

ControllerModel tool_controller_model(const Scenario& s) {
  const ControllerModelScenario& m = s.tool.controller_model;
  ControllerModel c;
  c.mass_kg = m.mass_kg.value_or(s.tool.body.mass_kg);
  c.inertia_kgm2 = m.inertia_kgm2.value_or(s.tool.body.inertia_kgm2);
  c.cable_lambda_kgpm = m.cable_lambda_kgpm.value_or(s.cable.lambda_kgpm);
  c.cable_length_m = m.cable_length_m.value_or(s.cable.length_m);
  return c;
}

ToolUavParams tool_uav_params(const Scenario& s) {
  ToolUavParams p;
  p.clock = s.clock();
  p.gravity_mps2 = s.gravity_mps2;
  p.body = s.tool.body;
  p.initial_position_m = s.tool.initial_position_m;
  p.initial_base_position_m = base_uav_params(s).initial_position_m();
  p.cable_length_m = s.cable.length_m;
  p.cable_lambda_kgpm = s.cable.lambda_kgpm;
  p.controller_model = tool_controller_model(s);
  p.guard = s.guard;
  p.gains = s.tool.gains;
  p.ehgo = s.tool.ehgo;
  p.waypoints = s.tool.waypoints;
  return p;
}

CableSimParams cable_sim_params(const Scenario& s) {
  CableSimParams p;
  p.clock = s.clock();
  p.gravity_mps2 = s.gravity_mps2;
  p.cable = s.cable;
  p.initial_base_position_m = base_uav_params(s).initial_position_m();
  p.initial_tool_position_m = s.tool.initial_position_m;
  return p;
}

}  // namespace tandem::core
