#include "tandem/sim/run3d.hpp"

#include <optional>
#include <stdexcept>
#include <string>

#include "tandem/core/base3d.hpp"
#include "tandem/core/guard3d.hpp"

namespace tandem::sim {

namespace {

// The tool's side of a 3-D run: its rigid body, its controller, its plan and the catenary it cancels.
class Tool3d {
 public:
  Tool3d(const core::SpaceRunParams& p, core::ControllerKind kind, const core::Vec3& base0_m)
      : p_(p), cparams_(p.controller()), model_catenary_(p.controller_catenary()),
        controller_(core::make_controller3d(kind, cparams_)) {
    std::vector<core::Waypoint3> plain;
    for (const auto& w : p.waypoints) plain.push_back(w.waypoint);
    plan_ = core::Trajectory3(p.initial_tool_position_m);
    if (!plain.empty()) {
      const std::string why = core::check_guard3d(core::Trajectory3(p.initial_tool_position_m), plain, 0.0,
                                                  p.guard_context(base0_m), &plan_);
      if (!why.empty()) throw std::invalid_argument("scenario.tool.waypoints: " + why);
    }
    state_.p_m = p.initial_tool_position_m;
    // Trim: at rest with the attitude the controller commands in the initial configuration.
    core::ControlInput3 in0 = input(0.0, base0_m, nullptr);
    state_.r_wb = core::commanded_attitude(core::commanded_force(cparams_, in0, core::Vec3::Zero(), core::Vec3::Zero()),
                                           in0.yaw_rad, cparams_.max_tilt_rad);
    in0.r_wb = state_.r_wb;
    controller_->reset(in0);
  }

  const core::RigidBodyState& state() const { return state_; }

  /// Control at t from the tool's state and the base's position, then the plant over the period under the
  /// cable's force. Fills the record's tool fields.
  void advance(double t_s, const core::Vec3& base_m, const core::Vec3& force_on_tool_n, core::StepRecord3& r) {
    const core::ControlInput3 in = input(t_s, base_m, &r.catenary_status);
    r.control = controller_->update(in);
    r.tool = state_;
    r.p_desired_m = in.desired.p_m;
    r.yaw_reference_rad = in.yaw_rad;
    r.catenary_tension_n = in.catenary_tension_n;
    // sigma: the believed model's acceleration for this thrust and attitude minus the plant's, under the true
    // cable force (docs/MODEL.md, "Model error", in 3-D).
    const core::Vec3 thrust_w = r.control.thrust_n * (state_.r_wb * core::Vec3::UnitZ());
    const core::Vec3 g_w(0.0, 0.0, p_.gravity_mps2);
    const core::Vec3 believed = (thrust_w - in.catenary_tension_n) / cparams_.mass_kg - g_w;
    const core::Vec3 plant = (thrust_w + force_on_tool_n) / p_.tool.mass_kg - g_w;
    r.sigma_true_mps2 = believed - plant;
    core::RigidBodyInput cmd;
    cmd.thrust_n = r.control.thrust_n;
    cmd.torque_nm = r.control.torque_nm;
    cmd.external_force_n = force_on_tool_n;
    const auto [next, sat] = core::step_rigid_body(p_.tool, state_, cmd, p_.clock.dt_s);
    state_ = next;
    r.saturation = sat;
  }

 private:
  core::ControlInput3 input(double t_s, const core::Vec3& base_m, core::CatenaryStatus* status) {
    const core::CatenaryResult3 cat = core::solve_catenary(base_m, state_.p_m, model_catenary_);
    if (cat.status == core::CatenaryStatus::kOk) tension_n_ = -cat.force_on_tool_n;  // else hold the last valid one
    if (status) *status = cat.status;
    // SF reads the true velocity and rates; EHGO only the position and the attitude.
    return core::ControlInput3{t_s, state_.p_m, state_.r_wb, state_.v_mps, state_.omega_radps, tension_n_,
                               plan_.evaluate(t_s), p_.yaw_at(t_s)};
  }

  core::SpaceRunParams p_;
  core::Controller3dParams cparams_;
  core::CatenaryParams model_catenary_;
  std::unique_ptr<core::Controller3d> controller_;
  core::Trajectory3 plan_{core::Vec3::Zero()};
  core::RigidBodyState state_{};
  core::Vec3 tension_n_{core::Vec3::Zero()};
};

// The base's side of a 3-D run: kinematic (a function of time) or dynamic (a rigid body flown by its hover law,
// trimmed against the catenary to the tool's initial position).
class Base3d {
 public:
  explicit Base3d(const core::SpaceRunParams& p) {
    if (p.base_mode == core::BaseMode::kDynamic) dynamic_.emplace(p.dynamic_base(), p.initial_tool_position_m);
    else kinematic_.emplace(p.hover_position_m, p.base_disturbance);
  }

  /// The state at step k's time t_s (the dynamic base's current state: it is at step k).
  core::RigidBodyState state_at(double t_s) const { return dynamic_ ? dynamic_->state() : kinematic_->state_at(t_s); }

  /// k -> k+1, as the planar BaseUavLogic::advance: the dynamic base's hover law at t_s from its state and the
  /// catenary to the tool at step k, then its plant over the period under cable k's force and the disturbance
  /// at t_s. Fills the record's base control fields. The kinematic base has nothing to integrate.
  void advance(double t_s, const core::Vec3& force_on_base_n, const core::Vec3& tool_k_m, core::StepRecord3& r) {
    if (!dynamic_) return;
    r.base_saturation = dynamic_->advance(t_s, force_on_base_n, tool_k_m);
    r.base_control = dynamic_->last_control();
  }

 private:
  std::optional<core::KinematicBase3d> kinematic_;
  std::optional<core::DynamicBase3d> dynamic_;
};

}  // namespace

RunResult run_in_process3d(const core::Scenario& scenario, core::ControllerKind kind, const StepSink3& sink) {
  if (scenario.dimension != 3) throw std::invalid_argument("run_in_process3d: scenario.dimension = " +
                                                           std::to_string(scenario.dimension) + ": must be 3");
  const core::SpaceRunParams p = core::space_run_params(scenario);
  Base3d base(p);
  core::LumpedMassCable3 cable(p.cable_model());
  const core::Vec3 base0 = base.state_at(0.0).p_m;
  if (cable.init_static(base0, p.initial_tool_position_m) != core::CableStatus::kOk)
    throw std::invalid_argument("scenario.tool.initial_position_m: the cable has no static equilibrium to the base");
  Tool3d tool(p, kind, base0);

  RunResult result;
  const long long n = scenario.steps();
  const core::SimClock clock = scenario.clock();
  core::StepRecord3 rec;
  for (long long k = 0; k < n; ++k) {
    rec.step = k;
    rec.t_s = clock.t_of(k);
    rec.base = base.state_at(rec.t_s);
    const core::RigidBodyState& tool_k = tool.state();
    const core::CableOutput3 f = cable.step(core::CableEnds3{rec.base.p_m, rec.base.v_mps, tool_k.p_m, tool_k.v_mps},
                                            clock.dt_s);
    rec.force_on_tool_n = f.force_on_tool_n;
    rec.force_on_base_n = f.force_on_base_n;
    rec.cable_status = f.status;
    rec.nodes_m = cable.nodes_m();
    const core::Vec3 tool_k_m = tool_k.p_m;  // tool_k is the tool's state: advance() moves it to k+1
    tool.advance(rec.t_s, rec.base.p_m, f.force_on_tool_n, rec);
    base.advance(rec.t_s, f.force_on_base_n, tool_k_m, rec);
    if (sink) sink(rec);
    ++result.steps;
    if (f.status != core::CableStatus::kOk) {
      result.ok = false;
      result.error = std::string("cable: ") + core::to_string(f.status) + " at step " + std::to_string(k);
      break;
    }
    if (!tool.state().p_m.allFinite() || !rec.base.p_m.allFinite()) {
      result.ok = false;
      result.error = "non-finite vehicle state at step " + std::to_string(k);
      break;
    }
  }
  return result;
}

}  // namespace tandem::sim
