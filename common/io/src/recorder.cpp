#include "tandem/io/recorder.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <sys/wait.h>

#include "tandem/io/scenario_yaml.hpp"

namespace tandem::io {

namespace {

constexpr std::int64_t kFlushEvery = 1000;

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
void end_row(std::string& b) { b.back() = '\n'; }

std::ofstream open_csv(const std::filesystem::path& p, const std::string& header) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  if (!f) throw std::runtime_error("cannot create '" + p.string() + "'");
  f << header << '\n';
  return f;
}

}  // namespace

void MetricsAccumulator::add(const core::StepRecord& r) {
  const double e = (r.telemetry.p_desired_m - r.tool.p_m).norm();
  if (!std::isfinite(e) || !r.telemetry.sigma_hat_mps2.allFinite() || !std::isfinite(r.telemetry.thrust_n) ||
      !r.cable.force_on_tool_n.allFinite() || !r.base.p_m.allFinite()) {
    ++non_finite_;
    return;
  }
  sum_sq_ += e * e;
  ++n_;
  if (e > max_) max_ = e;
  last_ = e;
  // Window [5 s, 10 s], robust to rounding of k * T.
  if (r.tool.t_s >= 5.0 - 1e-9 && r.tool.t_s <= 10.0 + 1e-9) {
    sum_sq_5_10_ += e * e;
    ++n_5_10_;
  }
}

TrackingMetrics MetricsAccumulator::result() const {
  TrackingMetrics m;
  m.steps = n_ + non_finite_;
  m.non_finite_values = non_finite_;
  m.rms_error_m = n_ ? std::sqrt(sum_sq_ / static_cast<double>(n_)) : 0.0;
  m.rms_error_5_10_m = n_5_10_ ? std::sqrt(sum_sq_5_10_ / static_cast<double>(n_5_10_)) : 0.0;
  m.max_error_m = max_;
  m.final_error_m = last_;
  return m;
}

nlohmann::json to_json(const TrackingMetrics& m) {
  return {{"rms_error_m", m.rms_error_m},         {"max_error_m", m.max_error_m},
          {"rms_error_5_10_m", m.rms_error_5_10_m}, {"final_error_m", m.final_error_m},
          {"steps", m.steps},                      {"non_finite_values", m.non_finite_values}};
}

RunRecorder::RunRecorder(const std::filesystem::path& dir, const core::Scenario& scenario)
    : dir_(dir), segments_(scenario.cable.segments) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw std::runtime_error("cannot create run folder '" + dir_.string() + "': " + ec.message());
  tool_ = open_csv(dir_ / "tool.csv",
                   "step,t_s,xd_m,yd_m,x_m,y_m,ex_m,ey_m,error_m,beta_rad,beta_c_rad,thrust_n,torque_nm,"
                   "sigma_x_true_mps2,sigma_y_true_mps2,sigma_x_hat_mps2,sigma_y_hat_mps2,sigma_beta_hat_radps2,"
                   "catenary_tx_n,catenary_ty_n,cable_fx_on_tool_n,cable_fy_on_tool_n,base_x_m,base_y_m,"
                   "catenary_status");
  base_ = open_csv(dir_ / "base.csv", "step,t_s,x_m,y_m,vx_mps,vy_mps,beta_rad,omega_radps,cable_fx_on_base_n,cable_fy_on_base_n");
  std::string h = "step,t_s,fx_on_base_n,fy_on_base_n,fx_on_tool_n,fy_on_tool_n,status";
  for (int i = 0; i <= segments_; ++i) {
    const std::string idx = std::to_string(i);
    h.append(",node").append(idx).append("_x_m,node").append(idx).append("_y_m");
  }
  cable_ = open_csv(dir_ / "cable.csv", h);
  buf_.reserve(1024);
}

RunRecorder::~RunRecorder() { flush(); }

void RunRecorder::record(const core::StepRecord& r) {
  const auto& tl = r.telemetry;
  const auto& t = r.tool;
  buf_.clear();
  put(buf_, t.step);
  put(buf_, t.t_s);
  put(buf_, tl.p_desired_m);
  put(buf_, t.p_m);
  const core::Vec2 e = tl.p_desired_m - t.p_m;
  put(buf_, e);
  put(buf_, e.norm());
  put(buf_, t.beta_rad);
  put(buf_, tl.beta_c_rad);
  put(buf_, tl.thrust_n);
  put(buf_, tl.torque_nm);
  put(buf_, tl.sigma_true_mps2);
  put(buf_, tl.sigma_hat_mps2);
  put(buf_, tl.sigma_beta_hat_radps2);
  put(buf_, tl.catenary_tension_n);
  put(buf_, r.cable.force_on_tool_n);
  put(buf_, tl.base_position_used_m);
  buf_ += core::to_string(tl.catenary_status);
  buf_.push_back(',');
  end_row(buf_);
  tool_ << buf_;

  buf_.clear();
  put(buf_, r.base.step);
  put(buf_, r.base.t_s);
  put(buf_, r.base.p_m);
  put(buf_, r.base.v_mps);
  put(buf_, r.base.beta_rad);
  put(buf_, r.base.omega_radps);
  put(buf_, r.cable.force_on_base_n);
  end_row(buf_);
  base_ << buf_;

  buf_.clear();
  put(buf_, r.cable.step);
  put(buf_, r.cable.t_s);
  put(buf_, r.cable.force_on_base_n);
  put(buf_, r.cable.force_on_tool_n);
  buf_ += core::to_string(r.cable.status);
  buf_.push_back(',');
  for (int i = 0; i <= segments_; ++i) {
    const auto idx = static_cast<std::size_t>(i);
    put(buf_, idx < r.cable.nodes_m.size() ? r.cable.nodes_m[idx] : core::Vec2(NAN, NAN));
  }
  end_row(buf_);
  cable_ << buf_;

  metrics_.add(r);
  if (++since_flush_ >= kFlushEvery) flush();
}

void RunRecorder::flush() {
  tool_.flush();
  base_.flush();
  cable_.flush();
  since_flush_ = 0;
}

void write_summary(const std::filesystem::path& dir, const core::Scenario& scenario,
                   const std::map<std::string, TrackingMetrics>& per_controller, const nlohmann::json& extra) {
  nlohmann::json j;
  j["scenario"] = scenario.name;
  j["scenario_hash"] = scenario_hash(scenario);
  nlohmann::json ctl = nlohmann::json::object();
  for (const auto& [name, m] : per_controller) ctl[name] = to_json(m);
  j["controllers"] = ctl;
  if (per_controller.count("sf") && per_controller.count("ehgo") && per_controller.at("ehgo").rms_error_m > 0.0) {
    j["sf_over_ehgo_rms_ratio"] = per_controller.at("sf").rms_error_m / per_controller.at("ehgo").rms_error_m;
  }
  j["parameters"] = scenario_to_json(scenario);
  for (auto it = extra.begin(); extra.is_object() && it != extra.end(); ++it) j[it.key()] = it.value();
  std::ofstream f(dir / "summary.json", std::ios::trunc);
  if (!f) throw std::runtime_error("cannot write '" + (dir / "summary.json").string() + "'");
  f << j.dump(2) << '\n';
}

bool write_tracking_plot(const std::filesystem::path& png, const std::map<std::string, std::filesystem::path>& runs,
                         std::string* why) {
  if (runs.empty()) {
    if (why) *why = "no runs to plot";
    return false;
  }
  const std::filesystem::path script = png.parent_path() / "tracking.gp";
  {
    std::ofstream g(script, std::ios::trunc);
    if (!g) {
      if (why) *why = "cannot write " + script.string();
      return false;
    }
    auto q = [](const std::filesystem::path& p) {
      std::string s(1, '\'');
      s.append(p.string()).push_back('\'');
      return s;
    };
    const auto& first = runs.begin()->second / "tool.csv";
    g << "set terminal pngcairo size 1400,900 font 'sans,10'\n"
      << "set output " << q(png) << "\n"
      << "set datafile separator ','\nset key autotitle columnhead\nset grid\n"
      << "set multiplot layout 2,2 title 'Tool UAV tracking'\n"
      << "set xlabel 't [s]'\nset ylabel 'x [m]'\nset title '(a) x tracking'\n"
      << "plot " << q(first) << " using 2:3 with lines lw 2 dt 2 lc 'black' title 'desired'";
    for (const auto& [name, dir] : runs)
      g << ", " << q(dir / "tool.csv") << " using 2:5 with lines lw 1.5 title '" << name << "'";
    g << "\nset ylabel 'y [m]'\nset title '(a) y tracking'\n"
      << "plot " << q(first) << " using 2:4 with lines lw 2 dt 2 lc 'black' title 'desired'";
    for (const auto& [name, dir] : runs)
      g << ", " << q(dir / "tool.csv") << " using 2:6 with lines lw 1.5 title '" << name << "'";
    int panel = 0;
    for (const auto& [name, dir] : runs) {
      if (panel++ == 2) break;
      g << "\nset ylabel 'error [m]'\nset title '(" << (panel == 1 ? 'b' : 'c') << ") " << name
        << " tracking error'\n"
        << "plot " << q(dir / "tool.csv") << " using 2:7 with lines title 'e_x', '' using 2:8 with lines title 'e_y'";
    }
    g << "\nunset multiplot\n";
  }
  const std::string cmd = "gnuplot '" + script.string() + "' 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) {
    if (why) *why = "cannot start gnuplot";
    return false;
  }
  std::string out;
  char buf[256];
  while (fgets(buf, sizeof buf, p)) out += buf;
  const int rc = pclose(p);
  if (rc != 0) {
    if (why) *why = "gnuplot failed (is gnuplot installed?): " + out;
    return false;
  }
  return true;
}

}  // namespace tandem::io
