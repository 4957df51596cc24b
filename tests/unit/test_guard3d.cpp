// The 3-D domain guards (Section IV-A): waypoints within L* of the base, predicted tilt below pi/2 - delta;
// a refused command leaves the plan as it was.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tandem/core/controller3d.hpp"
#include "tandem/core/guard3d.hpp"

namespace tandem::core {
namespace {

GuardContext3 context() {
  GuardContext3 g;
  g.max_distance_m = 9.5;
  g.max_tilt_rad = M_PI / 2.0 - 0.2;
  return g;
}

TEST(Guard3d, ThePaper3dWaypointPassesAndIsAppended) {
  Trajectory3 t(Vec3(5.0, 0.0, 0.0)), out;
  const std::string why = check_guard3d(t, {Waypoint3{Vec3(7.0, 1.5, 2.0), 5.0}}, 0.0, context(), &out);
  EXPECT_EQ(why, "");
  ASSERT_EQ(out.segments().size(), 1u);
  EXPECT_EQ(out.final_point_m(), Vec3(7.0, 1.5, 2.0));
  EXPECT_TRUE(t.segments().empty());
}

TEST(Guard3d, AWaypointAtLStarIsRefusedWithItsDistance) {
  Trajectory3 t(Vec3(5.0, 0.0, 0.0)), out;
  const Vec3 far(6.0, 6.0, 4.0);  // |far| = 9.38 < 9.5, then 9.0 away in z too
  EXPECT_EQ(check_guard3d(t, {Waypoint3{far, 5.0}}, 0.0, context(), &out), "");
  const std::string why =
      check_guard3d(t, {Waypoint3{far, 5.0}, Waypoint3{Vec3(6.0, 6.0, 5.0), 2.0}}, 0.0, context(), &out);
  EXPECT_EQ(why, "waypoint 1 (6, 6, 5): distance to the base 9.84886 m reaches L* = 9.5 m");
  // The base moved: distances are measured from where it is.
  GuardContext3 g = context();
  g.base_m = Vec3(0.0, 0.0, 3.0);
  EXPECT_EQ(check_guard3d(t, {Waypoint3{Vec3(6.0, 6.0, 5.0), 2.0}}, 0.0, g, &out), "");
}

TEST(Guard3d, ASegmentTooFastForTheTiltBoundIsRefused) {
  // 4 m sideways in 0.4 s: the peak feed-forward acceleration (9.37 * 4 / 0.4^2 = 234 m/s^2, 351 N on 1.5 kg
  // against ~40 N of weight and cable) tilts the thrust to ~1.46 rad, past 1.37 rad.
  Trajectory3 t(Vec3(5.0, 0.0, 0.0)), out;
  const std::string why = check_guard3d(t, {Waypoint3{Vec3(5.0, 4.0, 0.0), 0.4}}, 0.0, context(), &out);
  EXPECT_EQ(why.rfind("segment to (5, 4, 0): commanded tilt ", 0), 0u) << why;
  EXPECT_NE(why.find("reaches pi/2 - delta = 1.37"), std::string::npos) << why;
  EXPECT_EQ(check_guard3d(t, {Waypoint3{Vec3(5.0, 4.0, 0.0), 5.0}}, 0.0, context(), &out), "");
}

TEST(Guard3d, PredictedTiltIsTheLawsFeedForwardTilt) {
  // At the hold point (at rest, no acceleration) the predicted force is T^c + M g e3, whose tilt is the
  // trim tilt the controller commands: a tool 9 m out pulls hard sideways. Bound just below and above it.
  const Vec3 goal(8.9, 0.0, -1.0);
  const CatenaryResult3 cat = solve_catenary(Vec3::Zero(), goal, CatenaryParams{});
  Vec3 f = -cat.force_on_tool_n;
  f.z() += 1.5 * 9.81;
  const double tilt = tilt_from_vertical(f);
  Trajectory3 t(goal), out;
  GuardContext3 g = context();
  g.max_tilt_rad = tilt + 1e-6;
  EXPECT_EQ(check_guard3d(t, {Waypoint3{goal, 1.0}}, 0.0, g, &out), "");
  g.max_tilt_rad = tilt - 1e-6;
  EXPECT_NE(check_guard3d(t, {Waypoint3{goal, 1.0}}, 0.0, g, &out), "");
}

}  // namespace
}  // namespace tandem::core
