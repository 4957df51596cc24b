// The live server of a dimension: 3 run, in-process with a Beast client: serverInfo says the dimension, the
// advertised channels are io::live::space_channels(), a 3-D step offered is streamed on every channel as
// io::live::encode_step writes it (its scene drawing the 3-D path, then the path set for a later step), and
// each server takes only the steps of its own dimension. No DDS.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <stdexcept>

#include "live_test_client.hpp"
#include "tandem/live/live_server.hpp"

namespace {

using namespace live_test;
namespace io = tandem::io;
namespace core = tandem::core;

/// A 3-D step with every part, the tool turned 0.3 rad about a tilted axis, the cable through `nodes` + 1 nodes.
core::StepRecord3 record3(std::int64_t k, double dt, int nodes) {
  core::StepRecord3 r;
  r.step = k;
  r.t_s = static_cast<double>(k) * dt;
  r.tool = {k, r.t_s, core::VehicleId::kTool, {5.0, 0.5, -1.0}, {0.1, 0.0, 0.2},
            Eigen::Quaterniond(Eigen::AngleAxisd(0.3, core::Vec3(0.0, 0.6, 0.8))), {0.0, 0.01, 0.0}};
  r.base = {k, r.t_s, core::VehicleId::kBase, {0.0, 0.0, 5.0}, {0.0, 0.0, 0.0}, Eigen::Quaterniond::Identity(),
            core::Vec3::Zero()};
  r.telemetry.step = k;
  r.telemetry.t_s = r.t_s;
  r.telemetry.p_desired_m = {5.1, 0.5, -0.9};
  r.cable.step = k;
  r.cable.t_s = r.t_s;
  r.cable.force_on_base_n = {1.0, -0.5, -2.0};
  r.cable.force_on_tool_n = {-1.0, 0.5, 3.0};
  for (int i = 0; i <= nodes; ++i)
    r.cable.nodes_m.emplace_back(5.0 * i / nodes, 0.5 * i / nodes, 5.0 - 6.0 * i / nodes);
  return r;
}

tl::LiveServerOptions options3(const io::live::Path3& path) {
  tl::LiveServerOptions o;
  o.port = 0;
  o.control_period_s = 0.001;
  o.rate_hz = 1000;  // every channel of every step offered here gets a token
  o.dimension = 3;
  o.desired_path3 = path;
  o.metadata = {{"scenario", "test3d"}};
  return o;
}

/// The messages of the next step streamed, by channel id, once `count` channels have one.
std::map<int, std::pair<std::uint64_t, std::string>> next_step(Client& c, std::size_t count) {
  std::map<int, std::pair<std::uint64_t, std::string>> got;
  while (got.size() < count) {
    auto [text, data] = c.read();
    if (text || data[0] != 0x01) continue;
    got[static_cast<int>(u32(data, 1)) - 100] = {u64(data, 5), data.substr(13)};  // subscription id = channel + 100
  }
  return got;
}

TEST(LiveServer3d, SaysItsDimensionAndAdvertisesTheSpaceChannels) {
  Commands cmds;
  tl::LiveServer server(options3({}), cmds.submit(), quiet_log());
  Client c(server.port());
  const json info = c.next("serverInfo");
  EXPECT_EQ(info["metadata"]["dimension"], "3");
  EXPECT_EQ(info["metadata"]["scenario"], "test3d");
  const json adv = c.next("advertise");
  const auto& want = io::live::space_channels();
  ASSERT_EQ(adv["channels"].size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ(adv["channels"][i]["id"], want[i].id);
    EXPECT_EQ(adv["channels"][i]["topic"], want[i].topic);
    EXPECT_EQ(adv["channels"][i]["schemaName"], want[i].schema_name);  // tandem.ToolState3, ...
    EXPECT_EQ(adv["channels"][i]["schema"], want[i].schema);
  }
  EXPECT_EQ(adv["channels"][0]["schemaName"], "tandem.ToolState3");
}

TEST(LiveServer3d, StreamsEveryChannelOfA3dStepAsEncodeStepWritesItAndTheNewPathFromItsStep) {
  Commands cmds;
  const io::live::Path3 planned{{5.0, 0.0, 0.0}, {7.0, 1.5, 2.0}};
  const io::live::Path3 steered{{5.0, 0.0, 0.0}, {7.0, 1.5, 2.0}, {6.0, 1.0, 1.0}};
  tl::LiveServer server(options3(planned), cmds.submit(), quiet_log());
  Client c(server.port());
  c.next("serverInfo");
  c.subscribe_all(c.next("advertise"));
  c.send({{"op", "subscribe"}, {"subscriptions", {{{"id", 1}, {"channelId", 999}}}}});
  c.next("status");  // the subscriptions are taken
  server.set_desired_path(steered, 60);  // step 40 still draws the planned path
  for (const auto& [k, path] : {std::pair{std::int64_t{40}, planned}, std::pair{std::int64_t{60}, steered}}) {
    const core::StepRecord3 r = record3(k, 0.001, 5);
    server.offer(r);
    std::vector<io::live::Message> want;
    io::live::encode_step(r, want, &path);
    ASSERT_EQ(want.size(), 7u);  // every step stream; no /events
    const auto got = next_step(c, want.size());
    for (const io::live::Message& m : want) {
      ASSERT_EQ(got.count(m.channel), 1u) << "channel " << m.channel;
      EXPECT_EQ(got.at(m.channel).first, static_cast<std::uint64_t>(k) * 1'000'000u);
      EXPECT_EQ(got.at(m.channel).second, m.json) << "step " << k << ", channel " << m.channel;
    }
    // The scene's tool is the record's pose, its orientation the attitude quaternion as it is.
    const json scene = json::parse(got.at(io::live::kScene).second);
    const json* tool = nullptr;
    for (const json& e : scene["entities"])
      if (e["id"] == "tool") tool = &e;
    ASSERT_NE(tool, nullptr);
    const json& pose = (*tool)["cubes"][0]["pose"];
    EXPECT_EQ(pose["position"]["z"].get<double>(), r.tool.p_m.z());
    EXPECT_EQ(pose["orientation"]["w"].get<double>(), r.tool.q_wb.w());
    EXPECT_EQ(pose["orientation"]["y"].get<double>(), r.tool.q_wb.y());
  }
  EXPECT_EQ(server.stats()["steps_offered"], 2);
}

TEST(LiveServer3d, EachServerTakesTheStepsOfItsOwnDimensionOnly) {
  Commands cmds;
  tl::LiveServer space(options3({}), cmds.submit(), quiet_log());
  tl::LiveServerOptions plane_opts = options3({});
  plane_opts.dimension = 2;
  tl::LiveServer plane(plane_opts, cmds.submit(), quiet_log());
  io::PartialRecord planar;
  planar.tool = core::VehicleSample{20, 0.02, core::VehicleId::kTool, {5.0, 0.0}, {0.0, 0.0}, 0.0, 0.0};
  space.offer(planar);
  plane.offer(record3(20, 0.001, 2));
  EXPECT_EQ(space.stats()["steps_offered"], 0);
  EXPECT_EQ(plane.stats()["steps_offered"], 0);
  space.offer(record3(20, 0.001, 2));
  plane.offer(planar);
  EXPECT_EQ(space.stats()["steps_offered"], 1);
  EXPECT_EQ(plane.stats()["steps_offered"], 1);
}

TEST(LiveServer3d, ADimensionOtherThanTwoOrThreeIsRefused) {
  Commands cmds;
  tl::LiveServerOptions o = options3({});
  o.dimension = 4;
  try {
    tl::LiveServer server(o, cmds.submit(), quiet_log());
    FAIL() << "dimension 4 taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("dimension = 4"), std::string::npos) << e.what();
  }
}

}  // namespace
