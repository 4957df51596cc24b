/// @file space_run_params.cpp
/// A dimension: 3 run's params (SpaceRunParams): the rules they are checked by, named by the scenario's keys (the
/// planar components' own, param_rules.hpp, in their 3-D forms), and what each 3-D model is given of them.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "param_rules.hpp"
#include "tandem/core/component_params.hpp"
#include "tandem/core/scenario.hpp"

namespace tandem::core {

using namespace detail;

void SpaceRunParams::validate() const {
  core::validate(clock);
  validate_gravity(gravity_mps2);
  require_dynamic_cable(cable_model(), clock);  // as the planar cable process checks it
  // The tool: guard, plant (the 3-D body and its actuator bounds), believed model; then the gains.
  require_tool(guard, cable.length_m, [&] { require_rigid_body("scenario.tool", tool); }, controller_model);
  // The believed principal moments meet the plant's rule (the model's other values are checked by require_tool).
  require_inertia("scenario.tool.controller_model.inertia_kgm2", controller_inertia_kgm2);
  core::validate(gains, "scenario.tool.gains");
  core::validate(ehgo, "scenario.tool.ehgo");
  require_point3("scenario.tool.initial_position_m", initial_tool_position_m);
  require_yaw("scenario.tool.initial_yaw_rad", initial_yaw_rad);
  // The base: its hover point; the dynamic base's plant and hover gains (checked whatever the mode, as the
  // planar base's); its per-axis disturbance, with the limits of its mode (a displacement or a force).
  require_point3("scenario.base.hover_position_m", hover_position_m);
  require_yaw("scenario.base.hover_yaw_rad", hover_yaw_rad);
  require_rigid_body("scenario.base", base_body);
  core::validate(base_gains, "scenario.base.gains");
  const CommandLimits lim = command_limits();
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
  b.hover_yaw_rad = hover_yaw_rad;
  b.hover_position_m = hover_position_m;
  b.catenary = catenary();
  b.disturbance_n = base_disturbance;
  return b;
}

CommandLimits SpaceRunParams::command_limits() const {
  CommandLimits lim;
  lim.dynamic_base = base_mode == BaseMode::kDynamic;
  lim.cable_length_m = cable.length_m;
  lim.base_weight_n = base_body.mass_kg * gravity_mps2;
  lim.control_period_s = clock.dt_s;
  lim.dimension = 3;
  return lim;
}

CableParams SpaceRunParams::cable_model() const { return cable_params(cable, gravity_mps2); }

Controller3dParams SpaceRunParams::controller() const {
  Controller3dParams p;
  p.mass_kg = controller_model.mass_kg;
  p.inertia_kgm2 = controller_inertia_kgm2;  // believed (the plant's unless the scenario says otherwise)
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

// ---- from the scenario ----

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
      .controller_inertia_kgm2 = s.space.tool_believed_inertia_kgm2.value_or(s.space.tool_inertia_kgm2),
      .guard = s.guard,
      .gains = s.tool.gains,
      .ehgo = s.tool.ehgo,
      .initial_tool_position_m = s.space.tool_initial_position_m,
      .initial_yaw_rad = s.space.tool_initial_yaw_rad,
      .waypoints = s.space.waypoints,
      .hover_position_m = s.space.base_hover_position_m,
      .hover_yaw_rad = s.space.base_hover_yaw_rad,
      .base_mode = s.base.mode,
      .base_body = RigidBodyParams{s.base.body.mass_kg, s.space.base_inertia_kgm2, s.gravity_mps2,
                                   s.space.base_max_thrust_n, s.space.base_max_torque_nm},
      .base_gains = s.base.gains,
      .base_disturbance = s.space.base_disturbance,
  };
}

}  // namespace tandem::core
