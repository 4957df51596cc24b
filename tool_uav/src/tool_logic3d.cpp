#include "tandem/tool_uav/tool_logic3d.hpp"

#include <stdexcept>
#include <string>
#include <vector>

#include "tandem/core/guard3d.hpp"

namespace tandem::tool_uav {

ToolUav3dLogic::ToolUav3dLogic(const core::SpaceRunParams& params, core::ControllerKind kind)
    : params_(core::validated(params)),
      cparams_(params_.controller()),
      model_catenary_(params_.controller_catenary()),
      controller_(core::make_controller3d(kind, cparams_)),
      plan_(params_.initial_tool_position_m) {
  const core::Vec3 base0 = params_.initial_base_position_m();
  std::vector<core::Waypoint3> plain;
  for (const auto& w : params_.waypoints) plain.push_back(w.waypoint);
  if (!plain.empty()) {
    const std::string why = core::check_guard3d(core::Trajectory3(params_.initial_tool_position_m), plain, 0.0,
                                                params_.guard_context(base0), &plan_);
    if (!why.empty()) throw std::invalid_argument("scenario.tool.waypoints: " + why);
  }
  state_.p_m = params_.initial_tool_position_m;
  // Trim: at rest with the attitude the controller commands in the initial configuration.
  core::ControlInput3 in0 = control_input(base0, nullptr);
  state_.r_wb = core::commanded_attitude(core::commanded_force(cparams_, in0, core::Vec3::Zero(), core::Vec3::Zero()),
                                         in0.yaw_rad, cparams_.max_tilt_rad);
  in0.r_wb = state_.r_wb;
  controller_->reset(in0);
}

core::VehicleSample3 ToolUav3dLogic::sample() const {
  return core::sample_of(step_, params_.clock.t_of(step_), core::VehicleId::kTool, state_);
}

core::ControlInput3 ToolUav3dLogic::control_input(const core::Vec3& base_position_m, core::CatenaryStatus* status) {
  const double t_s = params_.clock.t_of(step_);
  const core::CatenaryResult3 cat = core::solve_catenary(base_position_m, state_.p_m, model_catenary_);
  if (cat.status == core::CatenaryStatus::kOk) tension_n_ = -cat.force_on_tool_n;  // else hold the last valid one
  if (status) *status = cat.status;
  // SF reads the true velocity and rates; EHGO only the position and the attitude.
  return core::ControlInput3{t_s, state_.p_m, state_.r_wb, state_.v_mps, state_.omega_radps, tension_n_,
                             plan_.evaluate(t_s), params_.yaw_at(t_s)};
}

core::ToolTelemetry3 ToolUav3dLogic::advance(const core::Vec3& base_position_m, const core::Vec3& force_on_tool_n) {
  core::ToolTelemetry3 tel;
  const core::ControlInput3 in = control_input(base_position_m, &tel.catenary_status);
  last_ = controller_->update(in);
  tel.step = step_;
  tel.t_s = in.t_s;
  tel.p_desired_m = in.desired.p_m;
  tel.yaw_reference_rad = in.yaw_rad;
  tel.catenary_tension_n = in.catenary_tension_n;
  tel.actuation.thrust_n = last_.thrust_n;
  tel.actuation.torque_nm = last_.torque_nm;
  tel.actuation.tilt_clamped = last_.tilt_clamped;
  tel.sigma_hat_mps2 = last_.sigma_hat_mps2;
  tel.velocity_error_hat_mps = last_.velocity_error_hat_mps;
  // sigma: the believed model's acceleration for this thrust and attitude minus the plant's, under the true
  // cable force (docs/MODEL.md, "Model error", in 3-D).
  const core::Vec3 thrust_w = last_.thrust_n * (state_.r_wb * core::Vec3::UnitZ());
  const core::Vec3 g_w(0.0, 0.0, params_.gravity_mps2);
  const core::Vec3 believed = (thrust_w - in.catenary_tension_n) / cparams_.mass_kg - g_w;
  const core::Vec3 plant = (thrust_w + force_on_tool_n) / params_.tool.mass_kg - g_w;
  tel.sigma_true_mps2 = believed - plant;
  core::RigidBodyInput cmd;
  cmd.thrust_n = last_.thrust_n;
  cmd.torque_nm = last_.torque_nm;
  cmd.external_force_n = force_on_tool_n;
  const auto [next, sat] = core::step_rigid_body(params_.tool, state_, cmd, params_.clock.dt_s);
  state_ = next;
  tel.actuation.saturation = sat;
  ++step_;
  return tel;
}

}  // namespace tandem::tool_uav
