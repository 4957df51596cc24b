#pragma once
// One WebSocket client of the live server (internal; the server's thread only): the handshake with the
// foxglove.websocket.v1 subprotocol, serverInfo and advertise, its subscriptions and client channels, the
// commands it publishes on /command, and a bounded queue of outgoing frames.
#include <array>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <string>

#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include "hub.hpp"
#include "tandem/live/rate.hpp"

namespace tandem::live::detail {

class WsSession : public std::enable_shared_from_this<WsSession> {
 public:
  /// Frames of data (messages, time) a client may have queued before new ones are dropped for it.
  static constexpr std::size_t kMaxQueuedFrames = 512;
  static constexpr std::size_t kMaxQueuedBytes = 4 * 1024 * 1024;

  WsSession(boost::beast::tcp_stream&& stream, Hub& hub, std::shared_ptr<ClientRecord> record);
  ~WsSession();
  /// Completes the handshake of the upgrade request `req`, then sends serverInfo and advertise and reads.
  void run(boost::beast::http::request<boost::beast::http::string_body> req);

  std::uint64_t id() const { return record_->id; }
  /// The client's subscription id on a server channel, or false.
  bool subscription(std::uint16_t channel_id, std::uint32_t* sub_id) const;
  /// Message data on a subscription (dropped and counted when the client's queue is full).
  void send_message(std::uint32_t sub_id, std::uint64_t t_ns, const std::shared_ptr<const std::string>& payload);
  void send_time(std::uint64_t t_ns);
  void send_status(Level level, const std::string& message);
  /// Close (going away); the session ends when the close handshake does.
  void close();

 private:
  struct Frame {
    bool text{false};
    std::array<std::uint8_t, 13> head{};
    std::uint8_t head_len{0};
    std::shared_ptr<const std::string> body;
    std::size_t size() const { return head_len + (body ? body->size() : 0); }
  };
  void on_accept(boost::beast::error_code ec);
  void read();
  void on_read(boost::beast::error_code ec, std::size_t n);
  void on_text(const std::string& text);
  void on_binary(const std::string& bytes);
  void on_command(const std::string& line);
  /// Queues a frame; data frames are dropped (false) when the queue is over its bounds, answers get twice as
  /// much room so that they are not lost behind data.
  bool enqueue(Frame f, bool droppable);
  void write_next();
  void end(const std::string& why);
  /// A status about bad input, at most one a second when a client floods (the rest are counted only).
  void complain(Level level, const std::string& message, double now_s);

  boost::beast::websocket::stream<boost::beast::tcp_stream> ws_;
  boost::beast::flat_buffer buffer_;
  Hub& hub_;
  std::shared_ptr<ClientRecord> record_;
  std::map<std::uint32_t, std::uint16_t> subs_;        // subscription id -> channel id
  std::map<std::uint16_t, std::uint32_t> by_channel_;  // channel id -> subscription id
  std::map<std::uint32_t, ClientChannel> client_channels_;
  std::deque<Frame> out_;
  std::size_t out_bytes_{0};
  bool writing_{false};
  bool open_{false};
  bool closing_{false};
  TokenBucket input_{200.0, 400.0};    // messages a second from the client
  TokenBucket commands_{10.0, 20.0};   // commands a second
  TokenBucket complaints_{1.0, 5.0};   // status answers to bad input
  TokenBucket flood_notices_{1.0, 1.0};  // "more than 200 messages a second", once a second at most
};

/// Seconds on the steady clock.
double now_s();

}  // namespace tandem::live::detail
