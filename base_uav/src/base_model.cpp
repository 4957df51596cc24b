#include "tandem/base_uav/base_model.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "tandem/core/catenary.hpp"
#include "tandem/core/limits.hpp"

namespace tandem::base_uav {

using core::Vec2;

// ---- the planar base ----

BaseModel<core::Planar>::BaseModel(const Params& params)
    : params_(core::validated(params)),
      body_(params_.uav()),
      catenary_(params_.catenary()),
      limits_(params_.command_limits()),
      disturbance_(params_.disturbance) {
  state_.p_m = params_.initial_position_m();
  state_.v_mps = params_.mode == core::BaseMode::kKinematic ? disturbance_rate(0.0) : Vec2::Zero();
  if (params_.mode == core::BaseMode::kDynamic) {
    const core::ControllerParams cp = params_.hover_controller();
    hover_ = core::make_controller(core::ControllerKind::kStateFeedback, cp);
    // Trim: level thrust vector that cancels the catenary force at the initial configuration.
    const auto cat = core::solve_catenary(state_.p_m, params_.initial_tool_position_m, catenary_);
    core::ControlInput in;
    in.p_m = state_.p_m;
    in.desired.p_m = params_.hover_position_m;
    in.catenary_tension_n = -cat.force_on_base_n;
    hover_->reset(in);
    state_.beta_rad = core::commanded_tilt(core::commanded_force(cp, in, Vec2::Zero(), Vec2::Zero()));
  }
}

core::PlanarDisturbance BaseModel<core::Planar>::disturbance() const { return disturbance_.latest(); }

Vec2 BaseModel<core::Planar>::disturbance_value(double t_s) const { return disturbance_.value(t_s); }
Vec2 BaseModel<core::Planar>::disturbance_rate(double t_s) const { return disturbance_.rate(t_s); }

core::VehicleSample BaseModel<core::Planar>::sample(std::int64_t k) const {
  return core::sample_of(k, params_.clock.t_of(k), core::VehicleId::kBase, state_);
}

core::CommandResult BaseModel<core::Planar>::apply(const core::DisturbanceCommand& cmd, double t_s) {
  // The one check of a disturbance command, the same the node applies to what it receives, and the same
  // limits as for the scenario file and the operator's lines (tandem/core/limits.hpp).
  if (const std::string why = core::check_command(cmd, limits_); !why.empty()) return {false, why};
  // A kinematic base's position is the disturbance: it is blended over, never jumps. A force switches at once.
  const double blend_s = params_.mode == core::BaseMode::kKinematic ? core::kDisturbanceBlendS : 0.0;
  disturbance_.replace(cmd.axis, cmd.disturbance, t_s, blend_s);
  return {true, ""};
}

void BaseModel<core::Planar>::advance(std::int64_t k, const core::CableSample& cable_k,
                                      const core::VehicleSample& tool_k) {
  const double t_next = params_.clock.t_of(k + 1);
  telemetry_ = core::BaseTelemetry{};
  telemetry_.step = k;
  telemetry_.t_s = params_.clock.t_of(k);
  if (params_.mode == core::BaseMode::kKinematic) {
    state_.p_m = params_.hover_position_m + disturbance_value(t_next);
    state_.v_mps = disturbance_rate(t_next);
  } else {
    const double t = params_.clock.t_of(k);
    const auto cat = core::solve_catenary(state_.p_m, tool_k.p_m, catenary_);
    core::ControlInput in;
    in.t_s = t;
    in.p_m = state_.p_m;
    in.beta_rad = state_.beta_rad;
    in.v_mps = state_.v_mps;
    in.omega_radps = state_.omega_radps;
    in.desired.p_m = params_.hover_position_m;
    if (cat.status == core::CatenaryStatus::kOk) in.catenary_tension_n = -cat.force_on_base_n;
    const core::ControlOutput u = hover_->update(in);
    core::PlanarUavInput pin;
    pin.thrust_n = u.thrust_n;
    pin.torque_nm = u.torque_nm;
    const core::Vec2 d = disturbance_value(t);
    pin.external_force_n = cable_k.force_on_base_n + d;
    state_ = core::step_planar_uav(body_, state_, pin, params_.clock.dt_s);
    telemetry_.thrust_n = u.thrust_n;
    telemetry_.torque_nm = u.torque_nm;
    telemetry_.beta_c_rad = u.beta_c_rad;
    telemetry_.tilt_clamped = u.tilt_clamped;
    telemetry_.disturbance_force_n = d;
  }
}

// ---- the 3-D base ----

namespace {
const core::ControlOutput3 kNoControl{};
}  // namespace

BaseModel<core::Spatial>::BaseModel(const Params& params)
    : clock_(core::validated(params).clock), limits_(params.command_limits()) {
  if (params.base_mode == core::BaseMode::kDynamic) dynamic_.emplace(params.dynamic_base(), params.initial_tool_position_m);
  else kinematic_.emplace(params.hover_position_m, params.base_disturbance);
}

core::RigidBodyState BaseModel<core::Spatial>::state(std::int64_t k) const {
  return dynamic_ ? dynamic_->state() : kinematic_->state_at(clock_.t_of(k));
}

core::VehicleSample3 BaseModel<core::Spatial>::sample(std::int64_t k) const {
  return core::sample_of(k, clock_.t_of(k), core::VehicleId::kBase, state(k));
}

core::CommandResult BaseModel<core::Spatial>::apply(const core::DisturbanceCommand& cmd, double t_s) {
  // The planar base's rules on three axes: the one check, then the kinematic base blends (KinematicBase3d::replace)
  // and the dynamic base's force switches at once (DynamicBase3d::replace).
  if (const std::string why = core::check_command(cmd, limits_); !why.empty()) return {false, why};
  if (dynamic_) dynamic_->replace(cmd.axis, cmd.disturbance, t_s);
  else kinematic_->replace(cmd.axis, cmd.disturbance, t_s);
  return {true, ""};
}

core::SpatialDisturbance BaseModel<core::Spatial>::disturbance() const {
  return dynamic_ ? dynamic_->disturbance() : kinematic_->disturbance();
}

void BaseModel<core::Spatial>::advance(std::int64_t k, const core::CableSample3& cable_k,
                                       const core::VehicleSample3& tool_k) {
  telemetry_ = core::BaseTelemetry3{};
  telemetry_.step = k;
  telemetry_.t_s = clock_.t_of(k);
  if (dynamic_) {
    telemetry_.actuation.saturation = dynamic_->advance(telemetry_.t_s, cable_k.force_on_base_n, tool_k.p_m);
    const core::ControlOutput3& u = dynamic_->last_control();
    telemetry_.actuation.thrust_n = u.thrust_n;
    telemetry_.actuation.torque_nm = u.torque_nm;
    telemetry_.actuation.tilt_clamped = u.tilt_clamped;
  }
}

const core::ControlOutput3& BaseModel<core::Spatial>::last_control() const {
  return dynamic_ ? dynamic_->last_control() : kNoControl;
}

}  // namespace tandem::base_uav
