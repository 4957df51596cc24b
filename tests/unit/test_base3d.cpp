// The 3-D base: the kinematic base is the displaced hover point per axis; the dynamic base holds its hover
// point against the cable it cancels, and answers a force it does not know as the closed-loop transfer
// function of its law predicts (offset F/(M K1), sinusoid amplitude |F| / (M |K1 - w^2 + i K2 w|)).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>

#include "tandem/core/base3d.hpp"
#include "tandem/core/catenary.hpp"
#include "axis_disturbances.hpp"

namespace tandem::core {
namespace {

using tandem_test::sinusoid;
using tandem_test::step;

TEST(Base3d, KinematicBaseIsTheHoverPointDisplacedPerAxis) {
  SpatialDisturbance d;
  d.axis[0] = sinusoid(0.1, 1.0);
  d.axis[1] = step(-0.2, 2.0);
  d.axis[2] = sinusoid(0.05, 3.0, 0.5, 1.0);
  KinematicBase3d b(Vec3(1.0, 2.0, 3.0), d);
  for (const double t : {0.0, 0.5, 1.5, 2.0, 4.0}) {
    const RigidBodyState s = b.state_at(t);
    EXPECT_DOUBLE_EQ(s.p_m.x(), 1.0 + 0.1 * std::sin(t));
    EXPECT_DOUBLE_EQ(s.v_mps.x(), 0.1 * std::cos(t));
    EXPECT_DOUBLE_EQ(s.p_m.y(), 2.0 + (t >= 2.0 ? -0.2 : 0.0));
    EXPECT_EQ(s.v_mps.y(), 0.0);
    EXPECT_DOUBLE_EQ(s.p_m.z(), 3.0 + (t >= 1.0 ? 0.05 * std::sin(3.0 * (t - 1.0) + 0.5) : 0.0));
    EXPECT_DOUBLE_EQ(s.v_mps.z(), t >= 1.0 ? 0.15 * std::cos(3.0 * (t - 1.0) + 0.5) : 0.0);
    EXPECT_EQ(s.r_wb, Mat3::Identity());
  }
  b.replace(0, AxisDisturbance{}, 4.0);  // off from t = 4 s, over the blend (test_disturbance3d.cpp)
  EXPECT_EQ(b.state_at(4.0 + kDisturbanceBlendS).p_m.x(), 1.0);
  EXPECT_EQ(b.state_at(4.0 + kDisturbanceBlendS).v_mps.x(), 0.0);
}

DynamicBase3dParams dynamic_params() {
  DynamicBase3dParams p;
  p.hover_position_m = Vec3(0.5, -0.3, 2.0);
  p.max_tilt_rad = M_PI / 2.0 - 0.2;
  p.hover_yaw_rad = 0.4;
  return p;
}

struct BaseRun {
  Vec3 final_offset{Vec3::Zero()};
  Vec3 worst_offset{Vec3::Zero()};
  Vec3 amplitude_late{Vec3::Zero()};  // max |p - hover| per axis over the last 2 periods
  bool saturated{false};
};

// The base with the tool held at `tool` and the cable's force on the base that of the catenary (so that
// the law's cancellation is exact), for `duration` s.
BaseRun fly(const DynamicBase3dParams& p, const Vec3& tool, double duration, double late_window) {
  DynamicBase3d b(p, tool);
  BaseRun r;
  const int n = static_cast<int>(std::lround(duration / p.period_s));
  for (int k = 0; k < n; ++k) {
    const double t = k * p.period_s;
    const CatenaryResult3 cat = solve_catenary(b.state().p_m, tool, p.catenary);
    r.saturated = b.advance(t, cat.force_on_base_n, tool).any() || r.saturated;
    const Vec3 off = b.state().p_m - p.hover_position_m;
    r.worst_offset = r.worst_offset.cwiseMax(off.cwiseAbs());
    if (t > duration - late_window) r.amplitude_late = r.amplitude_late.cwiseMax(off.cwiseAbs());
  }
  r.final_offset = b.state().p_m - p.hover_position_m;
  return r;
}

TEST(Base3d, DynamicBaseHoversInTrimAgainstTheCableItCancels) {
  const DynamicBase3dParams p = dynamic_params();
  const Vec3 tool = p.hover_position_m + Vec3(4.0, 3.0, -2.0);
  const BaseRun r = fly(p, tool, 5.0, 1.0);
  EXPECT_LT(r.worst_offset.norm(), 1e-9);
  EXPECT_FALSE(r.saturated);
  // It leans into the cable: the trim attitude's thrust axis balances weight and pull.
  DynamicBase3d b(p, tool);
  const CatenaryResult3 cat = solve_catenary(p.hover_position_m, tool, p.catenary);
  const Vec3 need = p.body.mass_kg * p.body.g_mps2 * Vec3::UnitZ() - cat.force_on_base_n;
  EXPECT_LT((b.state().r_wb.col(2) - need.normalized()).norm(), 1e-12);
}

TEST(Base3d, DynamicBaseSettlesAtTheOffsetOfAStepForce) {
  // The hover law does not know the push F: it settles where K1 e1 = -F/M, e1 = hover - p.
  DynamicBase3dParams p = dynamic_params();
  const Vec3 f(2.0, -1.5, 1.0);
  for (int i = 0; i < 3; ++i) p.disturbance_n.axis[static_cast<std::size_t>(i)] = step(f[i], 0.5);
  const BaseRun r = fly(p, p.hover_position_m + Vec3(5.0, 0.0, 0.0), 12.0, 1.0);
  const Vec3 expect = f / (p.body.mass_kg * p.gains.k1);
  std::printf("dynamic base step offset %.6f %.6f %.6f (closed form %.6f %.6f %.6f)\n", r.final_offset.x(),
              r.final_offset.y(), r.final_offset.z(), expect.x(), expect.y(), expect.z());
  EXPECT_LT((r.final_offset - expect).norm(), 1e-4);
}

TEST(Base3d, DynamicBaseAnswersASinusoidalForceAsItsTransferFunction) {
  DynamicBase3dParams p = dynamic_params();
  const double w = 1.0, a = 2.0;
  for (int i = 0; i < 3; ++i) p.disturbance_n.axis[static_cast<std::size_t>(i)] = sinusoid(a, w, 0.3 * i);
  const BaseRun r = fly(p, p.hover_position_m + Vec3(5.0, 0.0, 0.0), 20.0, 2.0 * 2.0 * M_PI / w);
  const double expect = a / (p.body.mass_kg * std::abs(std::complex<double>(p.gains.k1 - w * w, p.gains.k2 * w)));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.amplitude_late[i], expect, 0.02 * expect) << "axis " << i;
}

TEST(Base3d, DynamicBaseRefusesBadParameters) {
  DynamicBase3dParams p = dynamic_params();
  p.body.mass_kg = -4.0;
  EXPECT_THROW(DynamicBase3d(p, Vec3(5, 0, 0)), std::invalid_argument);
  try {
    DynamicBase3d b(p, Vec3(5, 0, 0));
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "scenario.base.mass_kg = -4: must be > 0 and finite");
  }
}

}  // namespace
}  // namespace tandem::core
