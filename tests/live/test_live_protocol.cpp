// The live server's pure parts: the Foxglove protocol's frames and client messages, the rates, the hand-off.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include <nlohmann/json.hpp>

#include "tandem/live/protocol.hpp"
#include "tandem/live/rate.hpp"
#include "tandem/live/step_handoff.hpp"

namespace tl = tandem::live;
using nlohmann::json;

TEST(LiveProtocol, ServerInfoHasTheCapabilitiesAndEncodings) {
  const json j = json::parse(tl::server_info_json({"gs", {{"scenario", "paper"}}, "s1"}));
  EXPECT_EQ(j["op"], "serverInfo");
  EXPECT_EQ(j["capabilities"], json({"clientPublish", "time"}));
  EXPECT_EQ(j["supportedEncodings"], json({"json"}));
  EXPECT_EQ(j["metadata"]["scenario"], "paper");
  EXPECT_EQ(j["sessionId"], "s1");
}

TEST(LiveProtocol, AdvertiseListsEveryChannelWithItsSchema) {
  const auto& channels = tandem::io::live::channels();
  const json j = json::parse(tl::advertise_json(channels));
  ASSERT_EQ(j["channels"].size(), channels.size());
  for (std::size_t i = 0; i < channels.size(); ++i) {
    EXPECT_EQ(j["channels"][i]["id"], channels[i].id);
    EXPECT_EQ(j["channels"][i]["topic"], channels[i].topic);
    EXPECT_EQ(j["channels"][i]["encoding"], "json");
    EXPECT_EQ(j["channels"][i]["schema"], channels[i].schema);
    EXPECT_EQ(json::parse(j["channels"][i]["schema"].get<std::string>())["type"], "object");
  }
}

TEST(LiveProtocol, BinaryFramesAreLittleEndian) {
  const tl::MessageHeader h = tl::message_header(0x04030201u, 0x0c0b0a0908070605ull);
  const tl::MessageHeader want{0x01, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
  EXPECT_EQ(h, want);
  const tl::TimeFrame t = tl::time_frame(1'500'000'000ull);  // 0x59682F00
  const tl::TimeFrame want_t{0x02, 0x00, 0x2F, 0x68, 0x59, 0, 0, 0, 0};
  EXPECT_EQ(t, want_t);
}

TEST(LiveProtocol, ParsesSubscribeUnsubscribeAndClientChannels) {
  auto s = std::get<tl::Subscribe>(tl::parse_client_text(
      R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":3},{"id":7,"channelId":1}]})"));
  ASSERT_EQ(s.items.size(), 2u);
  EXPECT_EQ(s.items[1].id, 7u);
  EXPECT_EQ(s.items[1].channel_id, 1u);
  auto u = std::get<tl::Unsubscribe>(tl::parse_client_text(R"({"op":"unsubscribe","subscriptionIds":[0,7]})"));
  EXPECT_EQ(u.items, (std::vector<std::uint32_t>{0, 7}));
  auto a = std::get<tl::ClientAdvertise>(tl::parse_client_text(
      R"({"op":"advertise","channels":[{"id":1,"topic":"/command","encoding":"json","schemaName":"c"}]})"));
  ASSERT_EQ(a.items.size(), 1u);
  EXPECT_EQ(a.items[0].topic, "/command");
  auto ua = std::get<tl::ClientUnadvertise>(tl::parse_client_text(R"({"op":"unadvertise","channelIds":[1]})"));
  EXPECT_EQ(ua.items, (std::vector<std::uint32_t>{1}));
}

TEST(LiveProtocol, MalformedMessagesNameWhatIsWrong) {
  auto why = [](const std::string& text) {
    const auto m = tl::parse_client_text(text);
    return std::holds_alternative<tl::Malformed>(m) ? std::get<tl::Malformed>(m).why : std::string("(parsed)");
  };
  EXPECT_EQ(why("{nope"), "not JSON");
  EXPECT_EQ(why("[1]"), "not a JSON object");
  EXPECT_EQ(why(R"({"subscriptions":[]})"), "no \"op\" string");
  EXPECT_EQ(why(R"({"op":"subscribe"})"), "subscribe: subscriptions: must be an array");
  EXPECT_EQ(why(R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})"),
            "subscribe: subscriptions[0].id: must be in 0..4294967295");
  EXPECT_EQ(why(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":"x"}]})"),
            "subscribe: subscriptions[0].channelId: must be an integer");
  EXPECT_EQ(why(R"({"op":"subscribe","subscriptions":[{"id":4294967296,"channelId":1}]})"),
            "subscribe: subscriptions[0].id: must be in 0..4294967295");
  EXPECT_EQ(why(R"({"op":"unsubscribe","subscriptionIds":[1.5]})"),
            "unsubscribe: subscriptionIds[0]: must be an integer in 0..4294967295");
  EXPECT_EQ(why(R"({"op":"advertise","channels":[{"id":1,"topic":"/command"}]})"),
            "advertise: channels[0].encoding: must be a string");
  // Each op names itself, its field and the element (the four ops are read by one template).
  EXPECT_EQ(why(R"({"op":"subscribe","subscriptions":[1]})"), "subscribe: subscriptions[0]: must be an object");
  EXPECT_EQ(why(R"({"op":"advertise","channels":{}})"), "advertise: channels: must be an array");
  EXPECT_EQ(why(R"({"op":"advertise","channels":[{"id":1,"topic":"/command","encoding":"json"},"x"]})"),
            "advertise: channels[1]: must be an object");
  EXPECT_EQ(why(R"({"op":"unadvertise"})"), "unadvertise: channelIds: must be an array");
  const auto op = std::get<tl::UnknownOp>(tl::parse_client_text(R"({"op":"getParameters"})"));
  EXPECT_EQ(op.op, "getParameters");
}

TEST(LiveProtocol, ClientMessageDataAndTheCommandInIt) {
  const std::string frame = std::string("\x01\x05\x00\x00\x00", 5) + R"({"command":"waypoint 7 2 5"})";
  const auto m = std::get<tl::ClientMessage>(tl::parse_client_binary(frame));
  EXPECT_EQ(m.channel_id, 5u);
  EXPECT_EQ(std::get<std::string>(tl::command_line_of(m.payload)), "waypoint 7 2 5");
  EXPECT_TRUE(std::holds_alternative<tl::Malformed>(tl::parse_client_binary(std::string("\x01\x05", 2))));
  EXPECT_TRUE(std::holds_alternative<tl::Malformed>(tl::parse_client_binary("")));
  EXPECT_EQ(std::get<tl::UnknownOp>(tl::parse_client_binary(std::string("\x02\0\0\0\0", 5))).op, "binary opcode 0x02");
  for (const char* bad : {"waypoint 7 2 5", "[]", R"({"command":7})", R"({"cmd":"stop"})"})
    EXPECT_TRUE(std::holds_alternative<tl::Malformed>(tl::command_line_of(bad))) << bad;
}

TEST(LiveProtocol, RepliesOfTheStationBecomeStatusLevels) {
  EXPECT_EQ(tl::reply_level("error: fly: unknown command (try 'help')"), tl::Level::kError);
  EXPECT_EQ(tl::reply_level("ack 3: refused by tandem-tool-uav at step 12: out of reach"), tl::Level::kError);
  EXPECT_EQ(tl::reply_level("ack 3: accepted by tandem-tool-uav at step 12"), tl::Level::kInfo);
  EXPECT_EQ(tl::reply_level("command 3 sent to tandem-tool-uav: waypoint (7, 2) in 5 s"), tl::Level::kInfo);
}

TEST(LiveProtocol, QuerySubprotocolAndAdmission) {
  EXPECT_EQ(tl::query_value("/?token=abc%2Bd&x=1", "token"), "abc+d");
  EXPECT_EQ(tl::query_value("/?x=1&token=t", "token"), "t");
  EXPECT_EQ(tl::query_value("/?tokens=t", "token"), "");
  EXPECT_EQ(tl::query_value("/", "token"), "");
  EXPECT_TRUE(tl::offers_subprotocol("foo, foxglove.websocket.v1"));
  EXPECT_FALSE(tl::offers_subprotocol("foxglove.websocket.v2"));
  EXPECT_FALSE(tl::offers_subprotocol(""));
  EXPECT_TRUE(tl::same_secret("0123456789abcdef", "0123456789abcdef"));
  EXPECT_FALSE(tl::same_secret("0123456789abcdef", "0123456789abcdeg"));
  EXPECT_FALSE(tl::same_secret("0123456789abcdef", "0123456789abcde"));
  // A wrong token is refused outright; the right one commands. With a token no one else commands, loopback or not;
  // without one, loopback clients whose Origin is absent or the server's own do.
  using O = tl::Origin;
  EXPECT_TRUE(tl::admit(true, O::kNone, "", "").command);
  EXPECT_TRUE(tl::admit(true, O::kOwn, "", "").command);
  EXPECT_TRUE(tl::admit(false, O::kNone, "", "").connect);
  EXPECT_FALSE(tl::admit(false, O::kNone, "", "").command);
  EXPECT_EQ(tl::admit(false, O::kNone, "", "").watch_only.rfind("watch only: ", 0), 0u);
  const tl::Admission allowed = tl::admit(true, O::kAllowed, "", "");
  EXPECT_TRUE(allowed.connect);
  EXPECT_FALSE(allowed.command);
  EXPECT_NE(allowed.watch_only.find("--live-allow-origin"), std::string::npos) << allowed.watch_only;
  EXPECT_FALSE(tl::admit(true, O::kForeign, "", "").connect);
  for (bool loopback : {true, false}) {
    const tl::Admission a = tl::admit(loopback, O::kNone, "secret-token-123", "");
    EXPECT_TRUE(a.connect);
    EXPECT_FALSE(a.command) << loopback;
    EXPECT_NE(a.watch_only.find("?token="), std::string::npos) << a.watch_only;
  }
  EXPECT_TRUE(tl::admit(false, O::kNone, "secret-token-123", "secret-token-123").command);
  EXPECT_TRUE(tl::admit(true, O::kAllowed, "secret-token-123", "secret-token-123").command);
  EXPECT_FALSE(tl::admit(false, O::kNone, "secret-token-123", "secret-token-124").connect);
  EXPECT_FALSE(tl::admit(true, O::kNone, "secret-token-123", "wrong").connect);
  EXPECT_FALSE(tl::admit(true, O::kNone, "", "a-token-for-a-server-without-one").connect);
}

TEST(LiveProtocol, HostAndOriginNameThisServerOrNot) {
  EXPECT_TRUE(tl::host_names_this_server("127.0.0.1:8765", "127.0.0.1"));
  EXPECT_TRUE(tl::host_names_this_server("localhost:8765", "127.0.0.1"));
  EXPECT_TRUE(tl::host_names_this_server("LOCALHOST", "127.0.0.1"));
  EXPECT_TRUE(tl::host_names_this_server("[::1]:8765", "127.0.0.1"));
  EXPECT_TRUE(tl::host_names_this_server("127.0.0.1:9000", "127.0.0.1"));   // a tunnel's own port
  EXPECT_TRUE(tl::host_names_this_server("192.168.1.5:8765", "192.168.1.5"));  // the bind address
  EXPECT_TRUE(tl::host_names_this_server("192.168.1.5:8765", "::ffff:192.168.1.5"));
  EXPECT_FALSE(tl::host_names_this_server("192.168.1.6:8765", "192.168.1.5"));
  EXPECT_FALSE(tl::host_names_this_server("evil.example:8765", "127.0.0.1"));  // DNS rebinding
  EXPECT_FALSE(tl::host_names_this_server("localhost.evil.example", "127.0.0.1"));
  EXPECT_FALSE(tl::host_names_this_server("", "127.0.0.1"));
  EXPECT_FALSE(tl::host_names_this_server("[::1", "127.0.0.1"));
  EXPECT_FALSE(tl::host_names_this_server("[::1]x", "127.0.0.1"));
  const std::vector<std::string> allowed{"https://app.foxglove.dev"};
  using O = tl::Origin;
  EXPECT_EQ(tl::classify_origin(false, "", "127.0.0.1:8765", allowed), O::kNone);
  EXPECT_EQ(tl::classify_origin(true, "http://127.0.0.1:8765", "127.0.0.1:8765", allowed), O::kOwn);
  EXPECT_EQ(tl::classify_origin(true, "HTTP://LocalHost:8765", "localhost:8765", allowed), O::kOwn);
  EXPECT_EQ(tl::classify_origin(true, "https://app.foxglove.dev", "127.0.0.1:8765", allowed), O::kAllowed);
  EXPECT_EQ(tl::classify_origin(true, "http://localhost:8765", "127.0.0.1:8765", allowed), O::kForeign);
  EXPECT_EQ(tl::classify_origin(true, "http://127.0.0.1:3000", "127.0.0.1:8765", allowed), O::kForeign);
  EXPECT_EQ(tl::classify_origin(true, "null", "127.0.0.1:8765", allowed), O::kForeign);
  EXPECT_EQ(tl::classify_origin(true, "", "127.0.0.1:8765", allowed), O::kForeign);
  EXPECT_EQ(tl::check_allowed_origin("https://app.foxglove.dev"), "");
  EXPECT_EQ(tl::check_allowed_origin("http://10.0.0.2:3000"), "");
  EXPECT_NE(tl::check_allowed_origin("https://app.foxglove.dev/"), "");
  EXPECT_NE(tl::check_allowed_origin("app.foxglove.dev"), "");
  EXPECT_NE(tl::check_allowed_origin("ftp://x"), "");
  EXPECT_NE(tl::check_allowed_origin("https://"), "");
}

TEST(LiveRate, OfferStrideKeepsOffersAtMostTheRateApartInSimulationTime) {
  EXPECT_EQ(tl::offer_stride(50.0, 0.001), 20);
  EXPECT_EQ(tl::offer_stride(30.0, 0.001), 34);  // 33.3 steps: every 34th, 29.4 Hz
  EXPECT_EQ(tl::offer_stride(50.0, 0.02), 1);
  EXPECT_EQ(tl::offer_stride(1000.0, 0.0001), 10);
}

TEST(LiveRate, TokenBucketCapsAFastSourceAndPassesOneAtTheRate) {
  // A source 10x faster than the rate for 10 s: at most rate * T + burst pass, and no fewer than rate * T - 1.
  tl::TokenBucket fast(50.0, 2.0);
  int passed = 0;
  for (int i = 0; i < 5000; ++i) passed += fast.take(i * 0.002);
  EXPECT_LE(passed, 50 * 10 + 2);
  EXPECT_GE(passed, 50 * 10 - 1);
  // A source at the rate with jitter of +-40 % of its period loses nothing.
  tl::TokenBucket paced(50.0, 2.0);
  int kept = 0;
  for (int i = 0; i < 500; ++i) kept += paced.take(i * 0.02 + ((i % 2) ? 0.008 : -0.008));
  EXPECT_EQ(kept, 500);
}

TEST(LiveHandoff, RingRefusesWhenFullAndKeepsOrder) {
  tl::SpscRing<int> ring(3);
  EXPECT_TRUE(ring.try_push(1));
  EXPECT_TRUE(ring.try_push(2));
  EXPECT_TRUE(ring.try_push(3));
  EXPECT_FALSE(ring.try_push(4));
  int v = 0;
  ASSERT_TRUE(ring.try_pop(v));
  EXPECT_EQ(v, 1);
  EXPECT_TRUE(ring.try_push(5));
  for (int want : {2, 3, 5}) {
    ASSERT_TRUE(ring.try_pop(v));
    EXPECT_EQ(v, want);
  }
  EXPECT_FALSE(ring.try_pop(v));
}

TEST(LiveHandoff, TwoThreadsSeeEveryValueOnceInOrder) {
  // The producer retries a refused push (the recorder would count it dropped instead): every value must arrive
  // once, in order, whole, however the two threads interleave.
  tl::SpscRing<std::vector<int>> ring(8);
  constexpr int kValues = 20000;
  std::atomic<bool> done{false};
  std::thread producer([&] {
    std::vector<int> v(4);
    for (int i = 0; i < kValues; ++i) {
      v.assign(4, i);
      while (!ring.try_push(v)) std::this_thread::yield();
    }
    done = true;
  });
  std::vector<int> got, v;
  for (;;) {
    const bool finished = done.load();
    while (ring.try_pop(v)) {
      ASSERT_EQ(v.size(), 4u);
      ASSERT_EQ(v[0], v[3]);
      got.push_back(v[0]);
    }
    if (finished) break;
    std::this_thread::yield();
  }
  producer.join();
  ASSERT_EQ(got.size(), static_cast<std::size_t>(kValues));
  for (int i = 0; i < kValues; ++i) ASSERT_EQ(got[static_cast<std::size_t>(i)], i);
}
