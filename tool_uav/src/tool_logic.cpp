#include "tandem/tool_uav/tool_logic.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "tandem/core/catenary.hpp"
#include "tandem/core/limits.hpp"

namespace tandem::tool_uav {

using core::Vec2;
using core::Vec3;

// ---- once for both dimensions ----

template <class D>
ToolLogic<D>::ToolLogic(const ToolLogicParams<D>& params, core::ControllerKind kind)
    : params_(core::validated(params)),
      body_(Model::body(params_)),
      cparams_(params_.controller()),
      plant_catenary_(params_.catenary()),
      model_catenary_(params_.controller_catenary()),
      trajectory_(Model::plan(params_)),
      controller_(Model::controller(kind, cparams_)) {
  state_.p_m = Model::initial_position_m(params_);
  const Vec base0 = Model::initial_base_position_m(params_);
  const auto& waypoints = Model::waypoints(params_);
  if (!waypoints.empty()) {
    // Through the same guard as live commands (validate() has checked each waypoint as check_command would).
    const core::CommandResult r = append(waypoints, base0);
    if (!r.accepted) throw std::invalid_argument("scenario.tool.waypoints: " + r.reason);
  }
  trim(base0);
}

template <class D>
typename D::VehicleSample ToolLogic<D>::sample() const {
  return core::sample_of(step_, params_.clock.t_of(step_), core::VehicleId::kTool, state_);
}

template <class D>
core::CommandResult ToolLogic<D>::apply(const TrajectoryCommand& cmd, const Vec& base_position_m) {
  // The one check of a trajectory command, the same the node applies to what it receives (tandem/core/limits.hpp).
  if (std::string why = core::check_command(cmd, params_.clock.dt_s); !why.empty()) return {false, why};
  if (cmd.hold) {
    trajectory_.drop_pending(params_.clock.t_of(step_));
    return {true, ""};
  }
  return append(cmd.waypoints, base_position_m);
}

template <class D>
core::CommandResult ToolLogic<D>::append(const typename Model::Waypoints& waypoints, const Vec& base_position_m) {
  if (!base_position_m.allFinite()) return {false, "base position unknown"};
  // The domain guard, the same function the params' validation applies to the scenario's waypoints.
  Plan candidate = trajectory_;
  const double t_now = params_.clock.t_of(step_);
  const std::string why =
      core::check_guard(trajectory_, waypoints, t_now, params_.guard_context(base_position_m), &candidate);
  if (!why.empty()) return {false, why};
  trajectory_ = std::move(candidate);
  return {true, ""};
}

template <class D>
typename D::CableSample ToolLogic<D>::catenary_cable(const Vec& base_position_m) const {
  CableSample c;
  c.step = step_;
  c.t_s = params_.clock.t_of(step_);
  const auto cat = core::solve_catenary(base_position_m, state_.p_m, plant_catenary_);
  if (cat.status == core::CatenaryStatus::kOk) {
    c.force_on_tool_n = cat.force_on_tool_n;
    c.force_on_base_n = cat.force_on_base_n;
  } else {
    // Taut (outside the guard's domain): hold the last valid tension, as the controller does. The base end
    // then carries the cable's weight plus the tool end's pull reversed (force balance of the whole cable).
    Vec weight_n = Vec::Zero();
    weight_n[D::kDimension - 1] = plant_catenary_.lambda_kgpm * plant_catenary_.length_m * plant_catenary_.g_mps2;
    c.force_on_tool_n = -last_catenary_tension_n_;
    c.force_on_base_n = last_catenary_tension_n_ - weight_n;
  }
  return c;
}

// ---- the planar leaf: eq. 2 and the paper's law ----

namespace {
// sigma at step k (docs/MODEL.md, "Model error"): the believed model's acceleration for thrust_n at the measured
// attitude minus the plant's under the true cable tension T = -(cable force on the tool).
Vec2 lumped_residual(const core::ControlInput& in, double thrust_n, const Vec2& true_tension_n, double m_hat,
                     double m_true) {
  // sigma = (the acceleration the controller's model gives the applied thrust) - (the plant's), at t_k:
  //   [(f b(beta) - T^c)/M^ - g e_y] - [(f b(beta) - T)/M - g e_y] = (T - T^c)/M^ + (f b(beta) - T)(1/M^ - 1/M),
  // with b(beta) = (-sin beta, cos beta), T the true cable tension, T^c the believed catenary's. With the true
  // mass the second term is identically zero and is not formed, so that sigma keeps its bits.
  Vec2 sigma = (true_tension_n - in.catenary_tension_n) / m_hat;
  if (m_hat != m_true) {
    const Vec2 thrust = thrust_n * Vec2(-std::sin(in.beta_rad), std::cos(in.beta_rad));
    sigma += (thrust - true_tension_n) * (1.0 / m_hat - 1.0 / m_true);
  }
  return sigma;
}
}  // namespace

template <>
core::ControlInput ToolLogic<core::Planar>::control_input(const Vec2& base_position_m, core::CatenaryStatus* status) {
  core::ControlInput in;
  in.t_s = params_.clock.t_of(step_);
  in.p_m = state_.p_m;
  in.beta_rad = state_.beta_rad;
  in.v_mps = state_.v_mps;
  in.omega_radps = state_.omega_radps;
  in.desired = trajectory_.evaluate(in.t_s);
  const core::CatenaryResult2 cat = core::solve_catenary(base_position_m, state_.p_m, model_catenary_);
  if (status) *status = cat.status;
  // Outside the catenary's domain (taut) the last valid tension is held: the guard keeps goals inside.
  if (cat.status == core::CatenaryStatus::kOk) last_catenary_tension_n_ = -cat.force_on_tool_n;
  in.catenary_tension_n = last_catenary_tension_n_;
  return in;
}

template <>
void ToolLogic<core::Planar>::trim(const Vec2& base0_m) {
  // At rest with beta = beta^c for the catenary at the initial configuration.
  core::CatenaryStatus st;
  core::ControlInput in = control_input(base0_m, &st);
  if (st != core::CatenaryStatus::kOk) throw std::invalid_argument("scenario.tool.initial_position_m: cable is taut");
  state_.beta_rad =
      std::clamp(core::commanded_tilt(core::commanded_force(cparams_, in, Vec2::Zero(), Vec2::Zero())),
                 -cparams_.max_tilt_rad, cparams_.max_tilt_rad);
  in.beta_rad = state_.beta_rad;
  controller_->reset(in);
}

template <>
core::ToolTelemetry ToolLogic<core::Planar>::advance(const core::VehicleSample& base_k,
                                                     const core::CableSample& cable_k) {
  core::CatenaryStatus st;
  const core::ControlInput in = control_input(base_k.p_m, &st);
  last_ = controller_->update(in);
  const core::ControlOutput& u = last_;

  core::ToolTelemetry tel;
  tel.step = step_;
  tel.t_s = in.t_s;
  tel.p_desired_m = in.desired.p_m;
  tel.beta_c_rad = u.beta_c_rad;
  tel.thrust_n = u.thrust_n;
  tel.torque_nm = u.torque_nm;
  tel.sigma_true_mps2 = lumped_residual(in, u.thrust_n, -cable_k.force_on_tool_n, cparams_.mass_kg, body_.mass_kg);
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

// ---- the spatial leaf: the rigid body and the geometric law ----

template <>
core::ControlInput3 ToolLogic<core::Spatial>::control_input(const Vec3& base_position_m,
                                                            core::CatenaryStatus* status) {
  const double t_s = params_.clock.t_of(step_);
  const core::CatenaryResult3 cat = core::solve_catenary(base_position_m, state_.p_m, model_catenary_);
  if (cat.status == core::CatenaryStatus::kOk) last_catenary_tension_n_ = -cat.force_on_tool_n;  // else hold
  if (status) *status = cat.status;
  // SF reads the true velocity and rates; EHGO only the position and the attitude.
  return core::ControlInput3{t_s,
                             state_.p_m,
                             state_.r_wb,
                             state_.v_mps,
                             state_.omega_radps,
                             last_catenary_tension_n_,
                             trajectory_.evaluate(t_s),
                             trajectory_.yaw_at(t_s)};
}

template <>
void ToolLogic<core::Spatial>::trim(const Vec3& base0_m) {
  // At rest with the attitude the controller commands in the initial configuration.
  core::ControlInput3 in0 = control_input(base0_m, nullptr);
  state_.r_wb = core::commanded_attitude(core::commanded_force(cparams_, in0, Vec3::Zero(), Vec3::Zero()),
                                         in0.yaw_rad, cparams_.max_tilt_rad);
  in0.r_wb = state_.r_wb;
  controller_->reset(in0);
}

template <>
core::ToolTelemetry3 ToolLogic<core::Spatial>::advance(const core::VehicleSample3& base_k,
                                                       const core::CableSample3& cable_k) {
  const Vec3& force_on_tool_n = cable_k.force_on_tool_n;
  core::ToolTelemetry3 tel;
  const core::ControlInput3 in = control_input(base_k.p_m, &tel.catenary_status);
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
  const Vec3 thrust_w = last_.thrust_n * (state_.r_wb * Vec3::UnitZ());
  const Vec3 g_w(0.0, 0.0, params_.gravity_mps2);
  const Vec3 believed = (thrust_w - in.catenary_tension_n) / cparams_.mass_kg - g_w;
  const Vec3 plant = (thrust_w + force_on_tool_n) / body_.mass_kg - g_w;
  tel.sigma_true_mps2 = believed - plant;
  core::RigidBodyInput cmd;
  cmd.thrust_n = last_.thrust_n;
  cmd.torque_nm = last_.torque_nm;
  cmd.external_force_n = force_on_tool_n;
  const auto [next, sat] = core::step_rigid_body(body_, state_, cmd, params_.clock.dt_s);
  state_ = next;
  tel.actuation.saturation = sat;
  ++step_;
  return tel;
}

template class ToolLogic<core::Planar>;
template class ToolLogic<core::Spatial>;

}  // namespace tandem::tool_uav
