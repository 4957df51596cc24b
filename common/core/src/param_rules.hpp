#pragma once
// The rules the components' params are checked by, named by the scenario's keys (component_params.cpp for the
// planar components, space_run_params.cpp for the 3-D run): one definition of each, shared by both.
#include <cmath>
#include <string>

#include "tandem/core/component_params.hpp"
#include "tandem/core/inertia.hpp"
#include "validate_util.hpp"

namespace tandem::core::detail {

inline void require_point(const std::string& path, const Vec2& p) {
  for (int i = 0; i < 2; ++i) {
    const std::string key = path + (i == 0 ? "[0]" : "[1]");
    if (!std::isfinite(p[i])) fail(key, p[i], "must be finite");
    if (!(std::abs(p[i]) <= limits::kMaxAbsPositionM))
      fail(key, p[i], "|x| must be <= " + detail::fmt_value(limits::kMaxAbsPositionM) + " m");
  }
}
inline void require_point3(const std::string& path, const Vec3& p) {
  static const char* const kIndex[] = {"[0]", "[1]", "[2]"};
  for (int i = 0; i < 3; ++i) {
    const std::string key = path + kIndex[i];
    if (!std::isfinite(p[i])) fail(key, p[i], "must be finite");
    if (!(std::abs(p[i]) <= limits::kMaxAbsPositionM))
      fail(key, p[i], "|x| must be <= " + detail::fmt_value(limits::kMaxAbsPositionM) + " m");
  }
}
// A vehicle's mass (> 0 checked first): within what a multirotor weighs.
inline void require_mass(const char* prefix, double mass_kg) {
  if (!(mass_kg >= limits::kMinVehicleMassKg && mass_kg <= limits::kMaxVehicleMassKg))
    fail(detail::join(prefix, "mass_kg"), mass_kg,
         "must be in [" + detail::fmt_value(limits::kMinVehicleMassKg) + ", " +
             detail::fmt_value(limits::kMaxVehicleMassKg) + "] kg");
}
// A yaw reference: finite, and within the states' angle bound (the yaw reference turns the tool that many times).
inline void require_yaw(const std::string& key, double yaw_rad) {
  if (!std::isfinite(yaw_rad)) fail(key, yaw_rad, "must be finite");
  if (!(std::abs(yaw_rad) <= limits::kMaxAbsAngleRad))
    fail(key, yaw_rad, "|yaw| must be <= " + detail::fmt_value(limits::kMaxAbsAngleRad) + " rad");
}
inline void require(const std::string& why) {
  if (!why.empty()) throw std::invalid_argument(why);
}
// A 3-D vehicle's plant: mass, principal moments (require_inertia: the triangle inequality of a rigid body's),
// actuator bounds (the tool's and the dynamic base's): the rigid body's own rules, named by the scenario's keys.
inline void require_rigid_body(const char* prefix, const RigidBodyParams& b) {
  core::validate(b, prefix);
  require_mass(prefix, b.mass_kg);
}
inline void require_body(const char* prefix, const BodyParams& b) {
  detail::require_positive(prefix, "mass_kg", b.mass_kg);
  require_mass(prefix, b.mass_kg);
  require_inertia(detail::join(prefix, "inertia_kgm2"), b.inertia_kgm2);
}
inline void require_tilt_margin(double margin_rad) {
  detail::require_positive("scenario.guard", "tilt_margin_rad", margin_rad);
  if (!(margin_rad < M_PI / 2.0)) fail("scenario.guard.tilt_margin_rad", margin_rad, "must be < pi/2");
}
// The catenary's part of the cable (what the vehicles' models use of it).
inline void require_catenary_cable(double length_m, double lambda_kgpm) {
  detail::require_positive("scenario.cable", "length_m", length_m);
  detail::require_positive("scenario.cable", "lambda_kgpm", lambda_kgpm);
}

// The lumped-mass cable's params from the scenario's cable and the run's gravity (planar and 3-D alike).
inline CableParams cable_params(const CableProperties& cable, double gravity_mps2) {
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
inline void require_dynamic_cable(const CableParams& m, const SimClock& clock) {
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

}  // namespace tandem::core::detail
