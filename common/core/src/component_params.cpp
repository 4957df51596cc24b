/// @file component_params.cpp
/// The one place where the scenario's keys become the components' parameters, and the rules each component's
/// parameters are checked by, named by those keys.
#include "tandem/core/component_params.hpp"

#include <cmath>
#include <string>

#include "tandem/core/inertia.hpp"
#include "tandem/core/scenario.hpp"
#include "validate_util.hpp"

namespace tandem::core {

const char* to_string(BaseMode m) { return m == BaseMode::kKinematic ? "kinematic" : "dynamic"; }

double max_tilt_rad(double tilt_margin_rad) { return M_PI / 2.0 - tilt_margin_rad; }

namespace {

using detail::fail;

void require_point(const std::string& path, const Vec2& p) {
  for (int i = 0; i < 2; ++i) {
    const std::string key = path + (i == 0 ? "[0]" : "[1]");
    if (!std::isfinite(p[i])) fail(key, p[i], "must be finite");
    if (!(std::abs(p[i]) <= limits::kMaxAbsPositionM))
      fail(key, p[i], "|x| must be <= " + detail::fmt_value(limits::kMaxAbsPositionM) + " m");
  }
}
void require_point3(const std::string& path, const Vec3& p) {
  static const char* const kIndex[] = {"[0]", "[1]", "[2]"};
  for (int i = 0; i < 3; ++i) {
    const std::string key = path + kIndex[i];
    if (!std::isfinite(p[i])) fail(key, p[i], "must be finite");
    if (!(std::abs(p[i]) <= limits::kMaxAbsPositionM))
      fail(key, p[i], "|x| must be <= " + detail::fmt_value(limits::kMaxAbsPositionM) + " m");
  }
}
// A vehicle's mass (> 0 checked first): within what a multirotor weighs.
void require_mass(const char* prefix, double mass_kg) {
  if (!(mass_kg >= limits::kMinVehicleMassKg && mass_kg <= limits::kMaxVehicleMassKg))
    fail(detail::join(prefix, "mass_kg"), mass_kg,
         "must be in [" + detail::fmt_value(limits::kMinVehicleMassKg) + ", " +
             detail::fmt_value(limits::kMaxVehicleMassKg) + "] kg");
}
// A yaw reference: finite, and within the states' angle bound (the yaw reference turns the tool that many times).
void require_yaw(const std::string& key, double yaw_rad) {
  if (!std::isfinite(yaw_rad)) fail(key, yaw_rad, "must be finite");
  if (!(std::abs(yaw_rad) <= limits::kMaxAbsAngleRad))
    fail(key, yaw_rad, "|yaw| must be <= " + detail::fmt_value(limits::kMaxAbsAngleRad) + " rad");
}
void require(const std::string& why) {
  if (!why.empty()) throw std::invalid_argument(why);
}
// A 3-D vehicle's plant: mass, principal moments (require_inertia: the triangle inequality of a rigid body's),
// actuator bounds (the tool's and the dynamic base's): the rigid body's own rules, named by the scenario's keys.
void require_rigid_body(const char* prefix, const RigidBodyParams& b) {
  core::validate(b, prefix);
  require_mass(prefix, b.mass_kg);
}
void require_body(const char* prefix, const BodyParams& b) {
  detail::require_positive(prefix, "mass_kg", b.mass_kg);
  require_mass(prefix, b.mass_kg);
  require_inertia(detail::join(prefix, "inertia_kgm2"), b.inertia_kgm2);
}
void require_tilt_margin(double margin_rad) {
  detail::require_positive("scenario.guard", "tilt_margin_rad", margin_rad);
  if (!(margin_rad < M_PI / 2.0)) fail("scenario.guard.tilt_margin_rad", margin_rad, "must be < pi/2");
}
// The catenary's part of the cable (what the vehicles' models use of it).
void require_catenary_cable(double length_m, double lambda_kgpm) {
  detail::require_positive("scenario.cable", "length_m", length_m);
  detail::require_positive("scenario.cable", "lambda_kgpm", lambda_kgpm);
}

// The lumped-mass cable's params from the scenario's cable and the run's gravity (planar and 3-D alike).
CableParams cable_params(const CableProperties& cable, double gravity_mps2) {
  CableParams p;
  p.length_m = cable.length_m;
  p.lambda_kgpm = cable.lambda_kgpm;
  p.segments = cable.segments;
  p.axial_stiffness_n = cable.axial_stiffness_n;
  p.damping_ratio = cable.damping_ratio;
  p.g_mps2 = gravity_mps2;
  return p;
}
// The dynamic cable's rules: its params, a finite EA, the RK4 sub-step bound at this clock.
void require_dynamic_cable(const CableParams& m, const SimClock& clock) {
  core::validate(m, "scenario.cable");
  if (!std::isfinite(m.axial_stiffness_n))
    fail("scenario.cable.axial_stiffness_n", m.axial_stiffness_n, "must be finite for the dynamic cable");
  require(check_cable_substeps(m, clock.dt_s, "scenario.cable"));
}
// The tool's guard (L* < L, delta), then its plant's body (body_rules), then what its controller believes (the
// model's values, L* < its believed L): in this order, planar and 3-D alike.
template <class BodyRules>
void require_tool(const GuardParams& guard, double cable_length_m, const BodyRules& body_rules,
                  const ControllerModel& model) {
  detail::require_positive("scenario.guard", "max_distance_m", guard.max_distance_m);
  if (!(guard.max_distance_m < cable_length_m))
    fail("scenario.guard.max_distance_m", guard.max_distance_m, "must be < cable.length_m");
  require_tilt_margin(guard.tilt_margin_rad);
  body_rules();
  core::validate(model, "scenario.tool.controller_model");
  // The guard keeps goals where the controller's catenary is slack: inside its believed length too.
  if (!(guard.max_distance_m < model.cable_length_m))
    fail("scenario.tool.controller_model.cable_length_m", model.cable_length_m,
         "must be > guard.max_distance_m = " + detail::fmt_value(guard.max_distance_m) + " m");
}
// The domain guard's context (planar GuardContext or GuardContext3) with the base at base_m.
template <class Context, class V>
Context guard_context_of(const V& base_m, const ControllerModel& model, double g_mps2, const GuardParams& guard) {
  Context c;
  c.base_m = base_m;
  c.catenary = model.catenary(g_mps2);
  c.mass_kg = model.mass_kg;
  c.g_mps2 = g_mps2;
  c.max_distance_m = guard.max_distance_m;
  c.max_tilt_rad = max_tilt_rad(guard.tilt_margin_rad);
  return c;
}

}  // namespace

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

// ---- 3-D run ----

void SpaceRunParams::validate() const {
  core::validate(clock);
  validate_gravity(gravity_mps2);
  require_dynamic_cable(cable_model(), clock);  // as the planar cable process checks it
  // The tool: guard, plant (the 3-D body and its actuator bounds), believed model; then the gains.
  require_tool(guard, cable.length_m, [&] { require_rigid_body("scenario.tool", tool); }, controller_model);
  core::validate(gains, "scenario.tool.gains");
  core::validate(ehgo, "scenario.tool.ehgo");
  require_point3("scenario.tool.initial_position_m", initial_tool_position_m);
  require_yaw("scenario.tool.initial_yaw_rad", initial_yaw_rad);
  // The base: its hover point; the dynamic base's plant and hover gains (checked whatever the mode, as the
  // planar base's); its per-axis disturbance, with the limits of its mode (a displacement or a force).
  require_point3("scenario.base.hover_position_m", hover_position_m);
  require_rigid_body("scenario.base", base_body);
  core::validate(base_gains, "scenario.base.gains");
  CommandLimits lim;
  lim.dynamic_base = base_mode == BaseMode::kDynamic;
  lim.cable_length_m = cable.length_m;
  lim.base_weight_n = base_body.mass_kg * gravity_mps2;
  lim.control_period_s = clock.dt_s;
  static const char* const kAxis[] = {"scenario.base.disturbance.x", "scenario.base.disturbance.y",
                                      "scenario.base.disturbance.z"};
  for (std::size_t i = 0; i < 3; ++i) require(check_disturbance(base_disturbance.axis[i], kAxis[i], lim));
  // The waypoints, each as the planar ones, then the 3-D domain guard from where the base is at t = 0.
  if (waypoints.size() > limits::kMaxWaypoints)
    fail("scenario.tool.waypoints", static_cast<double>(waypoints.size()),
         "at most " + std::to_string(limits::kMaxWaypoints) + " waypoints (TrajectoryCommand's bound)");
  const Vec3 base0 = initial_base_position_m();
  const double d0 = (initial_tool_position_m - base0).norm();
  if (!(d0 < guard.max_distance_m))
    fail("scenario.tool.initial_position_m", d0, "distance to the base must be < guard.max_distance_m");
  std::vector<Waypoint3> plain;
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    const std::string key = "scenario.tool.waypoints[" + std::to_string(i) + "]";
    const Waypoint3& w = waypoints[i].waypoint;
    require_point3(key + ".position_m", w.p_m);
    require(check_waypoint(Waypoint{Vec2(w.p_m.x(), w.p_m.z()), w.duration_s}, key, clock.dt_s));
    require_yaw(key + ".yaw_rad", waypoints[i].yaw_rad);
    const double d = (w.p_m - base0).norm();
    if (!(d < guard.max_distance_m))
      fail(key + ".position_m", d,
           "distance to the base must be < guard.max_distance_m = " + detail::fmt_value(guard.max_distance_m) + " m");
    plain.push_back(w);
  }
  if (!plain.empty()) {
    const std::string why =
        check_guard3d(Trajectory3(initial_tool_position_m), plain, 0.0, guard_context(base0), nullptr);
    if (!why.empty()) throw std::invalid_argument("scenario.tool.waypoints: " + why);
  }
}

Vec3 SpaceRunParams::initial_base_position_m() const {
  return base_mode == BaseMode::kKinematic ? Vec3(hover_position_m + base_disturbance.value(0.0)) : hover_position_m;
}

DynamicBase3dParams SpaceRunParams::dynamic_base() const {
  DynamicBase3dParams b;
  b.body = base_body;
  b.gains = base_gains;
  b.period_s = clock.dt_s;
  b.max_tilt_rad = max_tilt_rad(guard.tilt_margin_rad);
  b.yaw_rad = 0.0;
  b.hover_position_m = hover_position_m;
  b.catenary = catenary();
  b.disturbance_n = base_disturbance;
  return b;
}

CableParams SpaceRunParams::cable_model() const { return cable_params(cable, gravity_mps2); }

Controller3dParams SpaceRunParams::controller() const {
  Controller3dParams p;
  p.mass_kg = controller_model.mass_kg;
  p.inertia_kgm2 = tool.inertia_kgm2;
  p.g_mps2 = gravity_mps2;
  p.period_s = clock.dt_s;
  p.max_tilt_rad = max_tilt_rad(guard.tilt_margin_rad);
  p.gains = gains;
  p.ehgo = ehgo;
  return p;
}

CatenaryParams SpaceRunParams::catenary() const { return CatenaryParams{cable.length_m, cable.lambda_kgpm, gravity_mps2}; }

CatenaryParams SpaceRunParams::controller_catenary() const { return controller_model.catenary(gravity_mps2); }

GuardContext3 SpaceRunParams::guard_context(const Vec3& base_m) const {
  return guard_context_of<GuardContext3>(base_m, controller_model, gravity_mps2, guard);
}

double SpaceRunParams::yaw_at(double t_s) const {
  double yaw = initial_yaw_rad, t0 = 0.0;
  for (const YawWaypoint3& w : waypoints) {
    const double t1 = t0 + w.waypoint.duration_s;
    if (t_s < t1) return yaw + (w.yaw_rad - yaw) * std::max(0.0, t_s - t0) / w.waypoint.duration_s;
    yaw = w.yaw_rad;
    t0 = t1;
  }
  return yaw;
}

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

SpaceRunParams space_run_params(const Scenario& s) {
  // Every field named, in declaration order: the shared sections as the planar tool reads them, s.space for
  // the 3-D forms.
  return SpaceRunParams{
      .clock = s.clock(),
      .gravity_mps2 = s.gravity_mps2,
      .cable = s.cable,
      .tool = RigidBodyParams{s.tool.body.mass_kg, s.space.tool_inertia_kgm2, s.gravity_mps2,
                              s.space.tool_max_thrust_n, s.space.tool_max_torque_nm},
      .controller_model = tool_controller_model(s),
      .guard = s.guard,
      .gains = s.tool.gains,
      .ehgo = s.tool.ehgo,
      .initial_tool_position_m = s.space.tool_initial_position_m,
      .initial_yaw_rad = s.space.tool_initial_yaw_rad,
      .waypoints = s.space.waypoints,
      .hover_position_m = s.space.base_hover_position_m,
      .base_mode = s.base.mode,
      .base_body = RigidBodyParams{s.base.body.mass_kg, s.space.base_inertia_kgm2, s.gravity_mps2,
                                   s.space.base_max_thrust_n, s.space.base_max_torque_nm},
      .base_gains = s.base.gains,
      .base_disturbance = s.space.base_disturbance,
  };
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
