// The live channels of a dimension: 3 run: the JSON of a step's tandem.*3 messages (space_channels(); the one
// encoding of a step, encode_parts<D>, is in live_channels.cpp, the scene and frames in live_scene.cpp), and the
// desired path.
#include "live_json.hpp"
#include "live_scene.hpp"

namespace tandem::io::live {

namespace {

/// The attitude as tool.csv writes it: {w, x, y, z} of the sample's quaternion.
void attitude(detail::Json& j, const Eigen::Quaterniond& q) {
  j.key("attitude").begin().field("w", q.w()).field("x", q.x()).field("y", q.y()).field("z", q.z()).end();
}

/// step, t_s and the state of a body: the members ToolState3 and BaseState3 share, in their order.
void body_state(detail::Json& j, const detail::Parts<core::Spatial>& r, const core::VehicleSample3& b) {
  j.field("step", r.step).field("t_s", r.t_s).field("p_m", b.p_m).field("v_mps", b.v_mps);
  attitude(j, b.q_wb);
  j.field("omega_radps", b.omega_radps);
}

}  // namespace

namespace detail {

// The 3-D tandem.* messages: the step's step and time (the record's, the tool's).

std::string tool_state_json(const Parts<core::Spatial>& r) {
  std::string out;
  Json j(out);
  j.begin();
  body_state(j, r, *r.tool);
  j.field("p_desired_m", r.telemetry->p_desired_m).field("yaw_reference_rad", r.telemetry->yaw_reference_rad).end();
  return out;
}

std::string tool_telemetry_json(const Parts<core::Spatial>& r) {
  const core::ToolTelemetry3& tl = *r.telemetry;
  const core::Actuation3& u = tl.actuation;
  const core::Vec3 e = tl.p_desired_m - r.tool->p_m;  // as tool.csv computes it: the same doubles
  std::string out;
  Json j(out);
  j.begin().field("step", r.step).field("t_s", r.t_s).field("error_m", e).field("error_norm_m", e.norm());
  j.field("thrust_n", u.thrust_n).field("torque_nm", u.torque_nm);
  j.field("sigma_true_mps2", tl.sigma_true_mps2).field("sigma_hat_mps2", tl.sigma_hat_mps2);
  j.field("velocity_error_hat_mps", tl.velocity_error_hat_mps).field("catenary_tension_n", tl.catenary_tension_n);
  j.field("catenary_status", core::to_string(tl.catenary_status)).field("thrust_saturated", u.saturation.thrust);
  j.field("torque_saturated", u.saturation.torque).field("tilt_clamped", u.tilt_clamped).end();
  return out;
}

std::string base_state_json(const Parts<core::Spatial>& r) {
  std::string out;
  Json j(out);
  j.begin();
  body_state(j, r, *r.base);
  j.end();
  return out;
}

std::string cable_state_json(const Parts<core::Spatial>& r) {
  const core::CableSample3& c = *r.cable;
  return cable_json(r.step, r.t_s, c.force_on_base_n, c.force_on_tool_n, core::to_string(c.status), c.nodes_m);
}

}  // namespace detail

Path3 planned_path3(const core::Scenario& scenario) {
  Path3 p{scenario.space.tool_initial_position_m};
  for (const core::YawWaypoint3& w : scenario.space.waypoints) p.push_back(w.waypoint.p_m);
  return p;
}

}  // namespace tandem::io::live
