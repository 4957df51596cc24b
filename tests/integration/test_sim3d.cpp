// tandem-sim on dimension: 3 scenarios, end to end through its run folder (the binary, its CSV and its
// summary.json; in process, no DDS):
// - paper3d.yaml --controller both: EHGO within 2 cm RMS, SF/EHGO >= 5, no non-finite value, no saturation;
//   the summary's RMS is the one tool.csv's rows give, and each error column is desired minus actual;
// - a scenario in the x-z plane (goal, base and disturbance with y = 0): every y column of tool.csv, base.csv
//   and cable.csv is exactly 0 (and paper3d's are not, so the check can fail);
// - paper3d turned about z by 0.7 rad in its file (positions, yaw, the disturbance's amplitudes): the tool and
//   the base follow the turned paths of paper3d's run to 1e-7 m.
// The dynamic base (dynamic_base3d.yaml):
// - undisturbed, the tool holding its initial point: the base hovers, in equilibrium from the first step, at
//   the offset its law's closed form gives for the one force it does not cancel (the lumped-mass cable's static
//   pull minus the catenary's), through the runner in process;
// - in the x-z plane every y column of the three files is exactly 0, the base's off-plane attitude too;
// - --controller both: the issue's bounds (EHGO within 2 cm RMS, SF/EHGO >= 5, nothing non-finite, no bound of
//   the tool or the base acting), the base's thrust and torques within its bounds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tandem/core/catenary.hpp"
#include "tandem/io/scenario_yaml.hpp"
#include "tandem/sim/lockstep.hpp"

namespace {

namespace fs = std::filesystem;
namespace core = tandem::core;
namespace io = tandem::io;
namespace sim = tandem::sim;

const std::string kSim = std::string(TANDEM_BIN_DIR) + "/tandem-sim";

std::string read(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::size_t col(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
  double at(std::size_t row, const std::string& name) const { return std::stod(rows[row][col(name)]); }
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

Csv read_csv(const fs::path& p) {
  Csv c;
  std::ifstream f(p);
  std::string line;
  if (std::getline(f, line)) c.header = split(line);
  while (std::getline(f, line)) c.rows.push_back(split(line));
  return c;
}

// Runs tandem-sim on `scenario` with --controller both into a fresh folder; returns it.
fs::path run_sim(const fs::path& scenario, const std::string& name) {
  const fs::path out = fs::path(TANDEM_BIN_DIR).parent_path() / "tests" / "work" / ("sim3d_" + name);
  fs::remove_all(out);
  fs::create_directories(out.parent_path());
  const std::string cmd = "'" + kSim + "' '" + scenario.string() + "' --controller both --out '" + out.string() +
                          "' >'" + out.string() + ".log' 2>&1";
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(rc, 0) << read(out.string() + ".log");
  return out;
}

const fs::path kPaper3d = fs::path(TANDEM_SOURCE_DIR) / "deploy/scenarios/paper3d.yaml";

// The paper3d scenario in the x-z plane: goal (7, 0, 2), the base disturbed in x and z only.
fs::path xz_scenario() {
  std::string text = read(kPaper3d);
  const std::string before = text;
  text = std::regex_replace(text, std::regex(R"(position_m: \[7\.0, 1\.5, 2\.0\])"), "position_m: [7.0, 0.0, 2.0]");
  text = std::regex_replace(text, std::regex(R"(    y: \{kind: sinusoid[^\n]*)"), "    y: {kind: off}");
  EXPECT_NE(text, before);
  const fs::path p = fs::path(TANDEM_BIN_DIR).parent_path() / "tests" / "work" / "paper3d_xz.yaml";
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
  return p;
}

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// paper3d turned about z by a: every position, the yaw references and the disturbance's amplitude vector.
fs::path turned_scenario(double a) {
  const double c = std::cos(a), s = std::sin(a);
  const auto turn = [&](double x, double y, double z) {
    std::string v("[");
    v.append(num(c * x - s * y)).append(", ").append(num(s * x + c * y)).append(", ").append(num(z)).append("]");
    return v;
  };
  std::string text = read(kPaper3d);
  const std::string before = text;
  const auto sub = [&](const std::string& pattern, const std::string& with) {
    const std::string was = text;
    text = std::regex_replace(text, std::regex(pattern), with, std::regex_constants::format_first_only);
    EXPECT_NE(text, was) << pattern;
  };
  sub(R"(initial_position_m: \[5\.0, 0\.0, 0\.0\])", "initial_position_m: " + turn(5.0, 0.0, 0.0));
  sub(R"(initial_yaw_rad: 0\.0)", "initial_yaw_rad: " + num(a));
  sub(R"(position_m: \[7\.0, 1\.5, 2\.0\], duration_s: 5\.0, yaw_rad: 0\.0)",
      "position_m: " + turn(7.0, 1.5, 2.0) + ", duration_s: 5.0, yaw_rad: " + num(a));
  sub(R"(    x: \{kind: sinusoid, amplitude_m: 0\.1)", "    x: {kind: sinusoid, amplitude_m: " + num(0.1 * (c - s)));
  sub(R"(    y: \{kind: sinusoid, amplitude_m: 0\.1)", "    y: {kind: sinusoid, amplitude_m: " + num(0.1 * (s + c)));
  const fs::path p = fs::path(TANDEM_BIN_DIR).parent_path() / "tests" / "work" / "paper3d_turned.yaml";
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
  return p;
}

// The y columns of a 3-D run's CSV, and in the x-z plane the attitude's off-plane parts (a pitch only) of a
// file with a vehicle's attitude (tool.csv; base.csv of a dynamic base).
bool is_y_column(const std::string& name, bool attitude) {
  static const std::regex y(R"((^|_)(y|yd|ey|vy|fy|ty)(_|$)|^node[0-9]+_y_m$|^sigma_y_)");
  if (name == "torque_y_nm" || name == "omega_y_radps") return false;  // the pitch torque and rate: in the plane
  if (std::regex_search(name, y)) return true;
  return attitude && (name == "qx" || name == "qz" || name == "roll_rad" || name == "yaw_rad" ||
                      name == "torque_x_nm" || name == "torque_z_nm" || name == "omega_x_radps" ||
                      name == "omega_z_radps");
}

// Non-zero values in the y columns of dir's three CSV files; *columns counts the columns looked at.
long long nonzero_y(const fs::path& dir, int* columns) {
  long long n = 0;
  *columns = 0;
  for (const char* file : {"tool.csv", "base.csv", "cable.csv"}) {
    const Csv c = read_csv(dir / file);
    EXPECT_EQ(c.rows.size(), 10000u) << file;
    const bool attitude = std::find(c.header.begin(), c.header.end(), "qw") != c.header.end();
    for (std::size_t j = 0; j < c.header.size(); ++j) {
      if (!is_y_column(c.header[j], attitude)) continue;
      ++*columns;
      for (const auto& r : c.rows) n += std::stod(r[j]) != 0.0;
    }
  }
  return n;
}

const fs::path kDynamic3d = fs::path(TANDEM_SOURCE_DIR) / "deploy/scenarios/dynamic_base3d.yaml";

// Replaces every match of each pattern in text (each must match).
std::string substitute(std::string text, const std::vector<std::pair<std::string, std::string>>& subs) {
  for (const auto& [pattern, with] : subs) {
    const std::string was = text;
    text = std::regex_replace(text, std::regex(pattern), with);
    EXPECT_NE(text, was) << pattern;
  }
  return text;
}

fs::path write_scenario(const std::string& text, const std::string& name) {
  const fs::path p = fs::path(TANDEM_BIN_DIR).parent_path() / "tests" / "work" / (name + ".yaml");
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
  return p;
}

}  // namespace

TEST(Sim3d, Paper3dBothControllersMeetTheIssuesBoundsFromTheRunFolder) {
  const fs::path out = run_sim(kPaper3d, "paper3d");
  const nlohmann::json summary = nlohmann::json::parse(read(out / "summary.json"));
  const auto& ctl = summary.at("controllers");
  const double sf = ctl.at("sf").at("rms_error_m"), eh = ctl.at("ehgo").at("rms_error_m");
  std::printf("tandem-sim paper3d: SF rms %.5f m, EHGO rms %.5f m, SF/EHGO %.2f\n", sf, eh, sf / eh);
  EXPECT_LE(eh, 0.02);
  EXPECT_GE(sf / eh, 5.0);
  EXPECT_DOUBLE_EQ(summary.at("sf_over_ehgo_rms_ratio").get<double>(), sf / eh);
  EXPECT_EQ(summary.at("parameters").at("dimension"), 3);
  for (const char* name : {"sf", "ehgo"}) {
    EXPECT_EQ(ctl.at(name).at("non_finite_values"), 0) << name;
    EXPECT_EQ(ctl.at(name).at("steps"), 10000) << name;
    const auto& run = summary.at("runs").at(name);
    EXPECT_TRUE(run.at("ok").get<bool>()) << name;
    EXPECT_EQ(run.at("saturation").at("thrust_steps"), 0) << name;
    EXPECT_EQ(run.at("saturation").at("torque_steps"), 0) << name;
    EXPECT_EQ(run.at("saturation").at("tilt_clamped_steps"), 0) << name;

    // The CSV: every value a finite number, the errors desired minus actual, the summary's RMS its rows'.
    const Csv tool = read_csv(out / name / "tool.csv");
    ASSERT_EQ(tool.rows.size(), 10000u);
    const std::vector<std::string> first = {"step", "t_s", "xd_m", "yd_m", "zd_m", "x_m", "y_m",
                                            "z_m", "ex_m", "ey_m", "ez_m", "error_m"};
    EXPECT_EQ(std::vector<std::string>(tool.header.begin(), tool.header.begin() + 12), first);
    double sum_sq = 0.0, max_thrust = 0.0;
    const std::size_t status = tool.col("catenary_status");
    for (std::size_t i = 0; i < tool.rows.size(); ++i) {
      for (std::size_t j = 0; j < tool.header.size(); ++j) {
        if (j == status) continue;
        ASSERT_TRUE(std::isfinite(std::stod(tool.rows[i][j]))) << tool.header[j] << " row " << i;
      }
      const double ex = tool.at(i, "xd_m") - tool.at(i, "x_m"), ey = tool.at(i, "yd_m") - tool.at(i, "y_m"),
                   ez = tool.at(i, "zd_m") - tool.at(i, "z_m");
      ASSERT_EQ(tool.at(i, "ex_m"), ex);
      ASSERT_EQ(tool.at(i, "ez_m"), ez);
      ASSERT_NEAR(tool.at(i, "error_m"), std::sqrt(ex * ex + ey * ey + ez * ez), 1e-15);
      const double q = std::hypot(std::hypot(tool.at(i, "qw"), tool.at(i, "qx")), std::hypot(tool.at(i, "qy"), tool.at(i, "qz")));
      ASSERT_NEAR(q, 1.0, 1e-12) << "row " << i;
      sum_sq += tool.at(i, "error_m") * tool.at(i, "error_m");
      max_thrust = std::max(max_thrust, tool.at(i, "thrust_n"));
      ASSERT_EQ(tool.at(i, "thrust_saturated") + tool.at(i, "torque_saturated"), 0.0) << "row " << i;
    }
    EXPECT_NEAR(std::sqrt(sum_sq / 10000.0), ctl.at(name).at("rms_error_m").get<double>(), 1e-12) << name;
    EXPECT_LT(max_thrust, 60.0) << name;
    // The tool reaches its goal (7, 1.5, 2): the last desired point, and within 5 cm of it.
    const std::size_t last = tool.rows.size() - 1;
    EXPECT_NEAR(tool.at(last, "xd_m"), 7.0, 1e-12);
    EXPECT_NEAR(tool.at(last, "yd_m"), 1.5, 1e-12);
    EXPECT_NEAR(tool.at(last, "zd_m"), 2.0, 1e-12);
    EXPECT_LT(tool.at(last, "error_m"), name == std::string("ehgo") ? 0.05 : 0.2) << name;
    // The base follows 0.1 sin t on each axis (kinematic: exactly the disturbance).
    const Csv base = read_csv(out / name / "base.csv");
    ASSERT_EQ(base.rows.size(), 10000u);
    for (std::size_t i : {std::size_t{0}, std::size_t{1234}, std::size_t{9999}})
      for (const char* c : {"x_m", "y_m", "z_m"}) EXPECT_NEAR(base.at(i, c), 0.1 * std::sin(base.at(i, "t_s")), 1e-15) << c;
  }
  EXPECT_TRUE(fs::exists(out / "tracking.png") || read(out.string() + ".log").find("no figure") != std::string::npos);
}

TEST(Sim3d, InTheXzPlaneEveryYColumnIsExactlyZero) {
  const fs::path out = run_sim(xz_scenario(), "xz");
  for (const char* name : {"sf", "ehgo"}) {
    int columns = 0;
    EXPECT_EQ(nonzero_y(out / name, &columns), 0) << name;
    EXPECT_EQ(columns, 14 + 3 + 13) << name;  // tool: 8 y and 6 off-plane columns; base 3; cable 2 + 11 nodes
  }
  // The count can fail: paper3d, whose goal is 1.5 m out in y, has non-zero y values everywhere.
  const fs::path paper = run_sim(kPaper3d, "paper3d_y");
  int columns = 0;
  EXPECT_GT(nonzero_y(paper / "ehgo", &columns), 100000);
}

TEST(Sim3d, TurnedAboutZInTheScenarioFileGivesTheTurnedPaths) {
  const double a = 0.7, c = std::cos(a), s = std::sin(a);
  const fs::path ref = run_sim(kPaper3d, "paper3d_ref"), turned = run_sim(turned_scenario(a), "turned");
  for (const char* name : {"sf", "ehgo"}) {
    double worst = 0.0;
    for (const char* file : {"tool.csv", "base.csv"}) {
      const Csv r = read_csv(ref / name / file), t = read_csv(turned / name / file);
      ASSERT_EQ(r.rows.size(), 10000u);
      ASSERT_EQ(t.rows.size(), r.rows.size());
      for (std::size_t i = 0; i < r.rows.size(); ++i) {
        const double x = r.at(i, "x_m"), y = r.at(i, "y_m");
        worst = std::max({worst, std::abs(t.at(i, "x_m") - (c * x - s * y)), std::abs(t.at(i, "y_m") - (s * x + c * y)),
                          std::abs(t.at(i, "z_m") - r.at(i, "z_m"))});
      }
    }
    std::printf("turned by %.1f rad (%s): worst tool/base position difference from the turned run %.2e m\n", a, name,
                worst);
    EXPECT_LE(worst, 1e-7) << name;
    // Not the same run: the turned one differs from the reference by metres.
    EXPECT_GT(std::abs(read_csv(turned / name / "tool.csv").at(9999, "x_m") - read_csv(ref / name / "tool.csv").at(9999, "x_m")),
              0.5);
  }
}

// Undisturbed, with no waypoint: the tool holds its initial point and the dynamic base its hover point. The base
// starts in trim against the catenary to the tool, which its law cancels; what it does not cancel is the
// lumped-mass cable's static pull minus that catenary's, dF (the discrete, stretched cable is not the continuous
// one). Its law then settles where M K1 e1 = -dF, e1 = hover - p: p - hover = dF / (M K1) in closed form
// (0.32 mm). The base must end within 5 % of that equilibrium (direction included), never leave its hover
// point by more than 1.1 times it (the cable's end moves with the tool's own small offset, which changes dF a
// little on the way: measured 1.05), and be at rest by the end (below 0.1 mm/s).
TEST(Sim3d, UndisturbedDynamicBaseHoldsItsHoverEquilibrium) {
  const std::string text = substitute(read(kDynamic3d), {{R"(  waypoints:\n    - [^\n]*\n)", ""},
                                                         {R"(\{kind: sinusoid[^}]*\})", "{kind: off}"}});
  const core::Scenario scenario = io::parse_scenario(text);
  const core::SpaceRunParams p = core::space_run_params(scenario);
  ASSERT_EQ(p.base_mode, core::BaseMode::kDynamic);
  ASSERT_TRUE(p.waypoints.empty());
  for (const core::ControllerKind kind : {core::ControllerKind::kStateFeedback, core::ControllerKind::kEhgo}) {
    const char* name = core::to_string(kind);
    core::Vec3 df = core::Vec3::Zero(), last = core::Vec3::Zero(), last_v = core::Vec3::Zero();
    double worst = 0.0, worst_tool = 0.0;
    bool saturated = false;
    const sim::RunResult r = sim::run_in_process<core::Spatial>(scenario, kind, [&](const core::StepRecord3& s) {
      if (s.step == 0)
        df = s.cable.force_on_base_n - core::solve_catenary(s.base.p_m, s.tool.p_m, p.catenary()).force_on_base_n;
      worst = std::max(worst, (s.base.p_m - p.hover_position_m).norm());
      worst_tool = std::max(worst_tool, (s.tool.p_m - p.initial_tool_position_m).norm());
      saturated = saturated || s.base_telemetry.actuation.saturation.any() || s.base_telemetry.actuation.tilt_clamped;
      last = s.base.p_m - p.hover_position_m;
      last_v = s.base.v_mps;
    });
    ASSERT_TRUE(r.ok) << r.error;
    ASSERT_EQ(r.steps, 10000);
    const core::Vec3 offset = df / (p.base_body.mass_kg * p.base_gains.k1);  // p - hover
    std::printf("dynamic base hover (%s): |dF| %.3e N, closed-form offset %.3e m; drift max %.3e m, final %.3e m "
                "(from the closed form %.3e m), final speed %.2e m/s; tool max %.3e m from its point\n",
                name, df.norm(), offset.norm(), worst, last.norm(), (last - offset).norm(), last_v.norm(), worst_tool);
    EXPECT_GT(df.norm(), 0.0) << name;  // the check is not of an exact cancellation
    EXPECT_LE(worst, 1.1 * offset.norm()) << name;
    EXPECT_LE((last - offset).norm(), 0.05 * offset.norm()) << name;
    EXPECT_LT(last_v.norm(), 1e-4) << name;
    EXPECT_FALSE(saturated) << name;
  }
}

TEST(Sim3d, DynamicBaseInTheXzPlaneKeepsEveryYColumnExactlyZero) {
  const fs::path xz = write_scenario(
      substitute(read(kDynamic3d), {{R"(position_m: \[7\.0, 1\.5, 2\.0\])", "position_m: [7.0, 0.0, 2.0]"},
                                    {R"(    y: \{kind: sinusoid[^\n]*)", "    y: {kind: off}"}}),
      "dynamic_base3d_xz");
  const fs::path out = run_sim(xz, "dynamic_xz");
  for (const char* name : {"sf", "ehgo"}) {
    int columns = 0;
    EXPECT_EQ(nonzero_y(out / name, &columns), 0) << name;
    // tool: 8 y and 6 off-plane columns; base: 3 y and 6 off-plane (qx, qz, omega_x, omega_z, torque_x, torque_z);
    // cable: 2 + 11 nodes
    EXPECT_EQ(columns, 14 + 9 + 13) << name;
  }
  // The count can fail: dynamic_base3d itself, 1.5 m out in y and pushed in y, has non-zero y values.
  const fs::path full = run_sim(kDynamic3d, "dynamic_y");
  int columns = 0;
  EXPECT_GT(nonzero_y(full / "ehgo", &columns), 100000);
}

TEST(Sim3d, DynamicBase3dBothControllersMeetTheIssuesBoundsFromTheRunFolder) {
  const fs::path out = run_sim(kDynamic3d, "dynamic_base3d");
  const nlohmann::json summary = nlohmann::json::parse(read(out / "summary.json"));
  const auto& ctl = summary.at("controllers");
  const double sf = ctl.at("sf").at("rms_error_m"), eh = ctl.at("ehgo").at("rms_error_m");
  std::printf("tandem-sim dynamic_base3d: SF rms %.5f m, EHGO rms %.5f m, SF/EHGO %.2f\n", sf, eh, sf / eh);
  EXPECT_LE(eh, 0.02);
  EXPECT_GE(sf / eh, 5.0);
  EXPECT_EQ(summary.at("parameters").at("base").at("mode"), "dynamic");
  // Reported beside the base's motion: its answer to the 2 sin t N pushes alone, its law's closed loop
  // M (e1'' + K2 e1' + K1 e1) = -F, is |F| / (M |K1 - w^2 + i K2 w|) = 0.1 m at w = 1 rad/s; the cable's force
  // beyond the catenary the base cancels comes on top (not checked: the two vehicles' loops share it).
  const core::Scenario s = io::load_scenario(kDynamic3d);
  const double w = 1.0, expect = 2.0 / (s.base.body.mass_kg * std::abs(std::complex<double>(s.base.gains.k1 - w * w,
                                                                                             s.base.gains.k2 * w)));
  for (const char* name : {"sf", "ehgo"}) {
    EXPECT_EQ(ctl.at(name).at("non_finite_values"), 0) << name;
    EXPECT_EQ(ctl.at(name).at("steps"), 10000) << name;
    const auto& run = summary.at("runs").at(name);
    EXPECT_TRUE(run.at("ok").get<bool>()) << name;
    for (const char* who : {"saturation", "base_saturation"})
      for (const char* bound : {"thrust_steps", "torque_steps", "tilt_clamped_steps"})
        EXPECT_EQ(run.at(who).at(bound), 0) << name << " " << who << "." << bound;
    const Csv base = read_csv(out / name / "base.csv");
    ASSERT_EQ(base.rows.size(), 10000u);
    double max_thrust = 0.0, max_torque = 0.0;
    core::Vec3 amplitude = core::Vec3::Zero();  // over the last two periods, 10 - 4 pi .. 10 s
    for (std::size_t i = 0; i < base.rows.size(); ++i) {
      for (std::size_t j = 0; j < base.header.size(); ++j)
        ASSERT_TRUE(std::isfinite(std::stod(base.rows[i][j]))) << base.header[j] << " row " << i;
      const double q = std::hypot(std::hypot(base.at(i, "qw"), base.at(i, "qx")), std::hypot(base.at(i, "qy"), base.at(i, "qz")));
      ASSERT_NEAR(q, 1.0, 1e-12) << "row " << i;
      ASSERT_EQ(base.at(i, "thrust_saturated") + base.at(i, "torque_saturated") + base.at(i, "tilt_clamped"), 0.0) << i;
      max_thrust = std::max(max_thrust, base.at(i, "thrust_n"));
      for (const char* c : {"torque_x_nm", "torque_y_nm", "torque_z_nm"}) max_torque = std::max(max_torque, std::abs(base.at(i, c)));
      if (base.at(i, "t_s") >= 10.0 - 4.0 * M_PI)
        for (int a = 0; a < 3; ++a) amplitude[a] = std::max(amplitude[a], std::abs(base.at(i, std::string(1, "xyz"[a]) + "_m")));
    }
    std::printf("dynamic_base3d (%s): base max thrust %.2f N, max |torque| %.4f N m; late amplitude %.4f %.4f %.4f m "
                "(closed form %.4f m)\n", name, max_thrust, max_torque, amplitude.x(), amplitude.y(), amplitude.z(), expect);
    EXPECT_LT(max_thrust, s.space.base_max_thrust_n) << name;
    EXPECT_LT(max_torque, s.space.base_max_torque_nm) << name;
  }
}
