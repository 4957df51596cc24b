// The dynamic base in 3-D turned about z (issue: one design for both dimensions, item 5): dynamic_base3d.yaml with
// every position, the waypoint, the disturbance's direction and both yaw references (the tool's initial and
// waypoint yaw, the base's base.hover_yaw_rad) turned by a about the world z axis gives, in process, the turned
// base and tool paths of the original run to 1e-9 m at every recorded step, with either controller; their
// attitudes are the original's turned, R' = R_z(a) R. The physics is symmetric under that turn (isotropic cable
// and catenary, J_xx = J_yy for both bodies, per-axis laws with equal gains in x and y, gravity along z), so this
// is the run's independent truth. With the base's yaw left at 0 in the turned file (as before base.hover_yaw_rad
// existed) the EHGO run's base is 5.5e-8 m off at 0.5 rad and 1.3e-7 m at -1.2 rad, the attitudes 0.5 and 0.9 off,
// and this test fails; with it, 1e-13 m.
//
// The disturbance: base.disturbance.{x, y, z} are per-axis force sinusoids; a turn mixes x and y. Here all three
// axes share the same angular frequency, phase and start, so the turned force (c Fx - s Fy, s Fx + c Fy, Fz) is
// again per-axis sinusoids of that frequency, with amplitudes 2 (c - s) and 2 (s + c) N: turned exactly by the
// keys. (A disturbance whose x and y differ in frequency or phase has no turned form in per-axis keys; this test
// does not need one.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "tandem/core/attitude.hpp"
#include "tandem/io/scenario_yaml.hpp"
#include "tandem/sim/lockstep.hpp"

namespace {

namespace core = tandem::core;
namespace io = tandem::io;
namespace sim = tandem::sim;
using core::Mat3;
using core::Vec3;

std::string read(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

const std::string kText = read(std::filesystem::path(TANDEM_SOURCE_DIR) / "deploy/scenarios/dynamic_base3d.yaml");

// dynamic_base3d.yaml turned about z by a, in its text: each edit must change the file.
std::string turned_text(double a) {
  const double c = std::cos(a), s = std::sin(a);
  const auto turn = [&](double x, double y, double z) {  // append, not operator+ (GCC 12's -Wrestrict at -O3)
    std::string v("[");
    v.append(num(c * x - s * y)).append(", ").append(num(s * x + c * y)).append(", ").append(num(z)).append("]");
    return v;
  };
  const auto force = [&](const char* axis, double amplitude_n) {
    std::string v("    ");
    v.append(axis).append(": {kind: sinusoid, amplitude_n: ").append(num(amplitude_n));
    return v.append(", angular_frequency_radps: 1.0, phase_rad: 0.0, start_s: 0.0}");
  };
  std::string text = kText;
  const auto sub = [&](const std::string& pattern, const std::string& with) {
    const std::string was = text;
    text = std::regex_replace(text, std::regex(pattern), with, std::regex_constants::format_first_only);
    EXPECT_NE(text, was) << pattern;
  };
  sub(R"(initial_position_m: \[5\.0, 0\.0, 0\.0\])", "initial_position_m: " + turn(5.0, 0.0, 0.0));
  sub(R"(initial_yaw_rad: 0\.0)", "initial_yaw_rad: " + num(a));
  sub(R"(position_m: \[7\.0, 1\.5, 2\.0\], duration_s: 5\.0, yaw_rad: 0\.0)",
      "position_m: " + turn(7.0, 1.5, 2.0) + ", duration_s: 5.0, yaw_rad: " + num(a));
  sub(R"(hover_position_m: \[0\.0, 0\.0, 0\.0\])", "hover_position_m: " + turn(0.0, 0.0, 0.0));
  sub(R"(hover_yaw_rad: 0\.0)", "hover_yaw_rad: " + num(a));
  sub(R"(    x: \{kind: sinusoid, amplitude_n: 2\.0, angular_frequency_radps: 1\.0, phase_rad: 0\.0, start_s: 0\.0\})",
      force("x", 2.0 * (c - s)));
  sub(R"(    y: \{kind: sinusoid, amplitude_n: 2\.0, angular_frequency_radps: 1\.0, phase_rad: 0\.0, start_s: 0\.0\})",
      force("y", 2.0 * (s + c)));
  return text;
}

struct Path {
  std::vector<Vec3> tool_m, base_m;
  std::vector<Mat3> tool_r, base_r;
};

Path fly(const std::string& text, core::ControllerKind kind) {
  const core::Scenario s = io::parse_scenario(text);
  Path p;
  const sim::RunResult r = sim::run_in_process<core::Spatial>(s, kind, [&](const core::StepRecord3& rec) {
    p.tool_m.push_back(rec.tool.p_m);
    p.base_m.push_back(rec.base.p_m);
    p.tool_r.push_back(rec.tool.q_wb.toRotationMatrix());
    p.base_r.push_back(rec.base.q_wb.toRotationMatrix());
  });
  EXPECT_TRUE(r.ok) << r.error;
  EXPECT_EQ(static_cast<long long>(p.tool_m.size()), s.steps());
  return p;
}

class Turned : public ::testing::TestWithParam<core::ControllerKind> {};

TEST_P(Turned, DynamicBase3dTurnedAboutZGivesTheTurnedPathsAtEveryStep) {
  const core::ControllerKind kind = GetParam();
  const Path ref = fly(kText, kind);
  ASSERT_EQ(ref.tool_m.size(), 10000u);
  for (const double a : {0.5, -1.2}) {
    const Path t = fly(turned_text(a), kind);
    ASSERT_EQ(t.tool_m.size(), ref.tool_m.size());
    const Mat3 rz = core::rotation_z(a);
    double tool = 0.0, base = 0.0, attitude = 0.0, apart = 0.0;
    for (std::size_t k = 0; k < ref.tool_m.size(); ++k) {
      tool = std::max(tool, (t.tool_m[k] - rz * ref.tool_m[k]).lpNorm<Eigen::Infinity>());
      base = std::max(base, (t.base_m[k] - rz * ref.base_m[k]).lpNorm<Eigen::Infinity>());
      attitude = std::max({attitude, (t.tool_r[k] - rz * ref.tool_r[k]).lpNorm<Eigen::Infinity>(),
                           (t.base_r[k] - rz * ref.base_r[k]).lpNorm<Eigen::Infinity>()});
      apart = std::max(apart, (t.tool_m[k] - ref.tool_m[k]).norm());
    }
    std::printf("%s turned by %+.1f rad: worst |tool - Rz tool_ref| %.2e m, |base - Rz base_ref| %.2e m, attitude "
                "%.2e (the turned run is %.2f m from the original)\n",
                core::to_string(kind), a, tool, base, attitude, apart);
    EXPECT_LE(tool, 1e-9) << a;
    EXPECT_LE(base, 1e-9) << a;
    EXPECT_LE(attitude, 1e-9) << a;
    EXPECT_GT(apart, 1.0) << a;  // a turned run, not the same one
  }
}

INSTANTIATE_TEST_SUITE_P(BothControllers, Turned,
                         ::testing::Values(core::ControllerKind::kStateFeedback, core::ControllerKind::kEhgo),
                         [](const ::testing::TestParamInfo<core::ControllerKind>& info) {
                           return std::string(core::to_string(info.param));
                         });

}  // namespace
