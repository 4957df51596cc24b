#include "tandem/io/csv_rows.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>

#include "tandem/core/attitude.hpp"

namespace tandem::io::csv {

namespace {

void put(std::string& b, double v) {
  char tmp[32];
  const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);  // shortest round-trip form
  b.append(tmp, r.ptr);
  b.push_back(',');
}
void put(std::string& b, std::int64_t v) {
  char tmp[24];
  const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
  b.append(tmp, r.ptr);
  b.push_back(',');
}
void put(std::string& b, const core::Vec2& v) {
  put(b, v.x());
  put(b, v.y());
}
/// A missing value: nothing between the commas.
void put_empty(std::string& b, int fields) { b.append(static_cast<std::size_t>(fields), ','); }
void put(std::string& b, const core::Vec2* v) {
  if (v) put(b, *v);
  else put_empty(b, 2);
}
void put(std::string& b, const core::Vec3& v) {
  put(b, v.x());
  put(b, v.y());
  put(b, v.z());
}
void put(std::string& b, const core::Vec3* v) {
  if (v) put(b, *v);
  else put_empty(b, 3);
}
void put(std::string& b, const char* s) {
  b += s;
  b.push_back(',');
}
void end_row(std::string& b) { b.back() = '\n'; }
/// Starts row b with these fields, in order, each followed by a comma.
template <class... Fields>
void begin_row(std::string& b, const Fields&... fields) {
  b.clear();
  (put(b, fields), ...);
}

// The cable's columns for these axes ("xy" planar, "xyz" 3-D): end forces, status, then every node.
std::string cable_header_of(int segments, const std::string& axes) {
  std::string h = "step,t_s";
  for (const char* end : {"_on_base_n", "_on_tool_n"})
    for (const char a : axes) h.append(",f").append(1, a).append(end);
  h.append(",status");
  for (int i = 0; i <= segments; ++i)
    for (const char a : axes) h.append(",node").append(std::to_string(i)).append("_").append(1, a).append("_m");
  return h;
}
// The base's columns for these axes: position, velocity, the planar attitude (`attitude`, with its comma), the
// cable's force on it.
std::string base_header_of(const std::string& axes, const char* attitude) {
  std::string h = "step,t_s,";
  for (const char a : axes) h.append(1, a).append("_m,");
  for (const char a : axes) h.append("v").append(1, a).append("_mps,");
  h.append(attitude);
  for (const char a : axes) h.append("cable_f").append(1, a).append("_on_base_n,");
  h.pop_back();
  return h;
}
// N+1 nodes (NaN for any the sample lacks).
template <class V>
void put_nodes(std::string& b, const std::vector<V>& nodes, int segments) {
  for (int i = 0; i <= segments; ++i) {
    const auto idx = static_cast<std::size_t>(i);
    put(b, idx < nodes.size() ? nodes[idx] : V::Constant(NAN));
  }
}

std::int64_t flag(bool v) { return static_cast<std::int64_t>(v); }

// The dynamic 3-D base's columns between its velocity and the cable's force: the planar dynamic base's attitude
// and rate in 3-D, and what its hover law commanded, with the bounds that acted.
constexpr const char* kDynamicBase3Columns =
    "qw,qx,qy,qz,omega_x_radps,omega_y_radps,omega_z_radps,thrust_n,torque_x_nm,torque_y_nm,torque_z_nm,"
    "thrust_saturated,torque_saturated,tilt_clamped,";

}  // namespace

std::string tool_header() {
  return "step,t_s,xd_m,yd_m,x_m,y_m,ex_m,ey_m,error_m,beta_rad,beta_c_rad,thrust_n,torque_nm,"
         "sigma_x_true_mps2,sigma_y_true_mps2,sigma_x_hat_mps2,sigma_y_hat_mps2,sigma_beta_hat_radps2,"
         "catenary_tx_n,catenary_ty_n,cable_fx_on_tool_n,cable_fy_on_tool_n,base_x_m,base_y_m,"
         "catenary_status";
}
std::string base_header() { return base_header_of("xy", "beta_rad,omega_radps,"); }
std::string cable_header(int segments) { return cable_header_of(segments, "xy"); }

void tool_row(std::string& b, const core::VehicleSample& t, const core::ToolTelemetry& tl,
              const core::Vec2* force_on_tool_n) {
  const core::Vec2 e = tl.p_desired_m - t.p_m;
  begin_row(b, t.step, t.t_s, tl.p_desired_m, t.p_m, e, e.norm(), t.beta_rad, tl.beta_c_rad, tl.thrust_n, tl.torque_nm,
            tl.sigma_true_mps2, tl.sigma_hat_mps2, tl.sigma_beta_hat_radps2, tl.catenary_tension_n, force_on_tool_n,
            tl.base_position_used_m, core::to_string(tl.catenary_status));
  end_row(b);
}

void base_row(std::string& b, const core::VehicleSample& base, const core::Vec2* force_on_base_n) {
  begin_row(b, base.step, base.t_s, base.p_m, base.v_mps, base.beta_rad, base.omega_radps, force_on_base_n);
  end_row(b);
}

void cable_row(std::string& b, const core::CableSample& c, int segments) {
  begin_row(b, c.step, c.t_s, c.force_on_base_n, c.force_on_tool_n, core::to_string(c.status));
  put_nodes(b, c.nodes_m, segments);
  end_row(b);
}

// ---- dimension: 3 ----

std::string tool_header3() {
  return "step,t_s,xd_m,yd_m,zd_m,x_m,y_m,z_m,ex_m,ey_m,ez_m,error_m,qw,qx,qy,qz,roll_rad,pitch_rad,yaw_rad,"
         "yaw_ref_rad,thrust_n,torque_x_nm,torque_y_nm,torque_z_nm,"
         "sigma_x_true_mps2,sigma_y_true_mps2,sigma_z_true_mps2,sigma_x_hat_mps2,sigma_y_hat_mps2,sigma_z_hat_mps2,"
         "catenary_tx_n,catenary_ty_n,catenary_tz_n,cable_fx_on_tool_n,cable_fy_on_tool_n,cable_fz_on_tool_n,"
         "base_x_m,base_y_m,base_z_m,thrust_saturated,torque_saturated,tilt_clamped,catenary_status";
}
std::string base_header3(bool dynamic) { return base_header_of("xyz", dynamic ? kDynamicBase3Columns : ""); }
std::string cable_header3(int segments) { return cable_header_of(segments, "xyz"); }

void tool_row3(std::string& b, const core::StepRecord3& r) { tool_row3(b, r, &r.cable.force_on_tool_n, &r.base.p_m); }

void tool_row3(std::string& b, const core::StepRecord3& r, const core::Vec3* force_on_tool_n, const core::Vec3* base_p_m) {
  const core::VehicleSample3& x = r.tool;
  const core::ToolTelemetry3& tl = r.telemetry;
  const core::Actuation3& u = tl.actuation;
  const core::Vec3 e = tl.p_desired_m - x.p_m;
  const Eigen::Quaterniond& q = x.q_wb;
  // Z-Y-X (yaw, pitch, roll) angles of R_WB, from the quaternion the tool's sample carries.
  const core::Mat3 R = q.toRotationMatrix();
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  begin_row(b, r.step, r.t_s, tl.p_desired_m, x.p_m, e, e.norm(), q.w(), q.x(), q.y(), q.z(), roll, pitch, yaw,
            tl.yaw_reference_rad, u.thrust_n, u.torque_nm, tl.sigma_true_mps2, tl.sigma_hat_mps2,
            tl.catenary_tension_n, force_on_tool_n, base_p_m, flag(u.saturation.thrust),
            flag(u.saturation.torque), flag(u.tilt_clamped), core::to_string(tl.catenary_status));
  end_row(b);
}

void base_row3(std::string& b, const core::StepRecord3& r, bool dynamic) {
  base_row3(b, r, dynamic, &r.cable.force_on_base_n);
}

void base_row3(std::string& b, const core::StepRecord3& r, bool dynamic, const core::Vec3* force_on_base_n) {
  const core::VehicleSample3& x = r.base;
  if (dynamic) {
    const Eigen::Quaterniond& q = x.q_wb;
    const core::Actuation3& u = r.base_telemetry.actuation;
    begin_row(b, r.step, r.t_s, x.p_m, x.v_mps, q.w(), q.x(), q.y(), q.z(), x.omega_radps, u.thrust_n, u.torque_nm,
              flag(u.saturation.thrust), flag(u.saturation.torque), flag(u.tilt_clamped), force_on_base_n);
  } else {
    begin_row(b, r.step, r.t_s, x.p_m, x.v_mps, force_on_base_n);
  }
  end_row(b);
}

void cable_row3(std::string& b, const core::StepRecord3& r, int segments) {
  const core::CableSample3& c = r.cable;
  begin_row(b, r.step, r.t_s, c.force_on_base_n, c.force_on_tool_n, core::to_string(c.status));
  put_nodes(b, c.nodes_m, segments);
  end_row(b);
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t from = 0;
  for (;;) {
    const std::size_t comma = line.find(',', from);
    out.push_back(line.substr(from, comma == std::string_view::npos ? std::string_view::npos : comma - from));
    if (comma == std::string_view::npos) return out;
    from = comma + 1;
  }
}

std::size_t column_of(const std::string& header, std::string_view name) {
  const auto names = split(header);
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return i;
  throw std::logic_error("recorder header has no column " + std::string(name));
}

}  // namespace tandem::io::csv
