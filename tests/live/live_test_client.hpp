#pragma once
// What the live server's in-process tests share (test_live_server.cpp, test_live_server3d.cpp): a quiet logger,
// a blocking Foxglove client on Boost.Beast whose reads are bounded in time, the little-endian readers of its
// binary frames, and a Submit that records the lines and answers as the station does.
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>
#include <spdlog/sinks/null_sink.h>
#include <spdlog/spdlog.h>

#include "tandem/live/live_server.hpp"

namespace live_test {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using nlohmann::json;
namespace tl = tandem::live;

inline spdlog::logger& quiet_log() {
  static auto log = std::make_shared<spdlog::logger>("live-test", std::make_shared<spdlog::sinks::null_sink_mt>());
  return *log;
}

/// A Foxglove client for the tests: blocking writes, reads bounded in time (a missing frame fails the test).
struct Client {
  asio::io_context io;
  websocket::stream<tcp::socket> ws{io};
  explicit Client(int port, const std::string& target = "/", int rcvbuf = 0, const std::string& origin = "") {
    tcp::resolver r(io);
    if (rcvbuf > 0) {
      ws.next_layer().open(tcp::v4());
      ws.next_layer().set_option(asio::socket_base::receive_buffer_size(rcvbuf));
    }
    asio::connect(ws.next_layer(), r.resolve("127.0.0.1", std::to_string(port)));
    ws.set_option(websocket::stream_base::decorator([origin](websocket::request_type& req) {
      req.set(http::field::sec_websocket_protocol, "foxglove.websocket.v1");
      if (!origin.empty()) req.set(http::field::origin, origin);
    }));
    ws.read_message_max(16 * 1024 * 1024);
    ws.handshake("127.0.0.1:" + std::to_string(port), target);
  }
  /// The next message: (text?, bytes). Throws when none comes within 10 s (a missing answer fails the test
  /// instead of hanging it: SO_RCVTIMEO does not bound Asio's blocking reads, so the read is asynchronous).
  std::pair<bool, std::string> read() {
    beast::flat_buffer b;
    beast::error_code ec;
    bool done = false;
    ws.async_read(b, [&](beast::error_code e, std::size_t) {
      ec = e;
      done = true;
    });
    io.restart();
    io.run_for(std::chrono::seconds(10));
    if (!done) {
      beast::error_code ignored;
      ws.next_layer().close(ignored);
      io.restart();
      io.run();
      throw std::runtime_error("no message from the live server within 10 s");
    }
    if (ec) throw beast::system_error(ec);
    return {ws.got_text(), beast::buffers_to_string(b.data())};
  }
  /// The next text message whose op is `op` (binary frames and other ops skipped).
  json next(const std::string& op) {
    for (;;) {
      auto [text, data] = read();
      if (!text) continue;
      json j = json::parse(data);
      if (j["op"] == op) return j;
    }
  }
  void send(const json& j) {
    ws.text(true);
    ws.write(asio::buffer(j.dump()));
  }
  void send_binary(const std::string& bytes) {
    ws.binary(true);
    ws.write(asio::buffer(bytes));
  }
  void subscribe_all(const json& advertise) {
    json subs = json::array();
    for (const auto& c : advertise["channels"]) subs.push_back({{"id", c["id"].get<int>() + 100}, {"channelId", c["id"]}});
    send({{"op", "subscribe"}, {"subscriptions", subs}});
  }
  void publish_command(const std::string& payload) {
    send({{"op", "advertise"}, {"channels", {{{"id", 1}, {"topic", "/command"}, {"encoding", "json"}, {"schemaName", "c"}}}}});
    send_binary(std::string("\x01\x01\x00\x00\x00", 5) + payload);
  }
};

inline std::uint32_t u32(const std::string& b, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + i])) << (8 * i);
  return v;
}
inline std::uint64_t u64(const std::string& b, std::size_t at) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(static_cast<unsigned char>(b[at + i])) << (8 * i);
  return v;
}

struct Commands {
  std::mutex mu;
  std::vector<std::string> lines;
  tl::Submit submit() {
    return [this](const std::string& line, const std::function<void(const std::string&)>& reply) {
      {
        std::lock_guard<std::mutex> lk(mu);
        lines.push_back(line);
      }
      // The station answers a refusal at once and an acceptance later, from another thread.
      if (line.rfind("waypoint", 0) == 0) {
        reply("command 1 sent to tandem-tool-uav: " + line);
        std::thread([reply] { reply("ack 1: accepted by tandem-tool-uav at step 40"); }).detach();
      } else {
        reply("error: " + line + ": unknown command (try 'help')");
      }
    };
  }
};

}  // namespace live_test
