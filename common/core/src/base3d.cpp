/// @file base3d.cpp
/// The 3-D base UAV: kinematic (displaced hover point) and dynamic (rigid body with a catenary-cancelling
/// hover law).
#include "tandem/core/base3d.hpp"

#include "validate_util.hpp"

namespace tandem::core {

RigidBodyState KinematicBase3d::state_at(double t_s) const {
  RigidBodyState s;
  s.p_m = hover_m_ + disturbance_.value(t_s);
  s.v_mps = disturbance_.rate(t_s);
  return s;
}

Controller3dParams hover_controller_params(const DynamicBase3dParams& p) {
  Controller3dParams c;
  c.mass_kg = p.body.mass_kg;
  c.inertia_kgm2 = p.body.inertia_kgm2;
  c.g_mps2 = p.body.g_mps2;
  c.period_s = p.period_s;
  c.max_tilt_rad = p.max_tilt_rad;
  c.gains = p.gains;
  return c;
}

void validate(const DynamicBase3dParams& p, const char* prefix) {
  validate(p.body, prefix);
  validate(hover_controller_params(p), prefix);
  for (int i = 0; i < 3; ++i) {
    detail::require_finite(prefix, "hover_position_m", p.hover_position_m[i]);
    static const char* const kAxis[] = {"disturbance.x", "disturbance.y", "disturbance.z"};
    validate(p.disturbance_n.axis[static_cast<std::size_t>(i)], detail::join(prefix, kAxis[i]).c_str());
  }
  detail::require_finite(prefix, "hover_yaw_rad", p.hover_yaw_rad);
}

namespace {
const DynamicBase3dParams& validated(const DynamicBase3dParams& p) {
  validate(p, "scenario.base");  // its params are the scenario's base keys (SpaceRunParams::dynamic_base)
  return p;
}
}  // namespace

DynamicBase3d::DynamicBase3d(const DynamicBase3dParams& p, const Vec3& tool_position_m)
    : p_(validated(p)), disturbance_n_(p_.disturbance_n), hover_(hover_controller_params(p_)) {
  state_.p_m = p_.hover_position_m;
  ControlInput3 in = control_input(0.0, tool_position_m);
  state_.r_wb = commanded_attitude(commanded_force(hover_controller_params(p_), in, Vec3::Zero(), Vec3::Zero()),
                                   p_.hover_yaw_rad, p_.max_tilt_rad);
  in.r_wb = state_.r_wb;
  hover_.reset(in);
}

ControlInput3 DynamicBase3d::control_input(double t_s, const Vec3& tool_position_m) {
  ControlInput3 in;
  in.t_s = t_s;
  in.p_m = state_.p_m;
  in.r_wb = state_.r_wb;
  in.v_mps = state_.v_mps;
  in.omega_radps = state_.omega_radps;
  in.desired.p_m = p_.hover_position_m;
  in.yaw_rad = p_.hover_yaw_rad;
  const CatenaryResult3 cat = solve_catenary(state_.p_m, tool_position_m, p_.catenary);
  if (cat.status == CatenaryStatus::kOk) last_tension_n_ = -cat.force_on_base_n;
  in.catenary_tension_n = last_tension_n_;
  return in;
}

ActuatorSaturation DynamicBase3d::advance(double t_s, const Vec3& cable_force_on_base_n, const Vec3& tool_position_m) {
  last_ = hover_.update(control_input(t_s, tool_position_m));
  RigidBodyInput u;
  u.thrust_n = last_.thrust_n;
  u.torque_nm = last_.torque_nm;
  u.external_force_n = cable_force_on_base_n + disturbance_n_.value(t_s);
  const auto [next, sat] = step_rigid_body(p_.body, state_, u, p_.period_s);
  state_ = next;
  return sat;
}

}  // namespace tandem::core
