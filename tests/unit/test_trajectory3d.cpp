// The pieces the planar and 3-D models share: the trajectory and the per-axis disturbances in 3-D are the
// planar ones component by component (bit for bit in the x-z plane), and a bank of observer chains is the
// planar chains.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tandem/core/disturbance.hpp"
#include "tandem/core/ehgo.hpp"
#include "tandem/core/trajectory.hpp"

namespace tandem::core {
namespace {

Vec3 embed(const Vec2& q) { return Vec3(q.x(), 0.0, q.y()); }

TEST(Trajectory3d, InTheXzPlaneItIsThePlanarTrajectoryBitForBit) {
  Trajectory t2(Vec2(5.0, 0.0));
  Trajectory3 t3(Vec3(5.0, 0.0, 0.0));
  t2.append({Waypoint{Vec2(7.0, 2.0), 5.0}, Waypoint{Vec2(6.0, -1.0), 2.5}}, 0.0);
  t3.append({Waypoint3{Vec3(7.0, 0.0, 2.0), 5.0}, Waypoint3{Vec3(6.0, 0.0, -1.0), 2.5}}, 0.0);
  for (int k = 0; k <= 9000; ++k) {
    const double t = k * 1e-3;
    const FlatOutput a = t2.evaluate(t);
    const FlatOutput3 b = t3.evaluate(t);
    const Vec2* pa[] = {&a.p_m, &a.v_mps, &a.a_mps2, &a.j_mps3, &a.s_mps4};
    const Vec3* pb[] = {&b.p_m, &b.v_mps, &b.a_mps2, &b.j_mps3, &b.s_mps4};
    for (int i = 0; i < 5; ++i) {
      ASSERT_EQ(embed(*pa[i]), *pb[i]) << "t = " << t << " derivative " << i;
    }
  }
}

TEST(Trajectory3d, RestToRestInEveryAxis) {
  Trajectory3 t(Vec3(5.0, 0.0, 0.0));
  t.append({Waypoint3{Vec3(7.0, 1.5, 2.0), 5.0}}, 0.0);
  for (const double at : {0.0, 5.0, 7.0}) {
    const FlatOutput3 f = t.evaluate(at);
    EXPECT_EQ(f.v_mps, Vec3::Zero());
    EXPECT_EQ(f.a_mps2, Vec3::Zero());
  }
  EXPECT_EQ(t.evaluate(6.0).p_m, Vec3(7.0, 1.5, 2.0));
  // Halfway (u = 1/2, s = 1/2 by symmetry) the point is the midpoint.
  EXPECT_LT((t.evaluate(2.5).p_m - Vec3(6.0, 0.75, 1.0)).norm(), 1e-14);
  // Velocity is the derivative of position (central difference).
  const double h = 1e-5;
  const Vec3 fd = (t.evaluate(1.7 + h).p_m - t.evaluate(1.7 - h).p_m) / (2 * h);
  EXPECT_LT((fd - t.evaluate(1.7).v_mps).norm(), 1e-8);
}

TEST(Disturbance3d, EachAxisIsItsOwnPlanarAxis) {
  SpatialDisturbance d;
  d.axis[0].kind = DisturbanceKind::kSinusoid;
  d.axis[0].amplitude = 0.1;
  d.axis[0].angular_frequency_radps = 1.0;
  d.axis[1].kind = DisturbanceKind::kStep;
  d.axis[1].amplitude = -0.3;
  d.axis[1].start_s = 1.0;
  d.axis[2] = d.axis[0];
  d.axis[2].phase_rad = 0.4;
  PlanarDisturbance p;
  p.axis[0] = d.axis[0];
  p.axis[1] = d.axis[2];
  for (const double t : {0.0, 0.5, 1.0, 3.0}) {
    EXPECT_EQ(d.value(t).x(), p.value(t).x());
    EXPECT_EQ(d.value(t).z(), p.value(t).y());
    EXPECT_EQ(d.rate(t).z(), p.rate(t).y());
    EXPECT_EQ(d.value(t).y(), t >= 1.0 ? -0.3 : 0.0);
    EXPECT_EQ(d.rate(t).y(), 0.0);
  }
}

TEST(EhgoBank3d, IsIndependentChainsAndSaturatesEachEstimate) {
  EhgoParams e;
  EhgoBank<3> bank(e, 0.001);
  EhgoChannel x(e, 0.001), y(e, 0.001), z(e, 0.001);
  bank.reset(Eigen::Vector3d(0.1, -0.2, 0.3));
  x.reset(0.1);
  y.reset(-0.2);
  z.reset(0.3);
  for (int k = 0; k < 500; ++k) {
    const Eigen::Vector3d meas(std::sin(0.01 * k), 0.5, -std::cos(0.02 * k)), u(0.3, -1.0, 2.0);
    bank.propagate(meas, u);
    x.propagate(meas[0], u[0]);
    y.propagate(meas[1], u[1]);
    z.propagate(meas[2], u[2]);
  }
  for (int s = 0; s < 3; ++s) {
    EXPECT_EQ(bank.clamped(s, 1e9), Eigen::Vector3d(x.estimate()(s), y.estimate()(s), z.estimate()(s)));
  }
  const Eigen::Vector3d big = bank.clamped(2, 1e9);
  const Eigen::Vector3d lim = bank.clamped(2, 0.05);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(lim[i], std::clamp(big[i], -0.05, 0.05));
}

}  // namespace
}  // namespace tandem::core
