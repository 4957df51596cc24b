// The live server in-process, on a port of its own choosing, with Boost.Beast clients: the handshake, what a
// client is sent, subscriptions, commands and their answers, bad input, the page over HTTP, and a stuck client
// that loses frames while another one gets all of its own. No DDS: the commands go to a recording Submit.
#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>
#include <spdlog/sinks/null_sink.h>
#include <spdlog/spdlog.h>

#include "live_test_client.hpp"
#include "tandem/live/live_server.hpp"

namespace {

using namespace live_test;
namespace io = tandem::io;

io::PartialRecord record(std::int64_t k, double dt, int nodes) {
  io::PartialRecord r;
  const double t = static_cast<double>(k) * dt;
  tandem::core::VehicleSample tool{k, t, tandem::core::VehicleId::kTool, {5.0, 1.0}, {0.1, 0.0}, 0.01, 0.0};
  tandem::core::VehicleSample base{k, t, tandem::core::VehicleId::kBase, {0.0, 5.0}, {0.0, 0.0}, 0.0, 0.0};
  tandem::core::CableSample cable;
  cable.step = k;
  cable.t_s = t;
  cable.force_on_base_n = {1.0, -2.0};
  cable.force_on_tool_n = {-1.0, 3.0};
  for (int i = 0; i <= nodes; ++i) cable.nodes_m.emplace_back(5.0 * i / nodes, 5.0 - 4.0 * i / nodes);
  tandem::core::ToolTelemetry tel;
  tel.step = k;
  tel.t_s = t;
  tel.p_desired_m = {5.0, 1.1};
  r.tool = tool;
  r.base = base;
  r.cable = cable;
  r.telemetry = tel;
  return r;
}

tl::LiveServerOptions options() {
  tl::LiveServerOptions o;
  o.port = 0;
  o.control_period_s = 0.001;
  o.metadata = {{"scenario", "test"}};
  return o;
}

TEST(LiveServer, GreetsWithServerInfoAndAdvertisesEveryChannel) {
  Commands cmds;
  tl::LiveServer server(options(), cmds.submit(), quiet_log());
  Client c(server.port());
  EXPECT_EQ(c.ws.next_layer().is_open(), true);
  auto [text, first] = c.read();
  ASSERT_TRUE(text);
  const json info = json::parse(first);
  EXPECT_EQ(info["op"], "serverInfo");  // always first
  EXPECT_EQ(info["capabilities"], json({"clientPublish", "time"}));
  EXPECT_EQ(info["metadata"]["scenario"], "test");
  EXPECT_EQ(info["metadata"]["dimension"], "2");  // the page draws the plane
  const json adv = c.next("advertise");
  ASSERT_EQ(adv["channels"].size(), io::live::channels().size());
  EXPECT_EQ(adv["channels"][0]["schemaName"], "tandem.ToolState");
}

TEST(LiveServer, StreamsSubscribedChannelsWithSimulationTimeAndTheSameJson) {
  Commands cmds;
  tl::LiveServer server(options(), cmds.submit(), quiet_log());
  Client c(server.port());
  c.next("serverInfo");
  c.next("advertise");
  const io::live::Channel* tool = io::live::find_channel("/tool/state");
  ASSERT_NE(tool, nullptr);
  c.send({{"op", "subscribe"}, {"subscriptions", {{{"id", 9}, {"channelId", tool->id}}}}});
  // The subscription is taken before the next offer only once the server has read it: a status about a bad
  // subscription on the same connection comes back after it, in order.
  c.send({{"op", "subscribe"}, {"subscriptions", {{{"id", 10}, {"channelId", 999}}}}});
  EXPECT_NE(c.next("status")["message"].get<std::string>().find("no channel 999"), std::string::npos);
  const io::PartialRecord r = record(40, 0.001, 4);
  server.offer(r);
  std::vector<io::live::Message> want;
  io::live::encode_step(r, want);
  bool message = false, time = false;
  while (!message || !time) {
    auto [text, data] = c.read();
    if (text) continue;
    if (data[0] == 0x02) {
      EXPECT_EQ(u64(data, 1), 40'000'000u);
      time = true;
    } else {
      ASSERT_EQ(data[0], 0x01);
      EXPECT_EQ(u32(data, 1), 9u);
      EXPECT_EQ(u64(data, 5), 40'000'000u);
      EXPECT_EQ(data.substr(13), want[tool->id - 1].json);  // encode_step gives the channels in id order
      message = true;
    }
  }
  const json s = server.stats();
  EXPECT_EQ(s["steps_offered"], 1);
  EXPECT_EQ(s["clients_connected"], 1);
}

TEST(LiveServer, TheSceneDrawsANewDesiredPathFromTheStepItWasSetFor) {
  Commands cmds;
  tl::LiveServerOptions o = options();
  const io::live::Path planned{{5.0, 0.0}, {7.0, 2.0}};
  const io::live::Path steered{{5.0, 0.0}, {7.0, 2.0}, {6.0, 1.0}};
  o.desired_path = planned;
  tl::LiveServer server(o, cmds.submit(), quiet_log());
  Client c(server.port());
  c.next("serverInfo");
  c.next("advertise");
  const io::live::Channel* scene = io::live::find_channel("/scene");
  ASSERT_NE(scene, nullptr);
  c.send({{"op", "subscribe"}, {"subscriptions", {{{"id", 3}, {"channelId", scene->id}}}}});
  c.send({{"op", "subscribe"}, {"subscriptions", {{{"id", 4}, {"channelId", 999}}}}});
  c.next("status");  // the subscription is taken
  // The plan changes at step 60 (a waypoint the tool took then): step 40 still draws the old one.
  server.set_desired_path(steered, 60);
  auto scene_of = [&](std::int64_t k, const io::live::Path& path) {
    const io::PartialRecord r = record(k, 0.001, 4);
    server.offer(r);
    std::vector<io::live::Message> want;
    io::live::encode_step(r, want, &path);
    for (;;) {
      auto [text, data] = c.read();
      if (text || data[0] != 0x01) continue;
      EXPECT_EQ(u32(data, 1), 3u);
      EXPECT_EQ(u64(data, 5), static_cast<std::uint64_t>(k) * 1'000'000u);
      EXPECT_EQ(data.substr(13), want[scene->id - 1].json) << "step " << k;
      return;
    }
  };
  scene_of(40, planned);
  scene_of(60, steered);
}

TEST(LiveServer, OffersOnlyEveryStrideStep) {
  Commands cmds;
  tl::LiveServer server(options(), cmds.submit(), quiet_log());  // 50 Hz at 1 ms: every 20th step
  for (int k = 0; k < 100; ++k) server.offer(record(k, 0.001, 2));
  EXPECT_EQ(server.stats()["steps_offered"], 5);
  EXPECT_EQ(server.stats()["offer_stride_steps"], 20);
}

TEST(LiveServer, CommandsGoToSubmitAndTheirAnswersComeBackAsStatus) {
  Commands cmds;
  tl::LiveServer server(options(), cmds.submit(), quiet_log());
  Client c(server.port());
  c.publish_command(R"({"command": "waypoint 7 2 5"})");
  json s = c.next("status");
  EXPECT_EQ(s["level"], 0);
  EXPECT_EQ(s["message"], "command 1 sent to tandem-tool-uav: waypoint 7 2 5");
  s = c.next("status");
  EXPECT_EQ(s["message"], "ack 1: accepted by tandem-tool-uav at step 40");
  c.publish_command(R"({"command": "fly away"})");
  s = c.next("status");
  EXPECT_EQ(s["level"], 2);
  EXPECT_EQ(s["message"], "error: fly away: unknown command (try 'help')");
  // Not a command object: refused by the server itself, never reaching the station.
  c.publish_command("waypoint 7 2 5");
  s = c.next("status");
  EXPECT_EQ(s["level"], 2);
  EXPECT_NE(s["message"].get<std::string>().find("not JSON"), std::string::npos);
  std::lock_guard<std::mutex> lk(cmds.mu);
  EXPECT_EQ(cmds.lines, (std::vector<std::string>{"waypoint 7 2 5", "fly away"}));
}

TEST(LiveServer, BadInputIsAnsweredCountedAndTheConnectionGoesOn) {
  Commands cmds;
  tl::LiveServer server(options(), cmds.submit(), quiet_log());
  Client c(server.port());
  c.send_binary("");  // empty binary
  EXPECT_NE(c.next("status")["message"].get<std::string>().find("empty binary message"), std::string::npos);
  c.ws.text(true);
  c.ws.write(asio::buffer(std::string("{not json")));
  EXPECT_EQ(c.next("status")["message"], "malformed message: not JSON");
  c.send({{"op", "fetchAsset"}, {"uri", "x"}});
  json s = c.next("status");
  EXPECT_EQ(s["level"], 1);
  EXPECT_EQ(s["message"], "unknown op 'fetchAsset': ignored");
  c.send_binary(std::string("\x01\x07\x00\x00\x00{}", 7));  // a channel never advertised
  EXPECT_NE(c.next("status")["message"].get<std::string>().find("not advertised"), std::string::npos);
  c.send({{"op", "advertise"}, {"channels", {{{"id", 2}, {"topic", "/command"}, {"encoding", "cdr"}}}}});
  EXPECT_NE(c.next("status")["message"].get<std::string>().find("not supported"), std::string::npos);
  const json st = server.stats();
  EXPECT_EQ(st["malformed_messages"], 4);
  EXPECT_EQ(st["unknown_ops"], 1);
}

TEST(LiveServer, AFloodIsDroppedCountedAndAnswered) {
  Commands cmds;
  tl::LiveServer server(options(), cmds.submit(), quiet_log());
  Client c(server.port());
  c.next("advertise");
  // 1000 messages at once: about 400 (the bucket's burst) are read, the rest dropped, and the client is told.
  constexpr int kFlood = 1000;
  for (int i = 0; i < kFlood; ++i) c.send({{"op", "flood"}, {"i", i}});
  for (;;) {
    const json s = c.next("status");
    if (s["message"] == "more than 200 messages a second from this client: dropped") {
      EXPECT_EQ(s["level"], 1);
      break;
    }
  }
  // Every message is either taken (an unknown op) or dropped: counted, one way or the other.
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  json st = server.stats();
  while (st["unknown_ops"].get<int>() + st["rate_limited_messages"].get<int>() < kFlood &&
         std::chrono::steady_clock::now() < end)
    st = server.stats();
  EXPECT_EQ(st["unknown_ops"].get<int>() + st["rate_limited_messages"].get<int>(), kFlood);
  EXPECT_GE(st["rate_limited_messages"].get<int>(), kFlood - 400 - 200) << st.dump();
  EXPECT_LE(st["unknown_ops"].get<int>(), 400 + 200) << st.dump();  // burst + 1 s of refill at most
}

TEST(LiveServer, AnOversizedMessageClosesThatClientOnly) {
  Commands cmds;
  tl::LiveServerOptions o = options();
  o.max_message_bytes = 1024;
  tl::LiveServer server(o, cmds.submit(), quiet_log());
  Client big(server.port()), other(server.port());
  big.next("advertise");
  beast::error_code ec;
  big.ws.text(true);
  big.ws.auto_fragment(false);  // one frame: its header alone tells the server it is too big,
  big.ws.write_buffer_bytes(64 * 1024);  // masked and written in one piece
  // The server closes as soon as it sees the frame's length: this write may fail (broken pipe), the read below
  // gets the close frame all the same.
  big.ws.write(asio::buffer(json{{"op", "subscribe"}, {"pad", std::string(4096, 'x')}}.dump()), ec);
  ASSERT_FALSE(ec) << ec.message();
  for (int i = 0; i < 100 && !ec; ++i) {  // the close frame ends the reads
    try {
      big.read();
    } catch (const beast::system_error& e) {
      ec = e.code();
    }
  }
  // The server closes with 1009 and drops the connection: the client's read ends with its reply to the close
  // failing (broken pipe, reset, or not connected once the server has shut the socket down) or with the close
  // itself.
  EXPECT_TRUE(ec == websocket::error::closed || ec == asio::error::broken_pipe ||
              ec == asio::error::connection_reset || ec == asio::error::not_connected)
      << ec.message();
  EXPECT_EQ(big.ws.reason().code, websocket::close_code::too_big);
  other.publish_command(R"({"command": "fly"})");
  EXPECT_EQ(other.next("status")["level"], 2);  // still served
  EXPECT_EQ(server.stats()["oversized_messages"], 1);
}

TEST(LiveServer, RefusesAClientWithoutTheSubprotocolOrWithAWrongToken) {
  Commands cmds;
  tl::LiveServerOptions o = options();
  o.token = "0123456789abcdef";
  tl::LiveServer server(o, cmds.submit(), quiet_log());
  // The upgrade request by hand: the answer's status is what a client is told.
  auto status_of = [&](const std::string& target, bool subprotocol) {
    asio::io_context io;
    beast::tcp_stream s(io);
    tcp::resolver r(io);
    s.connect(r.resolve("127.0.0.1", std::to_string(server.port())));
    http::request<http::empty_body> req{http::verb::get, target, 11};
    req.set(http::field::host, "127.0.0.1");
    req.set(http::field::connection, "Upgrade");
    req.set(http::field::upgrade, "websocket");
    req.set(http::field::sec_websocket_version, "13");
    req.set(http::field::sec_websocket_key, "dGhlIHNhbXBsZSBub25jZQ==");
    if (subprotocol) req.set(http::field::sec_websocket_protocol, "foxglove.websocket.v1");
    http::write(s, req);
    beast::flat_buffer b;
    http::response_parser<http::empty_body> res;
    res.skip(true);  // the head is enough (a 101 has no body to wait for)
    http::read_header(s, b, res);
    return res.get().result_int();
  };
  EXPECT_EQ(status_of("/", false), 400);
  EXPECT_EQ(status_of("/?token=0123456789abcdeX", true), 401);
  EXPECT_EQ(status_of("/?token=0123456789abcdef", true), 101);
  EXPECT_EQ(server.stats()["clients_refused"], 2);
}

TEST(LiveServer, ServesThePageFilesAndNamesWhatIsMissing) {
  const auto dir = std::filesystem::temp_directory_path() / ("tandem-live-web-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "index.html") << "<!doctype html><title>t</title>";
  std::ofstream(dir / "app.js") << "//";
  std::ofstream(dir / "three.module.js") << "export {};";  // a 3-D run's view: three.js's module
  Commands cmds;
  tl::LiveServerOptions o = options();
  o.web_dir = dir;
  tl::LiveServer server(o, cmds.submit(), quiet_log());
  auto get = [](int port, const std::string& target) {
    asio::io_context io;
    beast::tcp_stream s(io);
    tcp::resolver r(io);
    s.connect(r.resolve("127.0.0.1", std::to_string(port)));
    http::request<http::empty_body> req{http::verb::get, target, 11};
    req.set(http::field::host, "127.0.0.1");
    http::write(s, req);
    beast::flat_buffer b;
    http::response<http::string_body> res;
    http::read(s, b, res);
    return res;
  };
  auto res = get(server.port(), "/");
  EXPECT_EQ(res.result_int(), 200);
  EXPECT_EQ(res.body(), "<!doctype html><title>t</title>");
  EXPECT_EQ(res[http::field::content_type], "text/html; charset=utf-8");
  EXPECT_EQ(get(server.port(), "/app.js?x=1").result_int(), 200);
  EXPECT_EQ(get(server.port(), "/../CMakeLists.txt").result_int(), 404);  // only the page's own names
  EXPECT_EQ(get(server.port(), "/style.css").result_int(), 404);
  res = get(server.port(), "/three.module.js");
  EXPECT_EQ(res.result_int(), 200);
  EXPECT_EQ(res[http::field::content_type], "text/javascript; charset=utf-8");
  EXPECT_EQ(get(server.port(), "/three.webgpu.js").result_int(), 404);  // only the files the page imports
  // Without index.html the page answers why.
  std::filesystem::remove(dir / "index.html");
  tl::LiveServer bare(o, cmds.submit(), quiet_log());
  res = get(bare.port(), "/");
  EXPECT_EQ(res.result_int(), 404);
  EXPECT_NE(res.body().find("missing index.html"), std::string::npos) << res.body();
  EXPECT_NE(res.body().find("npm ci"), std::string::npos) << res.body();
  std::filesystem::remove_all(dir);
}

TEST(LiveServer, AStuckClientLosesFramesWhileAReadingOneGetsAllOfItsOwn) {
  Commands cmds;
  tl::LiveServerOptions o = options();
  o.rate_hz = 1000.0;  // a step every tick: the stuck client's buffers fill in well under a second
  tl::LiveServer server(o, cmds.submit(), quiet_log());
  Client stuck(server.port(), "/", 4096);
  stuck.subscribe_all(stuck.next("advertise"));
  Client reader(server.port());
  const io::live::Channel* tool = io::live::find_channel("/tool/state");
  reader.next("advertise");
  reader.send({{"op", "subscribe"}, {"subscriptions", {{{"id", 1}, {"channelId", tool->id}}}}});
  reader.send({{"op", "subscribe"}, {"subscriptions", {{{"id", 2}, {"channelId", 999}}}}});
  reader.next("status");  // its subscription is in
  std::atomic<bool> stop{false};
  std::atomic<long> received{0};
  std::thread t([&] {
    beast::error_code ec;
    while (!stop) {
      beast::flat_buffer b;
      reader.ws.read(b, ec);
      if (ec) return;
      if (!reader.ws.got_text() && static_cast<const char*>(b.data().data())[0] == 0x01) ++received;
    }
  });
  // The recorder's side: steps offered at 1 kHz of wall time (its pace, not a synchronisation), until the stuck
  // client has lost frames, for at most 20 s.
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  std::int64_t k = 0;
  while (server.stats()["frames_dropped_slow_clients"] == 0 && std::chrono::steady_clock::now() < end) {
    for (int i = 0; i < 10; ++i) server.offer(record(k++, 0.001, 256));
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const json s = server.stats();
  EXPECT_GT(s["frames_dropped_slow_clients"].get<long>(), 0);
  for (const auto& c : s["clients"]) {
    if (c["id"] == 2) {
      EXPECT_EQ(c["frames_dropped"], 0) << c.dump();  // the reader
    } else if (c["id"] == 1) {
      EXPECT_GT(c["frames_dropped"].get<long>(), 0) << c.dump();
    }
  }
  stop = true;
  reader.ws.next_layer().shutdown(tcp::socket::shutdown_both);
  t.join();
  EXPECT_GT(received.load(), 0);
}

}  // namespace

// ---- Who may watch and who may command (docs/ARCHITECTURE.md, "Live server", "Security") ----

namespace {

struct Answer {
  int status{0};  // 0: the connection closed without an answer
  std::string body;
};

/// One request written by hand (any Host, any Origin, an upgrade or not); its answer, read for at most 10 s.
Answer raw_request(int port, const std::string& target, const std::string& host, const std::string& origin,
                   bool upgrade, const std::string& token_header = "") {
  asio::io_context io;
  beast::tcp_stream s(io);
  tcp::resolver r(io);
  s.connect(r.resolve("127.0.0.1", std::to_string(port)));
  http::request<http::empty_body> req{http::verb::get, target, 11};
  if (!host.empty()) req.set(http::field::host, host);
  if (!origin.empty()) req.set(http::field::origin, origin);
  if (!token_header.empty()) req.set(http::field::authorization, "Bearer " + token_header);
  if (upgrade) {
    req.set(http::field::connection, "Upgrade");
    req.set(http::field::upgrade, "websocket");
    req.set(http::field::sec_websocket_version, "13");
    req.set(http::field::sec_websocket_key, "dGhlIHNhbXBsZSBub25jZQ==");
    req.set(http::field::sec_websocket_protocol, "foxglove.websocket.v1");
  }
  s.expires_after(std::chrono::seconds(10));
  http::write(s, req);
  beast::flat_buffer b;
  http::response_parser<http::string_body> res;
  beast::error_code ec;
  http::read_header(s, b, res, ec);
  if (ec) return {};
  Answer a{static_cast<int>(res.get().result_int()), ""};
  if (a.status != 101 && !res.is_done()) {
    http::read(s, b, res, ec);
    a.body = res.get().body();
  }
  return a;
}

/// A client whose handshake carries an Origin (as a browser's page does).
struct PageClient : Client {
  PageClient(int port, const std::string& origin, const std::string& target = "/") : Client(port, target, 0, origin) {}
};

}  // namespace

TEST(LiveServer, AForeignHostIsRefusedWith403ForThePageAndTheWebSocket) {
  Commands cmds;
  tl::LiveServer server(options(), cmds.submit(), quiet_log());
  const int port = server.port();
  const std::string p = ":" + std::to_string(port);
  // DNS rebinding: a name of the attacker's that now resolves to 127.0.0.1.
  Answer a = raw_request(port, "/", "evil.example" + p, "", true);
  EXPECT_EQ(a.status, 403);
  EXPECT_NE(a.body.find("Host 'evil.example" + p + "'"), std::string::npos) << a.body;
  EXPECT_EQ(raw_request(port, "/", "evil.example" + p, "", false).status, 403);  // GET / too
  EXPECT_EQ(raw_request(port, "/app.js", "evil.example", "", false).status, 403);
  EXPECT_EQ(raw_request(port, "/", "", "", true).status, 403);  // no Host at all
  // This server's own names.
  for (const std::string& host : {"127.0.0.1" + p, "localhost" + p, "LocalHost" + p, "[::1]" + p})
    EXPECT_EQ(raw_request(port, "/", host, "", true).status, 101) << host;
  EXPECT_EQ(server.stats()["http_host_refused"], 4);
  {
    std::lock_guard<std::mutex> lk(cmds.mu);
    EXPECT_TRUE(cmds.lines.empty());
  }
}

TEST(LiveServer, AForeignOriginIsRefusedWith403AndTheServersOwnIsTaken) {
  Commands cmds;
  tl::LiveServer server(options(), cmds.submit(), quiet_log());
  const int port = server.port();
  const std::string host = "127.0.0.1:" + std::to_string(port);
  Answer a = raw_request(port, "/", host, "http://evil.example", true);
  EXPECT_EQ(a.status, 403);
  EXPECT_NE(a.body.find("Origin 'http://evil.example'"), std::string::npos) << a.body;
  EXPECT_EQ(raw_request(port, "/", host, "http://evil.example", false).status, 403);
  EXPECT_EQ(raw_request(port, "/", host, "null", true).status, 403);  // a sandboxed frame, a file:// page
  // Another page on this machine (another port) is not this server's.
  EXPECT_EQ(raw_request(port, "/", host, "http://127.0.0.1:1", true).status, 403);
  EXPECT_EQ(raw_request(port, "/", host, "http://" + host, true).status, 101);  // the page this server served
  EXPECT_EQ(raw_request(port, "/", host, "", true).status, 101);                // a native client (no Origin)
  EXPECT_EQ(server.stats()["http_origin_refused"], 4);
}

TEST(LiveServer, AForeignPageCannotCommandEvenWhenItsHandshakeGetsThrough) {
  // The four lines a page's console could run: its commands must never reach the station.
  Commands cmds;
  tl::LiveServer server(options(), cmds.submit(), quiet_log());
  Answer a = raw_request(server.port(), "/", "127.0.0.1:" + std::to_string(server.port()), "http://evil.example", true);
  ASSERT_NE(a.status, 101);
  std::lock_guard<std::mutex> lk(cmds.mu);
  EXPECT_TRUE(cmds.lines.empty());
}

TEST(LiveServer, WithATokenEveryClientNeedsItToCommandLoopbackToo) {
  Commands cmds;
  tl::LiveServerOptions o = options();
  o.token = "0123456789abcdef";
  tl::LiveServer server(o, cmds.submit(), quiet_log());
  Client watcher(server.port());  // on loopback, no token
  watcher.publish_command(R"({"command": "stop"})");
  const json s = watcher.next("status");
  EXPECT_EQ(s["level"], 2);
  const std::string m = s["message"];
  EXPECT_EQ(m.rfind("watch only: ", 0), 0u) << m;
  EXPECT_NE(m.find("?token="), std::string::npos) << m;
  EXPECT_NE(m.find("--live-token-file"), std::string::npos) << m;
  Client commander(server.port(), "/?token=0123456789abcdef");
  commander.publish_command(R"({"command": "fly"})");
  EXPECT_EQ(commander.next("status")["message"], "error: fly: unknown command (try 'help')");
  {
    std::lock_guard<std::mutex> lk(cmds.mu);
    EXPECT_EQ(cmds.lines, std::vector<std::string>{"fly"});
  }
  EXPECT_EQ(server.stats()["commands_unauthorized"], 1);
}

TEST(LiveServer, SlowHeadersDoNotLockOutNewViewers) {
  Commands cmds;
  tl::LiveServer server(options(), cmds.submit(), quiet_log());
  const int port = server.port();
  // 64 connections that each send part of a request header and then nothing (slowloris).
  asio::io_context io;
  std::vector<std::unique_ptr<tcp::socket>> slow;
  tcp::resolver r(io);
  const auto where = r.resolve("127.0.0.1", std::to_string(port));
  for (int i = 0; i < 64; ++i) {
    auto s = std::make_unique<tcp::socket>(io);
    asio::connect(*s, where);
    asio::write(*s, asio::buffer(std::string("GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: ")));
    slow.push_back(std::move(s));
  }
  // New requests are served while they are held open: 28 plain GETs and a WebSocket viewer.
  const std::string host = "127.0.0.1:" + std::to_string(port);
  int served = 0;
  for (int i = 0; i < 28; ++i) served += raw_request(port, "/style.css", host, "", false).status == 404;
  EXPECT_EQ(served, 28);
  Client viewer(port);
  EXPECT_EQ(viewer.next("serverInfo")["op"], "serverInfo");
}

TEST(LiveServer, ARateBelowOneHertzIsRefusedAndAnswersNeverWaitForTheRate) {
  Commands cmds;
  tl::LiveServerOptions o = options();
  o.rate_hz = 0.5;
  try {
    tl::LiveServer server(o, cmds.submit(), quiet_log());
    ADD_FAILURE() << "--live-rate-hz 0.5 was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--live-rate-hz"), std::string::npos) << e.what();
  }
  // At the lowest rate the tick, which delivers answers, events and notices, still comes every 10 ms at most
  // (it came every 1 / (2 rate): 500 s at 0.001 Hz).
  o.rate_hz = 1.0;
  tl::LiveServer server(o, cmds.submit(), quiet_log());
  EXPECT_LE(server.stats()["tick_period_ms"].get<double>(), 10.0);
  Client c(server.port());
  c.publish_command(R"({"command": "fly"})");
  EXPECT_EQ(c.next("status")["message"], "error: fly: unknown command (try 'help')");
}

TEST(LiveServer, AnAllowedOriginWatchesAndOnlyTheServersOwnPageCommandsWithoutAToken) {
  Commands cmds;
  tl::LiveServerOptions o = options();
  o.allowed_origins = {"https://app.foxglove.dev"};
  tl::LiveServer server(o, cmds.submit(), quiet_log());
  const std::string own = "http://127.0.0.1:" + std::to_string(server.port());
  PageClient foxglove(server.port(), "https://app.foxglove.dev");
  EXPECT_EQ(foxglove.next("serverInfo")["op"], "serverInfo");  // it may watch
  foxglove.publish_command(R"({"command": "stop"})");
  const json s = foxglove.next("status");
  EXPECT_EQ(s["level"], 2);
  EXPECT_NE(s["message"].get<std::string>().find("watch only: "), std::string::npos) << s.dump();
  EXPECT_NE(s["message"].get<std::string>().find("--live-token-file"), std::string::npos) << s.dump();
  PageClient page(server.port(), own);  // the page this server served
  page.publish_command(R"({"command": "fly"})");
  EXPECT_EQ(page.next("status")["message"], "error: fly: unknown command (try 'help')");
  std::lock_guard<std::mutex> lk(cmds.mu);
  EXPECT_EQ(cmds.lines, std::vector<std::string>{"fly"});
}
