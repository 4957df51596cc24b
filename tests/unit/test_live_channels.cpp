// The live channels: list and schemas, the JSON of a step (values read back exactly, valid against the channel's
// schema), the planar → scene mapping checked against the plant's own thrust direction, events.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <type_traits>

#include "tandem/core/uav.hpp"
#include "tandem/io/live_channels.hpp"
#include "live_check.hpp"

namespace {

using namespace tandem;
using nlohmann::json;
using tandem::test_support::check;
using tandem::test_support::rotate;
namespace live = tandem::io::live;

io::PartialRecord full_record() {
  core::StepRecord r;
  r.tool = {1234, 1.234, core::VehicleId::kTool, {5.1, -0.2}, {0.3, 1.0 / 3.0}, 0.05, -0.01};
  r.base = {1234, 1.234, core::VehicleId::kBase, {0.01, 0.02}, {1e-17, -2.5e-300}, -0.003, 0.2};
  r.cable.step = 1234;
  r.cable.t_s = 1.234;
  r.cable.force_on_base_n = {3.0, -4.0};
  r.cable.force_on_tool_n = {-3.0, 1.0 / 7.0};
  r.cable.nodes_m = {{0.0, 0.0}, {2.5, -1.0}, {5.1, -0.2}};
  r.telemetry.step = 1234;
  r.telemetry.t_s = 1.234;
  r.telemetry.p_desired_m = {5.0, 0.1};
  r.telemetry.thrust_n = 25.3;
  r.telemetry.sigma_true_mps2 = {0.1, 0.2};
  r.telemetry.sigma_hat_mps2 = {0.11, 0.19};
  r.telemetry.catenary_tension_n = {1.5, 2.5};
  r.telemetry.base_position_used_m = {0.01, 0.02};
  r.telemetry.base_sample_step = 1234;
  return {r.tool, r.base, r.cable, r.telemetry, std::nullopt};
}

double num(const json& j) { return j.get<double>(); }

TEST(LiveChannels, ListedInIdOrderWithUniqueTopicsAndObjectSchemas) {
  const auto& cs = live::channels();
  ASSERT_EQ(cs.size(), 8u);
  std::set<std::string> topics;
  for (std::size_t i = 0; i < cs.size(); ++i) {
    EXPECT_EQ(cs[i].id, i + 1);
    topics.insert(cs[i].topic);
    const json s = json::parse(cs[i].schema);
    EXPECT_EQ(s["type"], "object") << cs[i].topic;
    EXPECT_EQ(s["title"], cs[i].schema_name) << cs[i].topic;
    EXPECT_EQ(live::find_channel(cs[i].topic), &cs[i]);
  }
  EXPECT_EQ(topics.size(), cs.size());
  EXPECT_EQ(live::find_channel("/nope"), nullptr);
  EXPECT_EQ(live::find_channel("/events")->id, live::kEvents);
}

TEST(LiveChannels, AFullStepGivesOneMessagePerStreamValidAgainstItsSchema) {
  std::vector<live::Message> out;
  const live::Path path = {{5.0, 0.0}, {7.0, 2.0}};
  live::encode_step(full_record(), out, &path);
  test_support::expect_step_valid(out, live::channels(), 1'234'000'000u);
}

TEST(LiveChannels, ValuesReadBackExactly) {
  const io::PartialRecord r = full_record();
  std::vector<live::Message> out;
  live::encode_step(r, out);
  const json tool = json::parse(out[0].json), tel = json::parse(out[1].json), base = json::parse(out[2].json),
             cable = json::parse(out[3].json);
  EXPECT_EQ(tool["step"].get<std::int64_t>(), 1234);
  EXPECT_EQ(num(tool["v_mps"]["y"]), 1.0 / 3.0);
  EXPECT_EQ(num(tool["p_desired_m"]["y"]), 0.1);
  const core::Vec2 e = r.telemetry->p_desired_m - r.tool->p_m;
  EXPECT_EQ(num(tel["error_m"]["x"]), e.x());
  EXPECT_EQ(num(tel["error_norm_m"]), e.norm());
  EXPECT_EQ(num(tel["sigma_hat_mps2"]["x"]), 0.11);
  EXPECT_EQ(tel["catenary_status"], "ok");
  EXPECT_EQ(num(base["v_mps"]["x"]), 1e-17);
  EXPECT_EQ(num(base["v_mps"]["y"]), -2.5e-300);
  EXPECT_EQ(num(cable["tension_base_n"]), 5.0);
  EXPECT_EQ(num(cable["force_on_tool_n"]["y"]), 1.0 / 7.0);
  ASSERT_EQ(cable["nodes_m"].size(), 3u);
  EXPECT_EQ(num(cable["nodes_m"][1]["x"]), 2.5);
  // The text is the CSV's: shortest round-trip form.
  EXPECT_NE(out[0].json.find("\"y\":0.3333333333333333"), std::string::npos) << out[0].json;
}

TEST(LiveChannels, DeterministicBytes) {
  const std::vector<live::Message> a = test_support::expect_same_bytes_twice(full_record());
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a[0].json.rfind("{\"step\":1234,\"t_s\":1.234,\"p_m\":{\"x\":5.1,\"y\":-0.2},", 0), 0u) << a[0].json;
}

TEST(LiveChannels, PartialStepsGiveTheStreamsTheirPartsAllow) {
  io::PartialRecord r = full_record();
  r.telemetry.reset();
  r.cable.reset();
  std::vector<live::Message> out;
  live::encode_step(r, out);
  std::vector<int> ids;
  for (const auto& m : out) ids.push_back(m.channel);
  EXPECT_EQ(ids, (std::vector<int>{live::kBaseState, live::kScene, live::kBaseFrame, live::kToolFrame}));
  const json scene = json::parse(out[1].json);
  ASSERT_EQ(scene["entities"].size(), 2u);
  EXPECT_EQ(scene["entities"][0]["id"], "base");
  EXPECT_EQ(scene["entities"][1]["id"], "tool");
  out.clear();
  live::encode_step(io::PartialRecord{}, out);
  EXPECT_TRUE(out.empty());
}

TEST(LiveChannels, NonFiniteIsNullNotInvalidJson) {
  io::PartialRecord r = full_record();
  r.base->p_m.x() = NAN;
  r.base->v_mps.y() = INFINITY;
  std::vector<live::Message> out;
  live::encode_step(r, out);
  const json base = json::parse(out[2].json);
  EXPECT_TRUE(base["p_m"]["x"].is_null());
  EXPECT_TRUE(base["v_mps"]["y"].is_null());
}

TEST(LiveScene, PitchTurnsTheBodyAsThePlantTurnsItsThrust) {
  // Independent truth: the plant's equations of motion. With unit thrust, unit mass and no gravity the
  // acceleration is the thrust direction of pitch beta in the plane; its scene image must be the body's z axis.
  core::PlanarUavParams p;
  p.mass_kg = 1.0;
  p.g_mps2 = 1e-300;  // validate() wants g > 0; this leaves the acceleration the thrust's to the last bit
  for (double beta : {0.0, 0.3, -0.7, 1.5, 3.0, -2.9}) {
    core::PlanarUavState s;
    s.beta_rad = beta;
    core::PlanarUavInput u;
    u.thrust_n = 1.0;
    const core::Vec2 a = core::planar_uav_derivative(p, s, u).v_mps;
    const live::Quat q = live::scene_rotation(beta);
    EXPECT_NEAR(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w, 1.0, 1e-15);
    const live::Vec3d up = rotate(q, {0.0, 0.0, 1.0});
    const live::Vec3d want = live::scene_point(a);
    EXPECT_NEAR(up.x, want.x, 1e-15) << beta;
    EXPECT_NEAR(up.y, 0.0, 1e-15) << beta;
    EXPECT_NEAR(up.z, want.z, 1e-15) << beta;
    // The body's x axis stays in the plane, perpendicular to the thrust: (cos beta, sin beta) in the plane.
    const live::Vec3d ex = rotate(q, {1.0, 0.0, 0.0});
    EXPECT_NEAR(ex.x, std::cos(beta), 1e-15);
    EXPECT_NEAR(ex.y, 0.0, 1e-15);
    EXPECT_NEAR(ex.z, std::sin(beta), 1e-15);
  }
}

TEST(LiveScene, PlanarRunsLieInTheXZPlane) {
  std::vector<live::Message> out;
  const live::Path path = {{5.0, 0.0}, {7.0, 2.0}};
  live::encode_step(full_record(), out, &path);
  const json scene = json::parse(out[4].json);
  std::vector<std::string> ids;
  for (const auto& e : scene["entities"]) ids.push_back(e["id"]);
  EXPECT_EQ(ids, (std::vector<std::string>{"base", "tool", "cable", "desired", "desired_path"}));
  const json& cable = scene["entities"][2]["lines"][0];
  EXPECT_EQ(cable["type"], 0);  // LINE_STRIP
  ASSERT_EQ(cable["points"].size(), 3u);
  EXPECT_EQ(num(cable["points"][1]["x"]), 2.5);
  EXPECT_EQ(num(cable["points"][1]["y"]), 0.0);
  EXPECT_EQ(num(cable["points"][1]["z"]), -1.0);
  const json& tool = scene["entities"][1]["cubes"][0]["pose"];
  EXPECT_EQ(num(tool["position"]["x"]), 5.1);
  EXPECT_EQ(num(tool["position"]["z"]), -0.2);
  const json tf = json::parse(out[6].json);
  EXPECT_EQ(tf["parent_frame_id"], "world");
  EXPECT_EQ(tf["child_frame_id"], "tool");
  EXPECT_EQ(num(tf["translation"]["z"]), -0.2);
  EXPECT_EQ(num(tf["rotation"]["y"]), std::sin(-0.025));
  EXPECT_EQ(tf["timestamp"]["sec"], 1);
  EXPECT_EQ(tf["timestamp"]["nsec"], 234'000'000);
  EXPECT_EQ(json::parse(out[4].json)["entities"][4]["lines"][0]["points"].size(), 2u);
}

TEST(LiveEvents, EncodedWithEscapesAndValidated) {
  live::Event e{42, 0.042, "refused", "bad \"waypoint\"\n\t\x01 \xC3\xA9 \xFF end", 7};
  const live::Message m = live::encode_event(e);
  EXPECT_EQ(m.channel, live::kEvents);
  EXPECT_EQ(m.t_ns, 42'000'000u);
  const json j = json::parse(m.json);
  EXPECT_EQ(check(json::parse(live::find_channel("/events")->schema), j), "");
  EXPECT_EQ(j["text"], "bad \"waypoint\"\n\t\x01 \xC3\xA9 \xEF\xBF\xBD end");
  EXPECT_EQ(j["command_id"], 7);
  EXPECT_EQ(j["kind"], "refused");
  e.kind = "shout";
  EXPECT_THROW(
      {
        try {
          live::encode_event(e);
        } catch (const std::invalid_argument& x) {
          EXPECT_NE(std::string(x.what()).find("'shout'"), std::string::npos);
          throw;
        }
      },
      std::invalid_argument);
}

TEST(LiveChannels, TimeOfAStepInNanoseconds) {
  EXPECT_EQ(live::t_ns_of(0.0), 0u);
  EXPECT_EQ(live::t_ns_of(-1.0), 0u);
  EXPECT_EQ(live::t_ns_of(NAN), 0u);
  EXPECT_EQ(live::t_ns_of(0.001 * 3), 3'000'000u);
  EXPECT_EQ(live::t_ns_of(600.0), 600'000'000'000u);
}

TEST(LiveChannels, PlannedPathIsStartThenWaypoints) {
  core::Scenario s;
  s.tool.initial_position_m = {5.0, 0.0};
  s.tool.waypoints = {{{7.0, 2.0}, 5.0}, {{6.0, 3.0}, 2.0}};
  EXPECT_EQ(live::planned_path(s), (live::Path{{5.0, 0.0}, {7.0, 2.0}, {6.0, 3.0}}));
}

}  // namespace

namespace {

TEST(LiveChannels, TheChannelTableOfEachDimensionIsItsChannelsAndPlannedPath) {
  using Plane = io::live::ChannelTable<core::Planar>;
  using Space = io::live::ChannelTable<core::Spatial>;
  EXPECT_EQ(&Plane::channels(), &io::live::channels());
  EXPECT_EQ(&Space::channels(), &io::live::space_channels());
  ASSERT_EQ(Plane::channels().size(), Space::channels().size());
  for (std::size_t i = 0; i < Plane::channels().size(); ++i) {  // the same ids and topics: one page, one set of ids
    EXPECT_EQ(Plane::channels()[i].id, Space::channels()[i].id);
    EXPECT_EQ(Plane::channels()[i].topic, Space::channels()[i].topic);
  }
  core::Scenario s;
  s.tool.initial_position_m = {5.0, 1.0};
  s.tool.waypoints = {core::Waypoint{{7.0, 2.0}, 3.0}};
  s.space.tool_initial_position_m = {5.0, 0.5, 1.0};
  core::YawWaypoint3 w;
  w.waypoint.p_m = {7.0, 2.0, 4.0};
  s.space.waypoints = {w};
  EXPECT_EQ(Plane::planned_path(s), (io::live::Path{{5.0, 1.0}, {7.0, 2.0}}));
  EXPECT_EQ(Space::planned_path(s), (io::live::Path3{{5.0, 0.5, 1.0}, {7.0, 2.0, 4.0}}));
  static_assert(std::is_same_v<Plane::Record, io::PartialRecord>);  // a planar step as far as it arrived
  static_assert(std::is_same_v<Space::Record, core::StepRecord3>);   // a 3-D run's complete steps
}

}  // namespace
