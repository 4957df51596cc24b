#include "tandem/io/csv_rows.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>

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

}  // namespace

std::string tool_header() {
  return "step,t_s,xd_m,yd_m,x_m,y_m,ex_m,ey_m,error_m,beta_rad,beta_c_rad,thrust_n,torque_nm,"
         "sigma_x_true_mps2,sigma_y_true_mps2,sigma_x_hat_mps2,sigma_y_hat_mps2,sigma_beta_hat_radps2,"
         "catenary_tx_n,catenary_ty_n,cable_fx_on_tool_n,cable_fy_on_tool_n,base_x_m,base_y_m,"
         "catenary_status";
}
std::string base_header() {
  return "step,t_s,x_m,y_m,vx_mps,vy_mps,beta_rad,omega_radps,cable_fx_on_base_n,cable_fy_on_base_n";
}
std::string cable_header(int segments) {
  std::string h = "step,t_s,fx_on_base_n,fy_on_base_n,fx_on_tool_n,fy_on_tool_n,status";
  for (int i = 0; i <= segments; ++i) {
    const std::string idx = std::to_string(i);
    h.append(",node").append(idx).append("_x_m,node").append(idx).append("_y_m");
  }
  return h;
}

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
  for (int i = 0; i <= segments; ++i) {
    const auto idx = static_cast<std::size_t>(i);
    put(b, idx < c.nodes_m.size() ? c.nodes_m[idx] : core::Vec2(NAN, NAN));
  }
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
