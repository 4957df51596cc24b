// The ground station's command bookkeeping (summary.json "commands"): the acknowledgement and the note that a
// command was published arrive on different threads in either order, and neither may lose the other.
#include <gtest/gtest.h>

#include "command_log.hpp"

namespace gs = tandem::ground_station;

namespace {
const nlohmann::json kAck = {{"accepted", true}, {"reason", ""}, {"by", "tandem-tool-uav"}, {"step", 12}, {"t_s", 0.012}};
}

TEST(CommandLog, AckBeforeSentIsKept) {
  gs::CommandLog log;
  log.open(1);
  ASSERT_TRUE(log.acked(1, kAck));  // the responder was faster than the publishing thread
  log.sent(1, "hold", 11, true);
  const nlohmann::json j = log.to_json();
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(j[0].value("command", ""), "hold");
  EXPECT_EQ(j[0].value("published", false), true);
  ASSERT_TRUE(j[0].contains("ack")) << j.dump();
  EXPECT_EQ(j[0]["ack"], kAck);
}

TEST(CommandLog, AckAfterSentIsKept) {
  gs::CommandLog log;
  log.open(7);
  log.sent(7, "disturb x off", 3, true);
  ASSERT_TRUE(log.acked(7, kAck));
  const nlohmann::json j = log.to_json();
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(j[0]["id"], 7);
  EXPECT_EQ(j[0]["sent_at_step"], 3);
  EXPECT_EQ(j[0]["ack"], kAck);
}

TEST(CommandLog, UnknownAckIsRefusedAndCommandsComeInIdOrder) {
  gs::CommandLog log;
  EXPECT_FALSE(log.acked(5, kAck));
  for (std::uint64_t id : {3u, 1u, 2u}) {
    log.open(id);
    log.sent(id, "hold", 0, false);
  }
  const nlohmann::json j = log.to_json();
  ASSERT_EQ(j.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(j[i]["id"], i + 1);
    EXPECT_FALSE(j[i].contains("ack"));
  }
}

// Many commands with the two writers interleaved in every order the threads allow: every ack is counted.
TEST(CommandLog, EveryAckOfManyCommandsIsCounted) {
  gs::CommandLog log;
  const int n = 400;
  for (int i = 1; i <= n; ++i) {
    const auto id = static_cast<std::uint64_t>(i);
    log.open(id);
    if (i % 3 == 0) {
      log.acked(id, kAck);
      log.sent(id, "hold", i, true);
    } else {
      log.sent(id, "hold", i, true);
      log.acked(id, kAck);
    }
  }
  int acks = 0;
  for (const auto& c : log.to_json()) acks += c.contains("ack") ? 1 : 0;
  EXPECT_EQ(acks, n);
}
