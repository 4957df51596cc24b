#include "tandem/base_uav/base_logic3d.hpp"

namespace tandem::base_uav {

namespace {
const core::ControlOutput3 kNoControl{};
}  // namespace

BaseUav3dLogic::BaseUav3dLogic(const core::SpaceRunParams& params) : clock_(core::validated(params).clock) {
  if (params.base_mode == core::BaseMode::kDynamic) dynamic_.emplace(params.dynamic_base(), params.initial_tool_position_m);
  else kinematic_.emplace(params.hover_position_m, params.base_disturbance);
}

core::RigidBodyState BaseUav3dLogic::state() const {
  return dynamic_ ? dynamic_->state() : kinematic_->state_at(clock_.t_of(step_));
}

core::VehicleSample3 BaseUav3dLogic::sample() const {
  return core::sample_of(step_, clock_.t_of(step_), core::VehicleId::kBase, state());
}

core::BaseTelemetry3 BaseUav3dLogic::advance(const core::Vec3& force_on_base_n, const core::Vec3& tool_position_m) {
  core::BaseTelemetry3 tel;
  tel.step = step_;
  tel.t_s = clock_.t_of(step_);
  if (dynamic_) {
    tel.actuation.saturation = dynamic_->advance(tel.t_s, force_on_base_n, tool_position_m);
    const core::ControlOutput3& u = dynamic_->last_control();
    tel.actuation.thrust_n = u.thrust_n;
    tel.actuation.torque_nm = u.torque_nm;
    tel.actuation.tilt_clamped = u.tilt_clamped;
  }
  ++step_;
  return tel;
}

const core::ControlOutput3& BaseUav3dLogic::last_control() const { return dynamic_ ? dynamic_->last_control() : kNoControl; }

}  // namespace tandem::base_uav
