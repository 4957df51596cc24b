#include <gtest/gtest.h>

#include <cmath>

#include "tandem/core/trajectory.hpp"

using namespace tandem::core;

TEST(RestToRestProfile, EndsAtRestUpToFourthDerivative) {
  double a[5], b[5];
  rest_to_rest_profile(0.0, a);
  rest_to_rest_profile(1.0, b);
  EXPECT_EQ(a[0], 0.0);
  EXPECT_EQ(b[0], 1.0);
  // Evaluate the polynomial just inside the ends (the clamps are not what is under test).
  double in0[5], in1[5];
  const double u = 1e-4;
  rest_to_rest_profile(u, in0);
  rest_to_rest_profile(1.0 - u, in1);
  // d^k s / du^k = O(u^(5-k)) near both ends for k <= 4.
  for (int k = 1; k <= 4; ++k) {
    EXPECT_LT(std::abs(in0[k]), 1e5 * std::pow(u, 5 - k)) << "k = " << k;
    EXPECT_LT(std::abs(in1[k]), 1e5 * std::pow(u, 5 - k)) << "k = " << k;
  }
  // The 5th derivative does not vanish at the ends (a 9th-order polynomial cannot do better).
  const double h = 1e-3;
  double p[5], m[5];
  rest_to_rest_profile(h, p);
  rest_to_rest_profile(2 * h, m);
  EXPECT_GT((m[4] - p[4]) / h, 1000.0);
}

TEST(RestToRestProfile, DerivativesMatchCentralDifferences) {
  const double h = 1e-5;
  for (double u = 0.05; u < 1.0; u += 0.1) {
    double c[5], p[5], m[5];
    rest_to_rest_profile(u, c);
    rest_to_rest_profile(u + h, p);
    rest_to_rest_profile(u - h, m);
    for (int k = 0; k < 4; ++k) {
      const double fd = (p[k] - m[k]) / (2 * h);
      EXPECT_NEAR(c[k + 1], fd, 1e-5 * (1.0 + std::abs(fd))) << "u = " << u << " k = " << k;
    }
  }
}

TEST(RestToRestProfile, IsMonotoneAndSymmetric) {
  double prev = -1.0;
  for (int i = 0; i <= 1000; ++i) {
    const double u = i / 1000.0;
    double a[5], b[5];
    rest_to_rest_profile(u, a);
    rest_to_rest_profile(1.0 - u, b);
    EXPECT_GE(a[0], prev);
    EXPECT_NEAR(a[0] + b[0], 1.0, 1e-12);  // s(u) + s(1-u) = 1
    prev = a[0];
  }
}

TEST(Trajectory, ChainsWaypointsAndHolds) {
  Trajectory tr(Vec2(5, 0));
  tr.append({{Vec2(7, 2), 5.0}, {Vec2(7, -1), 2.0}}, 0.0);
  EXPECT_DOUBLE_EQ(tr.end_time_s(), 7.0);
  EXPECT_EQ(tr.evaluate(0.0).p_m, Vec2(5, 0));
  EXPECT_NEAR((tr.evaluate(2.5).p_m - Vec2(6, 1)).norm(), 0.0, 1e-12);  // half way by symmetry
  EXPECT_NEAR((tr.evaluate(5.0).p_m - Vec2(7, 2)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(tr.evaluate(5.0).v_mps.norm(), 0.0, 1e-12);
  EXPECT_NEAR((tr.evaluate(100.0).p_m - Vec2(7, -1)).norm(), 0.0, 1e-12);
  // Velocity integrates to the displacement (trapezoid on a fine grid).
  double x = 5.0;
  const double dt = 1e-4;
  for (double t = 0.0; t < 5.0 - 1e-12; t += dt) x += 0.5 * dt * (tr.evaluate(t).v_mps.x() + tr.evaluate(t + dt).v_mps.x());
  EXPECT_NEAR(x, 7.0, 1e-6);
}

TEST(Trajectory, AppendStartsAfterThePlanAndDropPendingKeepsCurrent) {
  Trajectory tr(Vec2(0, 0));
  tr.append({{Vec2(1, 0), 2.0}}, 0.0);
  tr.append({{Vec2(1, 1), 2.0}}, 1.0);  // queued: starts at t = 2
  ASSERT_EQ(tr.segments().size(), 2u);
  EXPECT_DOUBLE_EQ(tr.segments()[1].t0_s, 2.0);
  tr.drop_pending(1.5);
  ASSERT_EQ(tr.segments().size(), 1u);
  EXPECT_NEAR((tr.evaluate(10.0).p_m - Vec2(1, 0)).norm(), 0.0, 1e-12);
  tr.append({{Vec2(3, 3), 1.0}}, 20.0);  // holding: starts now
  EXPECT_DOUBLE_EQ(tr.segments()[1].t0_s, 20.0);
}
