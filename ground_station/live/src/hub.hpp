#pragma once
// What the live server's sessions share (internal): options, counters, the serialised serverInfo and
// advertise, the open WebSocket sessions and the outbox that carries answers and events from other threads to
// the server's thread. Everything but the counters, the outbox and the client records is touched by the
// server's thread only.
#include <atomic>
#include <cstdint>
#include <deque>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <variant>
#include <vector>

#include "tandem/live/live_server.hpp"
#include "tandem/live/protocol.hpp"
#include "tandem/live/rate.hpp"

namespace tandem::live::detail {

struct Counters {
  std::atomic<std::uint64_t> steps_offered{0}, steps_dropped_handoff{0}, steps_streamed{0}, steps_decimated{0};
  std::atomic<std::uint64_t> messages_sent{0}, messages_decimated{0}, frames_dropped_slow_client{0}, bytes_queued{0};
  std::atomic<std::uint64_t> clients_connected{0}, clients_refused{0};
  std::atomic<std::uint64_t> malformed{0}, unknown_ops{0}, oversized{0}, rate_limited{0};
  std::atomic<std::uint64_t> commands_received{0}, commands_unauthorized{0}, commands_rate_limited{0};
  std::atomic<std::uint64_t> http_requests{0}, http_not_found{0}, outbox_dropped{0};
  std::atomic<std::uint64_t> http_host_refused{0}, http_origin_refused{0}, http_slow_closed{0};
  std::atomic<std::uint64_t> events_sent{0};
};

/// One WebSocket client in summary.json: shared by its session and the server's list.
struct ClientRecord {
  std::uint64_t id{0};
  std::string peer;
  bool authorized{false};
  std::string watch_only;  ///< why it may not command ("watch only: ..."), when it may not
  std::atomic<std::uint64_t> frames_sent{0}, frames_dropped{0}, commands{0};
  std::atomic<bool> open{true};
};

/// An answer to one client (client != 0) or a notice to all (client == 0).
struct Note {
  std::uint64_t client{0};
  Level level{Level::kInfo};
  std::string text;
};

/// A new desired path for the scene, drawn from step from_step on (Path: io::live::Path or io::live::Path3).
template <class Path>
struct BasicPathUpdate {
  Path path;
  std::int64_t from_step{0};
};
using PathUpdate = BasicPathUpdate<io::live::Path>;
using PathUpdate3 = BasicPathUpdate<io::live::Path3>;

/// Bounded, from any thread to the server's thread (drained at each tick). A full outbox drops (counted).
class Outbox {
 public:
  using Item = std::variant<Note, io::live::Event, PathUpdate, PathUpdate3>;
  explicit Outbox(std::size_t capacity) : capacity_(capacity) {}
  bool push(Item item) {
    std::lock_guard<std::mutex> lk(mu_);
    if (q_.size() >= capacity_) {
      ++dropped_;
      return false;
    }
    q_.push_back(std::move(item));
    return true;
  }
  void drain(std::deque<Item>& out) {
    std::lock_guard<std::mutex> lk(mu_);
    out.swap(q_);
    q_.clear();
  }
  std::uint64_t dropped() const {
    std::lock_guard<std::mutex> lk(mu_);
    return dropped_;
  }

 private:
  mutable std::mutex mu_;
  std::deque<Item> q_;
  std::size_t capacity_;
  std::uint64_t dropped_{0};
};

class WsSession;
class HttpSession;

struct Hub {
  Hub(LiveServerOptions o, Submit s, spdlog::logger& l)
      : opts(std::move(o)), submit(std::move(s)), log(l), outbox(std::make_shared<Outbox>(1024)) {}
  const LiveServerOptions opts;
  const Submit submit;
  spdlog::logger& log;
  Counters counters;
  std::string server_info;  // serverInfo JSON, sent first to every client
  std::string advertise;    // advertise JSON of every channel
  std::shared_ptr<Outbox> outbox;
  std::uint64_t next_client_id{0};
  bool stopping{false};
  std::size_t http_open{0};  // HTTP connections not upgraded (server thread)
  std::vector<std::weak_ptr<WsSession>> sessions;  // open WebSocket sessions (server thread)
  /// HTTP connections still sending a request's header, oldest first (server thread): at most
  /// kMaxWaitingHttp; a new connection beyond that closes the oldest (slowloris).
  std::list<std::weak_ptr<HttpSession>> waiting;
  static constexpr std::size_t kMaxWaitingHttp = 64;
  /// Refusals of requests (Host, Origin, slow headers) are logged at most every 10 s (burst 3), with a count:
  /// an attack is not one log line per request (server thread).
  TokenBucket refusal_log{0.1, 3.0};

  std::size_t open_sessions() {
    std::erase_if(sessions, [](const std::weak_ptr<WsSession>& w) { return w.expired(); });
    return sessions.size();
  }

  /// A new client's record (kept for summary.json: the last kMaxRecords).
  std::shared_ptr<ClientRecord> new_record(const std::string& peer, bool authorized, std::string watch_only) {
    auto r = std::make_shared<ClientRecord>();
    r->id = ++next_client_id;
    r->peer = peer;
    r->authorized = authorized;
    r->watch_only = std::move(watch_only);
    std::lock_guard<std::mutex> lk(records_mu);
    records.push_back(r);
    if (records.size() > kMaxRecords) records.pop_front();
    return r;
  }
  static constexpr std::size_t kMaxRecords = 64;
  mutable std::mutex records_mu;
  std::deque<std::shared_ptr<ClientRecord>> records;
};

}  // namespace tandem::live::detail
