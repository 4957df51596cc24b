#include "tandem/dds/convert.hpp"
#include "tandem/dds/plan_wire.hpp"

#include <algorithm>

namespace tandem::dds {

namespace {

msg::Vec2 v(const core::Vec2& a) {
  msg::Vec2 m;
  m.x(a.x());
  m.y(a.y());
  return m;
}
core::Vec2 v(const msg::Vec2& m) { return core::Vec2(m.x(), m.y()); }

msg::Vec3 v(const core::Vec3& a) {
  msg::Vec3 m;
  m.x(a.x());
  m.y(a.y());
  m.z(a.z());
  return m;
}
core::Vec3 v(const msg::Vec3& m) { return core::Vec3(m.x(), m.y(), m.z()); }

msg::Quaternion q(const Eigen::Quaterniond& a) {
  msg::Quaternion m;
  m.w(a.w());
  m.x(a.x());
  m.y(a.y());
  m.z(a.z());
  return m;
}
// Eigen's (w, x, y, z) constructor copies the four doubles as given (no normalisation).
Eigen::Quaterniond q(const msg::Quaternion& m) { return Eigen::Quaterniond(m.w(), m.x(), m.y(), m.z()); }

msg::Actuation3 actuation(const core::Actuation3& a) {
  msg::Actuation3 m;
  m.thrust_n(a.thrust_n);
  m.torque_nm(v(a.torque_nm));
  m.tilt_clamped(a.tilt_clamped);
  m.thrust_saturated(a.saturation.thrust);
  m.torque_saturated(a.saturation.torque);
  return m;
}
core::Actuation3 actuation(const msg::Actuation3& m) {
  core::Actuation3 a;
  a.thrust_n = m.thrust_n();
  a.torque_nm = v(m.torque_nm());
  a.tilt_clamped = m.tilt_clamped();
  a.saturation.thrust = m.thrust_saturated();
  a.saturation.torque = m.torque_saturated();
  return a;
}

core::VehicleId vehicle_id(std::uint8_t id) { return id == 0 ? core::VehicleId::kBase : core::VehicleId::kTool; }

// An unknown code (a newer peer's) reads as the worst known one: the sample is not usable.
core::CableStatus cable_status(msg::CableStatusCode c) {
  const auto code = static_cast<std::uint32_t>(c);
  return code <= static_cast<std::uint32_t>(core::CableStatus::kNonFinite) ? static_cast<core::CableStatus>(code)
                                                                            : core::CableStatus::kInvalidInput;
}
core::CatenaryStatus catenary_status(msg::CatenaryStatusCode c) {
  const auto code = static_cast<std::uint32_t>(c);
  return code <= static_cast<std::uint32_t>(core::CatenaryStatus::kInvalidInput) ? static_cast<core::CatenaryStatus>(code)
                                                                                  : core::CatenaryStatus::kInvalidInput;
}

// Each message has one form for both dimensions, as the sample has (VehicleState and VehicleState3, ...): one
// template copies the fields both share and `if constexpr` the fields of one dimension only. The order in which
// the fields are set does not reach the wire (the IDL's order does): the bytes are those of the two copies before.

// The attitude differs: beta and a scalar rate in the plane, the quaternion and a vector rate in 3-D.
template <class Sample, class Msg>
void vehicle_to_msg(const Sample& in, Msg& out) {
  out.vehicle_id(static_cast<std::uint8_t>(in.vehicle));
  out.step(in.step);
  out.t_s(in.t_s);
  out.p_m(v(in.p_m));
  out.v_mps(v(in.v_mps));
  if constexpr (requires { in.q_wb; }) {
    out.q_wb(q(in.q_wb));
    out.omega_radps(v(in.omega_radps));
  } else {
    out.beta_rad(in.beta_rad);
    out.omega_radps(in.omega_radps);
  }
}

template <class Sample, class Msg>
Sample vehicle_from_msg(const Msg& in) {
  Sample s;
  s.vehicle = vehicle_id(in.vehicle_id());
  s.step = in.step();
  s.t_s = in.t_s();
  s.p_m = v(in.p_m());
  s.v_mps = v(in.v_mps());
  if constexpr (requires { s.q_wb; }) {
    s.q_wb = q(in.q_wb());
    s.omega_radps = v(in.omega_radps());
  } else {
    s.beta_rad = in.beta_rad();
    s.omega_radps = in.omega_radps();
  }
  return s;
}

// CableState and CableState3 (CableSample, CableSample3) differ in their vectors only.
template <class Sample, class Msg>
void cable_to_msg(const Sample& in, Msg& out) {
  out.step(in.step);
  out.t_s(in.t_s);
  out.force_on_base_n(v(in.force_on_base_n));
  out.force_on_tool_n(v(in.force_on_tool_n));
  out.status(static_cast<msg::CableStatusCode>(in.status));
  auto& nodes = out.nodes_m();
  const std::size_t n = std::min(in.nodes_m.size(), kMaxCableNodes);
  nodes.resize(n);
  for (std::size_t i = 0; i < n; ++i) nodes[i] = v(in.nodes_m[i]);
}

template <class Msg, class Sample>
void cable_from_msg(const Msg& in, Sample& out) {
  out.step = in.step();
  out.t_s = in.t_s();
  out.force_on_base_n = v(in.force_on_base_n());
  out.force_on_tool_n = v(in.force_on_tool_n());
  out.status = cable_status(in.status());
  out.nodes_m.resize(in.nodes_m().size());
  for (std::size_t i = 0; i < in.nodes_m().size(); ++i) out.nodes_m[i] = v(in.nodes_m()[i]);
}

// Both tools send the desired point, the estimate and the catenary; the paper's law adds its commanded attitude,
// thrust and torque, the attitude estimate and the base sample it used; the geometric law its yaw reference and
// actuation.
template <class Telemetry, class Msg>
void telemetry_to_msg(const Telemetry& in, Msg& out) {
  out.step(in.step);
  out.t_s(in.t_s);
  out.p_desired_m(v(in.p_desired_m));
  out.sigma_true_mps2(v(in.sigma_true_mps2));
  out.sigma_hat_mps2(v(in.sigma_hat_mps2));
  out.velocity_error_hat_mps(v(in.velocity_error_hat_mps));
  out.catenary_tension_n(v(in.catenary_tension_n));
  out.catenary_status(static_cast<msg::CatenaryStatusCode>(in.catenary_status));
  out.cable_estimated(in.cable_estimated);
  if constexpr (requires { in.actuation; }) {
    out.yaw_reference_rad(in.yaw_reference_rad);
    out.actuation(actuation(in.actuation));
  } else {
    out.beta_c_rad(in.beta_c_rad);
    out.thrust_n(in.thrust_n);
    out.torque_nm(in.torque_nm);
    out.sigma_beta_hat_radps2(in.sigma_beta_hat_radps2);
    out.base_position_used_m(v(in.base_position_used_m));
    out.base_sample_step(in.base_sample_step);
  }
}

template <class Telemetry, class Msg>
Telemetry telemetry_from_msg(const Msg& in) {
  Telemetry t;
  t.step = in.step();
  t.t_s = in.t_s();
  t.p_desired_m = v(in.p_desired_m());
  t.sigma_true_mps2 = v(in.sigma_true_mps2());
  t.sigma_hat_mps2 = v(in.sigma_hat_mps2());
  t.velocity_error_hat_mps = v(in.velocity_error_hat_mps());
  t.catenary_tension_n = v(in.catenary_tension_n());
  t.catenary_status = catenary_status(in.catenary_status());
  t.cable_estimated = in.cable_estimated();
  if constexpr (requires { t.actuation; }) {
    t.yaw_reference_rad = in.yaw_reference_rad();
    t.actuation = actuation(in.actuation());
  } else {
    t.beta_c_rad = in.beta_c_rad();
    t.thrust_n = in.thrust_n();
    t.torque_nm = in.torque_nm();
    t.sigma_beta_hat_radps2 = in.sigma_beta_hat_radps2();
    t.base_position_used_m = v(in.base_position_used_m());
    t.base_sample_step = in.base_sample_step();
  }
  return t;
}

// A command's waypoint: a point and a duration; in 3-D an optional yaw (has_yaw false, yaw_rad 0 without one).
msg::Waypoint waypoint_msg(const core::Waypoint& w) {
  msg::Waypoint m;
  m.p_m(v(w.p_m));
  m.duration_s(w.duration_s);
  return m;
}
msg::Waypoint3 waypoint_msg(const core::CommandWaypoint3& c) {
  msg::Waypoint3 m;
  m.p_m(v(c.waypoint.p_m));
  m.duration_s(c.waypoint.duration_s);
  m.has_yaw(c.yaw_rad.has_value());
  m.yaw_rad(c.yaw_rad.value_or(0.0));
  return m;
}
core::Waypoint waypoint_of(const msg::Waypoint& m) { return core::Waypoint{v(m.p_m()), m.duration_s()}; }
core::CommandWaypoint3 waypoint_of(const msg::Waypoint3& m) {
  core::CommandWaypoint3 w{core::Waypoint3{v(m.p_m()), m.duration_s()}, std::nullopt};
  if (m.has_yaw()) w.yaw_rad = m.yaw_rad();
  return w;
}

template <class Command, class Msg>
void command_to_msg(const Command& in, Msg& out) {
  out.command_id(in.command_id);
  out.hold(in.hold);
  auto& w = out.waypoints();
  w.clear();
  for (std::size_t i = 0; i < in.waypoints.size() && i < kMaxWaypoints; ++i) w.push_back(waypoint_msg(in.waypoints[i]));
}

template <class Command, class Msg>
Command command_from_msg(const Msg& in) {
  Command c;
  c.command_id = in.command_id();
  c.hold = in.hold();
  for (const auto& m : in.waypoints()) c.waypoints.push_back(waypoint_of(m));
  return c;
}

}  // namespace

void to_msg(const core::VehicleSample& in, msg::VehicleState& out) { vehicle_to_msg(in, out); }
void to_msg(const core::VehicleSample3& in, msg::VehicleState3& out) { vehicle_to_msg(in, out); }
core::VehicleSample from_msg(const msg::VehicleState& in) { return vehicle_from_msg<core::VehicleSample>(in); }
core::VehicleSample3 from_msg(const msg::VehicleState3& in) { return vehicle_from_msg<core::VehicleSample3>(in); }

void to_msg(const core::CableSample& in, msg::CableState& out) { cable_to_msg(in, out); }
void to_msg(const core::CableSample3& in, msg::CableState3& out) { cable_to_msg(in, out); }
void from_msg(const msg::CableState& in, core::CableSample& out) { cable_from_msg(in, out); }
void from_msg(const msg::CableState3& in, core::CableSample3& out) { cable_from_msg(in, out); }

void to_msg(const core::ToolTelemetry& in, msg::ToolTelemetry& out) { telemetry_to_msg(in, out); }
void to_msg(const core::ToolTelemetry3& in, msg::ToolTelemetry3& out) { telemetry_to_msg(in, out); }
core::ToolTelemetry from_msg(const msg::ToolTelemetry& in) { return telemetry_from_msg<core::ToolTelemetry>(in); }
core::ToolTelemetry3 from_msg(const msg::ToolTelemetry3& in) { return telemetry_from_msg<core::ToolTelemetry3>(in); }

void to_msg(const core::TrajectoryCommand& in, msg::TrajectoryCommand& out) { command_to_msg(in, out); }
void to_msg(const core::TrajectoryCommand3& in, msg::TrajectoryCommand3& out) { command_to_msg(in, out); }
core::TrajectoryCommand from_msg(const msg::TrajectoryCommand& in) {
  return command_from_msg<core::TrajectoryCommand>(in);
}
core::TrajectoryCommand3 from_msg(const msg::TrajectoryCommand3& in) {
  return command_from_msg<core::TrajectoryCommand3>(in);
}

// The base's telemetry (3-D only) and the disturbance command (one form for both dimensions).

void to_msg(const core::BaseTelemetry3& in, msg::BaseTelemetry3& out) {
  out.step(in.step);
  out.t_s(in.t_s);
  out.actuation(actuation(in.actuation));
}

core::BaseTelemetry3 from_msg(const msg::BaseTelemetry3& in) {
  core::BaseTelemetry3 t;
  t.step = in.step();
  t.t_s = in.t_s();
  t.actuation = actuation(in.actuation());
  return t;
}

void to_msg(const core::DisturbanceCommand& in, msg::DisturbanceCommand& out) {
  out.command_id(in.command_id);
  out.target_vehicle_id(0);
  out.axis(static_cast<std::uint8_t>(in.axis));
  out.kind(static_cast<msg::DisturbanceKindCode>(in.disturbance.kind));
  out.amplitude(in.disturbance.amplitude);
  out.angular_frequency_radps(in.disturbance.angular_frequency_radps);
  out.phase_rad(in.disturbance.phase_rad);
  out.start_s(in.disturbance.start_s);
}

bool from_msg(const msg::DisturbanceCommand& in, core::DisturbanceCommand& c, std::string* why) {
  c.command_id = in.command_id();
  c.axis = in.axis();
  const auto code = static_cast<std::uint32_t>(in.kind());
  if (code > static_cast<std::uint32_t>(core::DisturbanceKind::kStep)) {
    *why = "kind = " + std::to_string(code) + ": unknown disturbance kind";
    return false;
  }
  if (in.target_vehicle_id() != 0) {
    *why = "target_vehicle_id = " + std::to_string(in.target_vehicle_id()) + ": this base UAV is 0";
    return false;
  }
  if (in.axis() > 2) {  // which axes the run has is the base's check (core::check_command: x, y; z in 3-D)
    *why = "axis = " + std::to_string(in.axis()) + ": must be 0 (x), 1 (y) or 2 (z)";
    return false;
  }
  c.disturbance.kind = static_cast<core::DisturbanceKind>(code);
  c.disturbance.amplitude = in.amplitude();
  c.disturbance.angular_frequency_radps = in.angular_frequency_radps();
  c.disturbance.phase_rad = in.phase_rad();
  c.disturbance.start_s = in.start_s();
  return true;
}

// ---- the tool's plan (plan_wire.hpp): one form for both dimensions, the 3-D message adds the yaw ----

namespace {

template <class SegMsg, class Plan, class Msg>
void plan_to_msg(const Plan& in, Msg& out) {
  out.step(in.step);
  out.t_s(in.t_s);
  out.command_id(in.command_id);
  out.start_m(v(in.start_m));
  if constexpr (requires { out.start_yaw_rad(0.0); }) out.start_yaw_rad(in.start_yaw_rad);
  auto& segs = out.segments();
  segs.clear();
  for (std::size_t i = 0; i < in.segments.size() && i < core::wire::kMaxPlanSegments; ++i) {
    SegMsg m;
    m.to_m(v(in.segments[i].to_m));
    m.t0_s(in.segments[i].t0_s);
    m.duration_s(in.segments[i].duration_s);
    if constexpr (requires { m.yaw_rad(0.0); }) m.yaw_rad(in.segments[i].yaw_rad);
    segs.push_back(m);
  }
}

template <class Plan, class Msg>
Plan plan_from_msg(const Msg& in) {
  Plan p;
  p.step = in.step();
  p.t_s = in.t_s();
  p.command_id = in.command_id();
  p.start_m = v(in.start_m());
  if constexpr (requires { in.start_yaw_rad(); }) p.start_yaw_rad = in.start_yaw_rad();
  for (const auto& m : in.segments()) {
    typename Plan::Segment s{v(m.to_m()), m.t0_s(), m.duration_s(), 0.0};
    if constexpr (requires { m.yaw_rad(); }) s.yaw_rad = m.yaw_rad();
    p.segments.push_back(s);
  }
  return p;
}

}  // namespace

void to_msg(const core::ToolPlan& in, msg::ToolPlan& out) { plan_to_msg<msg::PlanSegment>(in, out); }
core::ToolPlan from_msg(const msg::ToolPlan& in) { return plan_from_msg<core::ToolPlan>(in); }
void to_msg(const core::ToolPlan3& in, msg::ToolPlan3& out) { plan_to_msg<msg::PlanSegment3>(in, out); }
core::ToolPlan3 from_msg(const msg::ToolPlan3& in) { return plan_from_msg<core::ToolPlan3>(in); }

}  // namespace tandem::dds
