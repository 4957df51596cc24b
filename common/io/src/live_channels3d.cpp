// The live channels of a dimension: 3 run: the JSON of a step's tandem.*3 messages (space_channels()), its scene
// and frames (live_scene.cpp), and the desired path.
#include "live_json.hpp"
#include "live_scene.hpp"
#include "tandem/core/attitude.hpp"

namespace tandem::io::live {

namespace {

/// The attitude as tool.csv writes it: {w, x, y, z} of core::quaternion_of(r_wb).
void attitude(detail::Json& j, const core::Mat3& r_wb) {
  const Eigen::Quaterniond q = core::quaternion_of(r_wb);
  j.key("attitude").begin().field("w", q.w()).field("x", q.x()).field("y", q.y()).field("z", q.z()).end();
}

/// step, t_s and the state of a body: the members ToolState3 and BaseState3 share, in their order.
void body_state(detail::Json& j, const core::StepRecord3& r, const core::RigidBodyState& b) {
  j.field("step", r.step).field("t_s", r.t_s).field("p_m", b.p_m).field("v_mps", b.v_mps);
  attitude(j, b.r_wb);
  j.field("omega_radps", b.omega_radps);
}

std::string tool_state_json(const core::StepRecord3& r) {
  std::string out;
  detail::Json j(out);
  j.begin();
  body_state(j, r, r.tool);
  j.field("p_desired_m", r.p_desired_m).field("yaw_reference_rad", r.yaw_reference_rad).end();
  return out;
}

std::string tool_telemetry_json(const core::StepRecord3& r) {
  const core::Vec3 e = r.p_desired_m - r.tool.p_m;  // as tool.csv computes it: the same doubles
  const core::ControlOutput3& u = r.control;
  std::string out;
  detail::Json j(out);
  j.begin().field("step", r.step).field("t_s", r.t_s).field("error_m", e).field("error_norm_m", e.norm());
  j.field("thrust_n", u.thrust_n).field("torque_nm", u.torque_nm);
  j.field("sigma_true_mps2", r.sigma_true_mps2).field("sigma_hat_mps2", u.sigma_hat_mps2);
  j.field("velocity_error_hat_mps", u.velocity_error_hat_mps).field("catenary_tension_n", r.catenary_tension_n);
  j.field("catenary_status", core::to_string(r.catenary_status)).field("thrust_saturated", r.saturation.thrust);
  j.field("torque_saturated", r.saturation.torque).field("tilt_clamped", u.tilt_clamped).end();
  return out;
}

std::string base_state_json(const core::StepRecord3& r) {
  std::string out;
  detail::Json j(out);
  j.begin();
  body_state(j, r, r.base);
  j.end();
  return out;
}

}  // namespace

Path3 planned_path3(const core::Scenario& scenario) {
  Path3 p{scenario.space.tool_initial_position_m};
  for (const core::YawWaypoint3& w : scenario.space.waypoints) p.push_back(w.waypoint.p_m);
  return p;
}

void encode_step(const core::StepRecord3& r, std::vector<Message>& out, const Path3* desired_path) {
  const std::uint64_t t_ns = t_ns_of(r.t_s);
  out.push_back({kToolState, t_ns, tool_state_json(r)});
  out.push_back({kToolTelemetry, t_ns, tool_telemetry_json(r)});
  out.push_back({kBaseState, t_ns, base_state_json(r)});
  out.push_back({kCable, t_ns,
                  detail::cable_json(r.step, r.t_s, r.force_on_base_n, r.force_on_tool_n,
                                     core::to_string(r.cable_status), r.nodes_m)});
  out.push_back({kScene, t_ns, detail::scene_json(r, desired_path, t_ns)});
  out.push_back({kBaseFrame, t_ns, detail::frame_json(r.base, "base", t_ns)});
  out.push_back({kToolFrame, t_ns, detail::frame_json(r.tool, "tool", t_ns)});
}

}  // namespace tandem::io::live
