#include "tandem/tool_uav/tool_logic.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "tandem/core/catenary.hpp"
#include "tandem/core/limits.hpp"

namespace tandem::tool_uav {

using core::Vec2;

ToolUavLogic::ToolUavLogic(const core::ToolUavParams& params, core::ControllerKind kind)
    : params_(core::validated(params)),
      body_(params_.uav()),
      cparams_(params_.controller()),
      plant_catenary_(params_.catenary()),
      model_catenary_(params_.controller_catenary()),
      trajectory_(params_.initial_position_m),
      controller_(core::make_controller(kind, cparams_)) {
  state_.p_m = params_.initial_position_m;
  const Vec2 base0 = params_.initial_base_position_m;
  if (!params_.waypoints.empty()) {
    // Through the same guard as live commands (validate() has checked each waypoint as check_command would).
    const core::CommandResult r = append(params_.waypoints, base0);
    if (!r.accepted) throw std::invalid_argument("scenario.tool.waypoints: " + r.reason);
  }
  // Trim: at rest with beta = beta^c for the catenary at the initial configuration.
  core::CatenaryStatus st;
  core::ControlInput in = control_input(base0, &st);
  if (st != core::CatenaryStatus::kOk) throw std::invalid_argument("scenario.tool.initial_position_m: cable is taut");
  state_.beta_rad =
      std::clamp(core::commanded_tilt(core::commanded_force(cparams_, in, Vec2::Zero(), Vec2::Zero())),
                 -cparams_.max_tilt_rad, cparams_.max_tilt_rad);
  in.beta_rad = state_.beta_rad;
  controller_->reset(in);
}

core::VehicleSample ToolUavLogic::sample() const {
  return core::sample_of(step_, params_.clock.t_of(step_), core::VehicleId::kTool, state_);
}

core::ControlInput ToolUavLogic::control_input(const Vec2& base_position_m, core::CatenaryStatus* status) {
  core::ControlInput in;
  in.t_s = params_.clock.t_of(step_);
  in.p_m = state_.p_m;
  in.beta_rad = state_.beta_rad;
  in.v_mps = state_.v_mps;
  in.omega_radps = state_.omega_radps;
  in.desired = trajectory_.evaluate(in.t_s);
  const core::CatenaryResult2 cat = core::solve_catenary(base_position_m, state_.p_m, model_catenary_);
  *status = cat.status;
  // Outside the catenary's domain (taut) the last valid tension is held: the guard keeps goals inside.
  if (cat.status == core::CatenaryStatus::kOk) last_catenary_tension_n_ = -cat.force_on_tool_n;
  in.catenary_tension_n = last_catenary_tension_n_;
  return in;
}

Vec2 ToolUavLogic::lumped_residual(const core::ControlInput& in, double thrust_n, const Vec2& true_tension_n) const {
  // sigma = (the acceleration the controller's model gives the applied thrust) - (the plant's), at t_k:
  //   [(f b(beta) - T^c)/M^ - g e_y] - [(f b(beta) - T)/M - g e_y] = (T - T^c)/M^ + (f b(beta) - T)(1/M^ - 1/M),
  // with b(beta) = (-sin beta, cos beta), T the true cable tension, T^c the believed catenary's. With the true
  // mass the second term is identically zero and is not formed, so that sigma keeps its bits.
  const double m_hat = cparams_.mass_kg;
  Vec2 sigma = (true_tension_n - in.catenary_tension_n) / m_hat;
  if (m_hat != body_.mass_kg) {
    const Vec2 thrust = thrust_n * Vec2(-std::sin(in.beta_rad), std::cos(in.beta_rad));
    sigma += (thrust - true_tension_n) * (1.0 / m_hat - 1.0 / body_.mass_kg);
  }
  return sigma;
}

core::CommandResult ToolUavLogic::apply(const core::TrajectoryCommand& cmd, const Vec2& base_position_m) {
  // The one check of a trajectory command, the same the node applies to what it receives (tandem/core/limits.hpp).
  if (std::string why = core::check_command(cmd, params_.clock.dt_s); !why.empty()) return {false, why};
  if (cmd.hold) {
    trajectory_.drop_pending(params_.clock.t_of(step_));
    return {true, ""};
  }
  return append(cmd.waypoints, base_position_m);
}

core::CommandResult ToolUavLogic::append(const std::vector<core::Waypoint>& waypoints, const Vec2& base_position_m) {
  if (!base_position_m.allFinite()) return {false, "base position unknown"};
  // The domain guard, the same function the params' validation applies to the scenario's waypoints.
  core::Trajectory candidate = trajectory_;
  const double t_now = params_.clock.t_of(step_);
  const std::string why =
      core::check_guard(trajectory_, waypoints, t_now, params_.guard_context(base_position_m), &candidate);
  if (!why.empty()) return {false, why};
  trajectory_ = std::move(candidate);
  return {true, ""};
}

core::CableSample ToolUavLogic::catenary_cable(const Vec2& base_position_m) const {
  core::CableSample c;
  c.step = step_;
  c.t_s = params_.clock.t_of(step_);
  const core::CatenaryResult2 cat = core::solve_catenary(base_position_m, state_.p_m, plant_catenary_);
  if (cat.status == core::CatenaryStatus::kOk) {
    c.force_on_tool_n = cat.force_on_tool_n;
    c.force_on_base_n = cat.force_on_base_n;
  } else {
    // Taut (outside the guard's domain): hold the last valid tension, as the controller does. The base end
    // then carries the cable's weight plus the tool end's pull reversed (force balance of the whole cable).
    c.force_on_tool_n = -last_catenary_tension_n_;
    c.force_on_base_n =
        last_catenary_tension_n_ - Vec2(0.0, plant_catenary_.lambda_kgpm * plant_catenary_.length_m * plant_catenary_.g_mps2);
  }
  return c;
}

core::ToolTelemetry ToolUavLogic::advance(const core::VehicleSample& base_k, const core::CableSample& cable_k) {
  core::CatenaryStatus st;
  const core::ControlInput in = control_input(base_k.p_m, &st);
  const core::ControlOutput u = controller_->update(in);

  core::ToolTelemetry tel;
  tel.step = step_;
  tel.t_s = in.t_s;
  tel.p_desired_m = in.desired.p_m;
  tel.beta_c_rad = u.beta_c_rad;
  tel.thrust_n = u.thrust_n;
  tel.torque_nm = u.torque_nm;
  tel.sigma_true_mps2 = lumped_residual(in, u.thrust_n, -cable_k.force_on_tool_n);
  tel.sigma_hat_mps2 = u.sigma_hat_mps2;
  tel.sigma_beta_hat_radps2 = u.sigma_beta_hat_radps2;
  tel.velocity_error_hat_mps = u.velocity_error_hat_mps;
  tel.catenary_tension_n = in.catenary_tension_n;
  tel.catenary_status = st;
  tel.base_position_used_m = base_k.p_m;
  tel.base_sample_step = base_k.step;

  core::PlanarUavInput pin;
  pin.thrust_n = u.thrust_n;
  pin.torque_nm = u.torque_nm;
  pin.external_force_n = cable_k.force_on_tool_n;
  state_ = core::step_planar_uav(body_, state_, pin, params_.clock.dt_s);
  ++step_;
  return tel;
}

}  // namespace tandem::tool_uav
