// The 3-D tool's trajectory commands in its logic (ToolLogic<core::Spatial>::apply): a waypoint the 3-D guard
// accepts is appended and flown to, with its yaw; one it refuses, or one core::check_command refuses, leaves the
// plan as it was; hold drops the segments not yet started. The tool flies on the quasi-static catenary
// (catenary_cable), the cable its controller cancels, so that the closed loop's only error is the law's.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "tandem/io/scenario_yaml.hpp"
#include "tandem/tool_uav/tool_logic.hpp"

using namespace tandem;
using core::Vec3;
using Tool = tool_uav::ToolLogic<core::Spatial>;

namespace {

/// paper3d.yaml's tool without its waypoints: it holds its initial point (5, 0, 0), yaw 0.
core::SpaceRunParams hovering() {
  core::SpaceRunParams p =
      core::space_run_params(io::load_scenario(std::string(TANDEM_SOURCE_DIR) + "/deploy/scenarios/paper3d.yaml"));
  p.waypoints.clear();
  return p;
}

core::CommandWaypoint3 wp(const Vec3& p_m, double duration_s, std::optional<double> yaw_rad = std::nullopt) {
  return core::CommandWaypoint3{core::Waypoint3{p_m, duration_s}, yaw_rad};
}

/// Steps the tool n times with the base held at base_m and the cable the quasi-static catenary.
core::ToolTelemetry3 fly(Tool& tool, const Vec3& base_m, std::int64_t n) {
  core::VehicleSample3 base;
  base.vehicle = core::VehicleId::kBase;
  base.p_m = base_m;
  core::ToolTelemetry3 tel;
  for (std::int64_t i = 0; i < n; ++i) {
    base.step = tool.step();
    base.t_s = tool.params().clock.t_of(tool.step());
    tel = tool.advance(base, tool.catenary_cable(base_m));
  }
  return tel;
}

/// How far R_WB is from the yaw psi of the geometric law (Lee et al. 2010): its body x axis is b1c = (cos psi,
/// sin psi, 0) projected onto the plane normal to the thrust axis, so its body y axis is normal to b1c: returns
/// b2 . b1c (0 at the yaw), and in *along b1 . b1c (> 0: b1 points along b1c, not against it).
double yaw_error(const core::Mat3& r_wb, double psi, double* along) {
  const Vec3 b1c(std::cos(psi), std::sin(psi), 0.0);
  *along = r_wb.col(0).dot(b1c);
  return r_wb.col(1).dot(b1c);
}

}  // namespace

TEST(ToolCommands3d, AnAcceptedWaypointIsFlownToWithItsYaw) {
  const core::SpaceRunParams p = hovering();
  Tool tool(p, core::ControllerKind::kStateFeedback);
  const Vec3 base = p.initial_base_position_m();
  const Vec3 goal(6.0, 1.0, 1.0);
  fly(tool, base, 100);  // the command comes at t = 0.1 s
  core::TrajectoryCommand3 cmd;
  cmd.command_id = 1;
  cmd.waypoints = {wp(goal, 2.0, 0.5)};
  const core::CommandResult r = tool.apply(cmd, base);
  ASSERT_TRUE(r.accepted) << r.reason;
  ASSERT_EQ(tool.trajectory().segments().size(), 1u);
  EXPECT_EQ(tool.trajectory().segments()[0].t0_s, p.clock.t_of(100));
  EXPECT_EQ(tool.trajectory().final_point_m(), goal);
  EXPECT_EQ(tool.trajectory().final_yaw_rad(), 0.5);
  // Halfway through the segment the yaw reference is halfway (linear in time), the path's point halfway (the
  // rest-to-rest profile is symmetric: s(1/2) = 1/2).
  const double t_mid = p.clock.t_of(100) + 1.0;
  EXPECT_NEAR(tool.trajectory().yaw_at(t_mid), 0.25, 1e-12);
  EXPECT_LT((tool.trajectory().evaluate(t_mid).p_m - (Vec3(5.0, 0.0, 0.0) + goal) / 2.0).norm(), 1e-12);
  // 2 s of segment and 3 s to settle: the goal and the yaw are reached.
  const core::ToolTelemetry3 tel = fly(tool, base, 5000);
  EXPECT_EQ(tel.p_desired_m, goal);
  EXPECT_EQ(tel.yaw_reference_rad, 0.5);
  EXPECT_LT((tool.state().p_m - goal).norm(), 2e-3);
  EXPECT_LT(tool.state().v_mps.norm(), 2e-3);
  double along = 0.0;
  EXPECT_NEAR(yaw_error(tool.state().r_wb, 0.5, &along), 0.0, 2e-3);
  EXPECT_GT(along, 0.9);
  EXPECT_GT(std::abs(yaw_error(tool.state().r_wb, 0.0, &along)), 0.4);  // and not at the yaw it started at
}

TEST(ToolCommands3d, AWaypointWithoutAYawKeepsThePlansYaw) {
  const core::SpaceRunParams p = hovering();
  Tool tool(p, core::ControllerKind::kEhgo);
  const Vec3 base = p.initial_base_position_m();
  core::TrajectoryCommand3 cmd;
  cmd.command_id = 1;
  cmd.waypoints = {wp(Vec3(6.0, 0.0, 1.0), 1.0, -0.3), wp(Vec3(6.0, 1.0, 1.0), 1.0)};
  ASSERT_TRUE(tool.apply(cmd, base).accepted);
  EXPECT_EQ(tool.trajectory().yaw_at(1.5), -0.3);
  EXPECT_EQ(tool.trajectory().final_yaw_rad(), -0.3);
  cmd.command_id = 2;
  cmd.waypoints = {wp(Vec3(5.0, 1.0, 1.0), 1.0)};
  ASSERT_TRUE(tool.apply(cmd, base).accepted);
  EXPECT_EQ(tool.trajectory().final_yaw_rad(), -0.3);
}

TEST(ToolCommands3d, TheGuardsRefusalLeavesThePlanUntouched) {
  const core::SpaceRunParams p = hovering();
  Tool tool(p, core::ControllerKind::kEhgo);
  const Vec3 base = p.initial_base_position_m();
  core::TrajectoryCommand3 ok;
  ok.command_id = 1;
  ok.waypoints = {wp(Vec3(6.0, 0.5, 1.0), 2.0, 0.2)};
  ASSERT_TRUE(tool.apply(ok, base).accepted);
  const core::Plan3 before = tool.trajectory();
  const auto expect_untouched = [&] {
    ASSERT_EQ(tool.trajectory().segments().size(), before.segments().size());
    EXPECT_EQ(tool.trajectory().final_point_m(), before.final_point_m());
    EXPECT_EQ(tool.trajectory().end_time_s(), before.end_time_s());
    EXPECT_EQ(tool.trajectory().final_yaw_rad(), before.final_yaw_rad());
  };
  const auto refused = [&](core::CommandWaypoint3 w) {
    core::TrajectoryCommand3 c;
    c.command_id = 2;
    c.waypoints = {wp(Vec3(6.0, 1.0, 1.0), 1.0), w};
    const core::CommandResult r = tool.apply(c, base);
    EXPECT_FALSE(r.accepted);
    return r.reason;
  };
  // Beyond L* = 9.5 m of the base (at the origin): the second waypoint, (9, 0, 3.5), is 9.66 m away.
  EXPECT_NE(refused(wp(Vec3(9.0, 0.0, 3.5), 1.0)).find("waypoint 1 (9, 0, 3.5): distance to the base"),
            std::string::npos);
  expect_untouched();
  // Too fast for the tilt bound: 3 m sideways in 0.2 s asks for more than pi/2 - delta of tilt.
  EXPECT_NE(refused(wp(Vec3(6.0, 4.0, 1.0), 0.2)).find("commanded tilt"), std::string::npos);
  expect_untouched();
  // The command's own rules (core::check_command), as the node applies them on arrival.
  EXPECT_EQ(refused(wp(Vec3(6.0, 0.0, 1.0), 1.0, 1e4)),
            "waypoints[1].yaw_rad = 10000: |yaw| must be <= 1000 rad");
  EXPECT_EQ(refused(wp(Vec3(6.0, 0.0, 1.0), 1.0, std::numeric_limits<double>::quiet_NaN())),
            "waypoints[1].yaw_rad = nan: must be finite");
  EXPECT_EQ(refused(wp(Vec3(6.0, 0.0, std::numeric_limits<double>::infinity()), 1.0)),
            "waypoints[1].position_m[2] = inf: must be finite");
  EXPECT_EQ(refused(wp(Vec3(6.0, 0.0, 1.0), 1e-4)),
            "waypoints[1].duration_s = 0.0001: must be >= control_period_s = 0.001 s");
  expect_untouched();
  core::TrajectoryCommand3 no_id = ok;
  no_id.command_id = 0;
  EXPECT_EQ(tool.apply(no_id, base).reason, "command_id = 0: must be > 0");
  core::TrajectoryCommand3 empty;
  empty.command_id = 3;
  EXPECT_EQ(tool.apply(empty, base).reason, "no waypoint given");
  EXPECT_EQ(tool.apply(ok, Vec3(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0)).reason, "base position unknown");
  expect_untouched();
}

TEST(ToolCommands3d, HoldFinishesTheCurrentSegmentAndDropsTheRest) {
  const core::SpaceRunParams p = hovering();
  Tool tool(p, core::ControllerKind::kEhgo);
  const Vec3 base = p.initial_base_position_m();
  const Vec3 first(6.0, 0.0, 1.0);
  core::TrajectoryCommand3 cmd;
  cmd.command_id = 1;
  cmd.waypoints = {wp(first, 1.0, 0.2), wp(Vec3(6.0, 1.0, 1.0), 1.0, 0.6)};
  ASSERT_TRUE(tool.apply(cmd, base).accepted);
  fly(tool, base, 500);  // halfway through the first segment
  core::TrajectoryCommand3 hold;
  hold.command_id = 2;
  hold.hold = true;
  const core::CommandResult r = tool.apply(hold, base);
  ASSERT_TRUE(r.accepted) << r.reason;
  ASSERT_EQ(tool.trajectory().segments().size(), 1u);
  EXPECT_EQ(tool.trajectory().final_point_m(), first);
  EXPECT_EQ(tool.trajectory().final_yaw_rad(), 0.2);
  EXPECT_EQ(tool.trajectory().yaw_at(5.0), 0.2);
  // The segment under way is flown to its end, then held.
  const core::ToolTelemetry3 tel = fly(tool, base, 3000);
  EXPECT_EQ(tel.p_desired_m, first);
  EXPECT_EQ(tel.yaw_reference_rad, 0.2);
  EXPECT_LT((tool.state().p_m - first).norm(), 5e-3);
}

TEST(ToolCommands3d, TheScenariosYawIsTheParamsYawBitForBit) {
  // The plan's yaw reference of the scenario's waypoints is SpaceRunParams::yaw_at, which the 3-D reference runs
  // were made with: the same operations, so the same bits, before, within and after the segments.
  core::SpaceRunParams p = hovering();
  p.initial_yaw_rad = 0.1;
  p.waypoints = {{core::Waypoint3{Vec3(6.0, 0.0, 1.0), 1.7}, 0.7}, {core::Waypoint3{Vec3(6.0, 1.0, 2.0), 2.3}, -0.4}};
  const Tool tool(p, core::ControllerKind::kEhgo);
  for (int i = 0; i <= 6000; ++i) {
    const double t = p.clock.t_of(i);
    ASSERT_EQ(tool.trajectory().yaw_at(t), p.yaw_at(t)) << "t = " << t;
  }
}
