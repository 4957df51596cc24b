#include "tandem/base_uav/base_logic.hpp"

#include <cmath>
#include <stdexcept>

#include "tandem/core/catenary.hpp"
#include "tandem/core/limits.hpp"

namespace tandem::base_uav {

using core::Vec2;

BaseUavLogic::BaseUavLogic(const core::Scenario& scenario)
    : scenario_(scenario), disturbance_(scenario.base.disturbance) {
  state_.p_m = core::initial_base_position(scenario_);
  state_.v_mps = scenario_.base.mode == core::BaseMode::kKinematic ? disturbance_.rate(0.0) : Vec2::Zero();
  if (scenario_.base.mode == core::BaseMode::kDynamic) {
    core::ControllerParams cp;
    cp.mass_kg = scenario_.base.body.mass_kg;
    cp.inertia_kgm2 = scenario_.base.body.inertia_kgm2;
    cp.g_mps2 = scenario_.g_mps2;
    cp.period_s = scenario_.control_period_s;
    cp.max_tilt_rad = M_PI / 2.0 - scenario_.guard.tilt_margin_rad;
    cp.gains = scenario_.base.gains;
    hover_ = core::make_controller(core::ControllerKind::kStateFeedback, cp);
    // Trim: level thrust vector that cancels the catenary force at the initial configuration.
    const auto cat = core::solve_catenary(state_.p_m, scenario_.tool.initial_position_m, scenario_.catenary());
    core::ControlInput in;
    in.p_m = state_.p_m;
    in.desired.p_m = scenario_.base.hover_position_m;
    in.catenary_tension_n = -cat.force_on_base_n;
    hover_->reset(in);
    state_.beta_rad = core::commanded_tilt(core::commanded_force(cp, in, Vec2::Zero(), Vec2::Zero()));
  }
}

core::VehicleSample BaseUavLogic::sample() const {
  core::VehicleSample s;
  s.step = step_;
  s.t_s = static_cast<double>(step_) * scenario_.control_period_s;
  s.vehicle = core::VehicleId::kBase;
  s.p_m = state_.p_m;
  s.v_mps = state_.v_mps;
  s.beta_rad = state_.beta_rad;
  s.omega_radps = state_.omega_radps;
  return s;
}

core::CommandResult BaseUavLogic::apply(const core::DisturbanceCommand& cmd) {
  if (cmd.axis != 0 && cmd.axis != 1) return {false, "axis = " + std::to_string(cmd.axis) + ": must be 0 (x) or 1 (y)"};
  // The same rule as for the scenario file and the operator's lines (tandem/core/limits.hpp).
  const std::string why = core::check_disturbance(cmd.disturbance, cmd.axis == 0 ? "disturbance.x" : "disturbance.y",
                                                  core::command_limits(scenario_));
  if (!why.empty()) return {false, why};
  disturbance_.axis[static_cast<std::size_t>(cmd.axis)] = cmd.disturbance;
  return {true, ""};
}

void BaseUavLogic::advance(const core::CableSample& cable_k, const core::VehicleSample& tool_k) {
  const double T = scenario_.control_period_s;
  const double t_next = static_cast<double>(step_ + 1) * T;
  if (scenario_.base.mode == core::BaseMode::kKinematic) {
    state_.p_m = scenario_.base.hover_position_m + disturbance_.value(t_next);
    state_.v_mps = disturbance_.rate(t_next);
  } else {
    const double t = static_cast<double>(step_) * T;
    const auto cat = core::solve_catenary(state_.p_m, tool_k.p_m, scenario_.catenary());
    core::ControlInput in;
    in.t_s = t;
    in.p_m = state_.p_m;
    in.beta_rad = state_.beta_rad;
    in.v_mps = state_.v_mps;
    in.omega_radps = state_.omega_radps;
    in.desired.p_m = scenario_.base.hover_position_m;
    if (cat.status == core::CatenaryStatus::kOk) in.catenary_tension_n = -cat.force_on_base_n;
    const core::ControlOutput u = hover_->update(in);
    core::PlanarUavInput pin;
    pin.thrust_n = u.thrust_n;
    pin.torque_nm = u.torque_nm;
    pin.external_force_n = cable_k.force_on_base_n + disturbance_.value(t);
    state_ = core::step_planar_uav(scenario_.base.body, state_, pin, T);
  }
  ++step_;
}

}  // namespace tandem::base_uav
