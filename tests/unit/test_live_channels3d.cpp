// The live channels of a dimension: 3 run: the 3-D schemas on the planar topics, a step's messages valid against
// them with the values read back exactly, the attitude as tool.csv's quaternion, and the scene and frames turning
// the bodies as R_WB turns them.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "tandem/io/live_channels.hpp"
#include "live_check.hpp"

namespace {

using namespace tandem;
using nlohmann::json;
using test_support::check;
namespace live = io::live;

core::Mat3 rotation(double angle_rad, const core::Vec3& axis) {
  return Eigen::AngleAxisd(angle_rad, axis.normalized()).toRotationMatrix();
}

// The attitudes of full_record()'s vehicles, R_WB.
core::Mat3 tool_rotation() { return rotation(0.4, {0.3, -0.5, 1.0}); }
core::Mat3 base_rotation() { return rotation(-0.1, {1.0, 0.0, 0.0}); }

core::StepRecord3 full_record() {
  core::StepRecord3 r;
  r.step = 2345;
  r.t_s = 2.345;
  r.tool.p_m = {6.1, 0.7, 1.0 / 3.0};
  r.tool.v_mps = {0.2, -0.1, 1e-17};
  r.tool.q_wb = core::quaternion_of(tool_rotation());
  r.tool.omega_radps = {0.01, -0.02, 0.03};
  r.base.p_m = {0.1, -0.05, 0.02};
  r.base.v_mps = {0.3, 0.0, -2.5e-300};
  r.base.q_wb = core::quaternion_of(base_rotation());
  r.base.omega_radps = {-0.5, 0.0, 0.25};
  r.telemetry.p_desired_m = {6.0, 0.75, 0.5};
  r.telemetry.yaw_reference_rad = 0.125;
  r.telemetry.actuation.thrust_n = 21.5;
  r.telemetry.actuation.torque_nm = {0.1, -0.2, 1.0 / 7.0};
  r.telemetry.sigma_hat_mps2 = {0.11, 0.19, -0.3};
  r.telemetry.velocity_error_hat_mps = {0.01, 0.02, 0.03};
  r.telemetry.actuation.tilt_clamped = true;
  r.telemetry.actuation.saturation.torque = true;
  r.telemetry.sigma_true_mps2 = {0.1, 0.2, -0.31};
  r.telemetry.catenary_tension_n = {1.5, 2.5, -3.5};
  r.cable.force_on_base_n = {3.0, 0.0, -4.0};
  r.cable.force_on_tool_n = {-3.0, 0.5, 1.0 / 9.0};
  r.cable.nodes_m = {{0.1, -0.05, 0.02}, {3.0, 0.3, -1.0}, {6.1, 0.7, 1.0 / 3.0}};
  return r;
}

double num(const json& j) { return j.get<double>(); }
live::Vec3d vec(const json& j) { return {num(j["x"]), num(j["y"]), num(j["z"])}; }
live::Quat quat(const json& j) { return {num(j["x"]), num(j["y"]), num(j["z"]), num(j["w"])}; }

std::vector<json> encode(const core::StepRecord3& r, const live::Path3* path = nullptr) {
  std::vector<live::Message> out;
  live::encode_step(r, out, path);
  std::vector<json> j;
  for (const auto& m : out) j.push_back(json::parse(m.json));
  return j;
}

TEST(LiveChannels3d, TheTopicsOfThePlanarChannelsWithTheir3dSchemas) {
  const auto& planar = live::channels();
  const auto& space = live::space_channels();
  ASSERT_EQ(space.size(), planar.size());
  for (std::size_t i = 0; i < space.size(); ++i) {
    EXPECT_EQ(space[i].id, planar[i].id);
    EXPECT_EQ(space[i].topic, planar[i].topic);
    const bool step_stream = space[i].id <= live::kCable;
    EXPECT_EQ(space[i].schema_name, step_stream ? planar[i].schema_name + "3" : planar[i].schema_name) << space[i].topic;
    EXPECT_EQ(json::parse(space[i].schema)["title"], space[i].schema_name);
    if (step_stream) {
      EXPECT_NE(space[i].schema, planar[i].schema) << space[i].topic;
    }
  }
}

TEST(LiveChannels3d, AStepGivesOneMessagePerStreamValidAgainstItsSchema) {
  std::vector<live::Message> out;
  const live::Path3 path = {{5.0, 0.0, 0.0}, {7.0, 1.5, 2.0}};
  live::encode_step(full_record(), out, &path);
  test_support::expect_step_valid(out, live::space_channels(), 2'345'000'000u);
  // A planar schema refuses a 3-D message: the schemas do tell the two apart.
  for (int id = live::kToolState; id <= live::kCable; ++id) {
    const live::Channel& planar = live::channels()[id - 1];
    EXPECT_NE(check(json::parse(planar.schema), json::parse(out.at(id - 1).json)), "") << planar.topic;
  }
}

TEST(LiveChannels3d, ValuesReadBackExactly) {
  const core::StepRecord3 r = full_record();
  const std::vector<json> m = encode(r);
  const json &tool = m[0], &tel = m[1], &base = m[2], &cable = m[3];
  EXPECT_EQ(tool["step"].get<std::int64_t>(), 2345);
  EXPECT_EQ(num(tool["t_s"]), 2.345);
  EXPECT_EQ(num(tool["p_m"]["z"]), 1.0 / 3.0);
  EXPECT_EQ(num(tool["v_mps"]["z"]), 1e-17);
  EXPECT_EQ(num(tool["omega_radps"]["z"]), 0.03);
  EXPECT_EQ(num(tool["p_desired_m"]["y"]), 0.75);
  EXPECT_EQ(num(tool["yaw_reference_rad"]), 0.125);
  const core::Vec3 e = r.telemetry.p_desired_m - r.tool.p_m;
  EXPECT_EQ(num(tel["error_m"]["z"]), e.z());
  EXPECT_EQ(num(tel["error_norm_m"]), e.norm());
  EXPECT_EQ(num(tel["thrust_n"]), 21.5);
  EXPECT_EQ(num(tel["torque_nm"]["z"]), 1.0 / 7.0);
  EXPECT_EQ(num(tel["sigma_true_mps2"]["z"]), -0.31);
  EXPECT_EQ(num(tel["sigma_hat_mps2"]["z"]), -0.3);
  EXPECT_EQ(num(tel["velocity_error_hat_mps"]["y"]), 0.02);
  EXPECT_EQ(num(tel["catenary_tension_n"]["z"]), -3.5);
  EXPECT_EQ(tel["catenary_status"], "ok");
  EXPECT_EQ(tel["thrust_saturated"], false);
  EXPECT_EQ(tel["torque_saturated"], true);
  EXPECT_EQ(tel["tilt_clamped"], true);
  EXPECT_EQ(num(base["v_mps"]["z"]), -2.5e-300);
  EXPECT_EQ(num(base["omega_radps"]["x"]), -0.5);
  EXPECT_EQ(num(cable["tension_base_n"]), 5.0);
  EXPECT_EQ(num(cable["force_on_tool_n"]["z"]), 1.0 / 9.0);
  ASSERT_EQ(cable["nodes_m"].size(), 3u);
  EXPECT_EQ(num(cable["nodes_m"][1]["z"]), -1.0);
  EXPECT_EQ(cable["status"], "ok");
}

TEST(LiveChannels3d, TheAttitudeIsTheUnitQuaternionOfRwbWithWNonNegative) {
  // Independent truth: the axis and angle the rotation was built from, q = (cos(a/2), sin(a/2) n).
  core::StepRecord3 r = full_record();
  for (const double angle : {0.0, 0.4, 2.5, 3.1, -2.0}) {
    const core::Vec3 n = core::Vec3(0.3, -0.5, 1.0).normalized();
    r.tool.q_wb = core::quaternion_of(rotation(angle, n));
    const json a = encode(r)[0]["attitude"];
    const double s = angle < 0 ? -1.0 : 1.0;  // w >= 0: the quaternion of -|a| about n is that of |a| about -n
    EXPECT_NEAR(num(a["w"]), std::cos(std::abs(angle) / 2), 1e-15) << angle;
    EXPECT_NEAR(num(a["x"]), s * std::sin(std::abs(angle) / 2) * n.x(), 1e-15) << angle;
    EXPECT_NEAR(num(a["y"]), s * std::sin(std::abs(angle) / 2) * n.y(), 1e-15) << angle;
    EXPECT_NEAR(num(a["z"]), s * std::sin(std::abs(angle) / 2) * n.z(), 1e-15) << angle;
    EXPECT_GE(num(a["w"]), 0.0);
  }
}

TEST(LiveScene3d, BodiesAndFramesTurnAsRwbTurnsTheBodyAxes) {
  const core::StepRecord3 r = full_record();
  const std::vector<json> m = encode(r);
  const json& scene = m[4];
  for (const auto& [body, state, frame, topic] :
       {std::tuple{0, &r.base, &m[5], "base"}, std::tuple{1, &r.tool, &m[6], "tool"}}) {
    const core::Mat3 r_wb = body == 0 ? base_rotation() : tool_rotation();
    const json& pose = scene["entities"][body]["cubes"][0]["pose"];
    EXPECT_EQ(scene["entities"][body]["id"], topic);
    const live::Vec3d p = vec(pose["position"]), t = vec((*frame)["translation"]);
    EXPECT_EQ(p.x, state->p_m.x());
    EXPECT_EQ(p.y, state->p_m.y());
    EXPECT_EQ(p.z, state->p_m.z());
    EXPECT_EQ(t.x, p.x);
    EXPECT_EQ(t.y, p.y);
    EXPECT_EQ(t.z, p.z);
    EXPECT_EQ((*frame)["child_frame_id"], topic);
    EXPECT_EQ((*frame)["parent_frame_id"], "world");
    const live::Quat q = quat(pose["orientation"]), qf = quat((*frame)["rotation"]);
    // The frame's rotation and the body's orientation: the very numbers of the state message's attitude.
    const json& att = m[body == 0 ? 2 : 0]["attitude"];
    EXPECT_EQ(q.w, num(att["w"]));
    EXPECT_EQ(q.x, num(att["x"]));
    EXPECT_EQ(q.y, num(att["y"]));
    EXPECT_EQ(q.z, num(att["z"]));
    EXPECT_EQ(qf.x, q.x);
    EXPECT_EQ(qf.y, q.y);
    EXPECT_EQ(qf.z, q.z);
    EXPECT_EQ(qf.w, q.w);
    // Each body axis goes where R_WB sends it: its columns.
    for (int axis = 0; axis < 3; ++axis) {
      const core::Vec3 e = core::Vec3::Unit(axis);
      const live::Vec3d turned = test_support::rotate(q, {e.x(), e.y(), e.z()});
      EXPECT_NEAR(turned.x, r_wb(0, axis), 1e-15) << topic << axis;
      EXPECT_NEAR(turned.y, r_wb(1, axis), 1e-15) << topic << axis;
      EXPECT_NEAR(turned.z, r_wb(2, axis), 1e-15) << topic << axis;
    }
  }
  EXPECT_EQ(m[5]["timestamp"]["sec"], 2);
  EXPECT_EQ(m[5]["timestamp"]["nsec"], 345'000'000);
}

TEST(LiveScene3d, CableDesiredPointAndPathInTheRunsOwnAxes) {
  const live::Path3 path = {{5.0, 0.0, 0.0}, {7.0, 1.5, 2.0}};
  const core::StepRecord3 r = full_record();
  const json scene = encode(r, &path)[4];
  std::vector<std::string> ids;
  for (const auto& e : scene["entities"]) ids.push_back(e["id"]);
  EXPECT_EQ(ids, (std::vector<std::string>{"base", "tool", "cable", "desired", "desired_path"}));
  const json& cable = scene["entities"][2]["lines"][0];
  EXPECT_EQ(cable["type"], 0);  // LINE_STRIP
  ASSERT_EQ(cable["points"].size(), r.cable.nodes_m.size());
  for (std::size_t i = 0; i < r.cable.nodes_m.size(); ++i) {
    const live::Vec3d p = vec(cable["points"][i]);
    EXPECT_EQ(p.x, r.cable.nodes_m[i].x());
    EXPECT_EQ(p.y, r.cable.nodes_m[i].y());
    EXPECT_EQ(p.z, r.cable.nodes_m[i].z());
  }
  const live::Vec3d d = vec(scene["entities"][3]["spheres"][0]["pose"]["position"]);
  EXPECT_EQ(d.y, 0.75);
  EXPECT_EQ(d.z, 0.5);
  const json& drawn = scene["entities"][4]["lines"][0]["points"];
  ASSERT_EQ(drawn.size(), 2u);
  EXPECT_EQ(num(drawn[1]["y"]), 1.5);
  EXPECT_EQ(num(drawn[1]["z"]), 2.0);
  // Without a path: no path entity.
  EXPECT_EQ(encode(r)[4]["entities"].size(), 4u);
}

TEST(LiveChannels3d, DeterministicBytes) {
  const std::vector<live::Message> a = test_support::expect_same_bytes_twice(full_record());
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a[0].json.rfind("{\"step\":2345,\"t_s\":2.345,\"p_m\":{\"x\":6.1,\"y\":0.7,\"z\":0.3333333333333333},", 0), 0u)
      << a[0].json;
}

TEST(LiveChannels3d, PlannedPathIsStartThenWaypoints) {
  core::Scenario s;
  s.dimension = 3;
  s.space.tool_initial_position_m = {5.0, 0.0, 0.0};
  s.space.waypoints = {{{{7.0, 1.5, 2.0}, 5.0}, 0.0}, {{{6.0, -1.0, 3.0}, 2.0}, 0.5}};
  EXPECT_EQ(live::planned_path3(s), (live::Path3{{5.0, 0.0, 0.0}, {7.0, 1.5, 2.0}, {6.0, -1.0, 3.0}}));
}

}  // namespace
