// The live server: its thread, the acceptor, the tick that streams what the recorder handed over, and the
// counters. The sessions are in http_session.cpp and ws_session.cpp.
#include "tandem/live/live_server.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <memory>
#include <thread>
#include <tuple>
#include <unistd.h>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>

#include "http_session.hpp"
#include "tandem/core/dimension.hpp"
#include "tandem/live/rate.hpp"
#include "step_feed.hpp"
#include "ws_session.hpp"

namespace tandem::live {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;

namespace {

/// Steps the hand-off holds: about a quarter of a second of offers in a fast lockstep run.
constexpr std::size_t kHandoffSteps = 64;
/// HTTP connections at once (upgraded ones not counted): at most Hub::kMaxWaitingHttp still sending their
/// header, the rest answering; beyond this a new connection is closed unanswered.
constexpr std::size_t kMaxHttp = 128;
/// The tick's longest period: answers, events and notices wait for a tick, never for the rate.
constexpr long long kMaxTickUs = 10'000;
/// Sessions still closing this long after the end are cut.
constexpr auto kCloseGrace = std::chrono::milliseconds(1000);

void check(const LiveServerOptions& o) {
  if (!(o.rate_hz >= kMinRateHz && o.rate_hz <= kMaxRateHz))
    throw std::invalid_argument("--live-rate-hz = " + std::to_string(o.rate_hz) + ": must be in [1, 1000]");
  for (const std::string& origin : o.allowed_origins)
    if (std::string why = check_allowed_origin(origin); !why.empty())
      throw std::invalid_argument("--live-allow-origin = '" + origin + "': " + why);
  if (!(o.control_period_s > 0.0 && std::isfinite(o.control_period_s)))
    throw std::invalid_argument("live server: control period must be > 0");
  if (o.port < 0 || o.port > 65535) throw std::invalid_argument("--live-port = " + std::to_string(o.port) + ": must be 0..65535");
  if (o.dimension != 2 && o.dimension != 3)
    throw std::invalid_argument("live server: dimension = " + std::to_string(o.dimension) + ": must be 2 or 3");
}

/// The feed of the run's dimension (the one place the server turns it into a type), drawing the options' desired
/// path of that dimension until set_desired_path().
std::unique_ptr<detail::Feed> make_feed(const LiveServerOptions& o) {
  return core::with_dimension(o.dimension, [&](auto d) -> std::unique_ptr<detail::Feed> {
    using Path = typename io::live::ChannelTable<decltype(d)>::Path;
    return std::make_unique<detail::FeedOf<decltype(d)>>(kHandoffSteps,
                                                         std::get<const Path&>(std::tie(o.desired_path, o.desired_path3)));
  });
}

}  // namespace

struct LiveServer::Impl {
  Impl(LiveServerOptions o, Submit s, spdlog::logger& l)
      : hub(std::move(o), std::move(s), l),
        files(hub.opts.web_dir),
        feed(make_feed(hub.opts)),
        stride(offer_stride(hub.opts.rate_hz, hub.opts.control_period_s)),
        // Two ticks per message period (a step offered at the rate finds a tick before the next one comes), and
        // at least one every 10 ms: a command's answer waits for a tick, and must not wait for a slow rate.
        tick_period(std::chrono::microseconds(
            std::clamp<long long>(std::llround(0.5e6 / hub.opts.rate_hz), 1000, kMaxTickUs))),
        acceptor(io),
        tick(io) {
    for (std::size_t i = 0; i <= feed->channels().size(); ++i) buckets.emplace_back(hub.opts.rate_hz, 2.0);
  }

  void start_accept() {
    acceptor.async_accept([this](boost::system::error_code ec, tcp::socket s) {
      if (hub.stopping) return;
      if (!ec) {
        // Slowloris: the oldest connection still sending its header makes room for the new one, so that a fresh
        // request is served while many slow ones are held open (each of them is cut after 5 s anyway).
        while (hub.waiting.size() >= detail::Hub::kMaxWaitingHttp) {
          if (auto oldest = hub.waiting.front().lock()) oldest->close_slow();
          else hub.waiting.pop_front();
        }
        if (hub.http_open >= kMaxHttp) {
          ++hub.counters.clients_refused;  // too many connections at once: closed unanswered
        } else {
          std::make_shared<detail::HttpSession>(std::move(s), hub, files)->run();
        }
      }
      start_accept();
    });
  }

  void arm_tick() {
    tick.expires_after(tick_period);
    tick.async_wait([this](boost::system::error_code ec) {
      if (ec || hub.stopping) return;
      on_tick();
      arm_tick();
    });
  }

  template <class F>
  void for_each_session(F&& f) {
    for (const auto& w : hub.sessions)
      if (auto s = w.lock()) f(*s);
  }

  void broadcast(const io::live::Message& m) {
    std::shared_ptr<const std::string> payload;
    for_each_session([&](detail::WsSession& s) {
      std::uint32_t sub = 0;
      if (!s.subscription(m.channel, &sub)) return;
      if (!payload) payload = std::make_shared<const std::string>(m.json);
      s.send_message(sub, m.t_ns, payload);
      ++hub.counters.messages_sent;
    });
  }

  void deliver_outbox() {
    hub.outbox->drain(items);
    for (auto& item : items) {
      if (feed->take_path(item)) continue;
      if (const auto* n = std::get_if<detail::Note>(&item)) {
        for_each_session([&](detail::WsSession& s) {
          if (n->client == 0 || s.id() == n->client) s.send_status(n->level, n->text);
        });
        continue;
      }
      const auto& e = std::get<io::live::Event>(item);
      try {
        broadcast(io::live::encode_event(e));
        ++hub.counters.events_sent;
      } catch (const std::exception& ex) {
        hub.log.warn("live server: event not sent: {}", ex.what());
      }
      if (e.kind == "alarm" || e.kind == "alarm_cleared") {
        const Level level = e.kind == "alarm" ? Level::kError : Level::kInfo;
        for_each_session([&](detail::WsSession& s) { s.send_status(level, e.text); });
      }
    }
    items.clear();
  }

  /// Streams the newest step of the feed handed over since the last tick (the older ones are decimated).
  void stream(double now) {
    const bool got = feed->take_newest(hub.counters);
    if (got && !hub.sessions.empty()) {
      msgs.clear();
      feed->encode(msgs);
      ++hub.counters.steps_streamed;
      for (const io::live::Message& m : msgs) {
        if (m.channel < buckets.size() && buckets[m.channel].take(now)) broadcast(m);
        else ++hub.counters.messages_decimated;
      }
    } else if (got) {
      ++hub.counters.steps_decimated;
    }
  }

  void on_tick() {
    hub.open_sessions();  // forget the closed ones
    deliver_outbox();
    const double now = detail::now_s();
    stream(now);
    if (have_time.load(std::memory_order_acquire)) {
      const std::uint64_t t = newest_t_ns.load(std::memory_order_relaxed);
      if (t != last_time_sent) {
        last_time_sent = t;
        for_each_session([&](detail::WsSession& s) { s.send_time(t); });
      }
    }
  }

  /// On the server's thread: stop accepting, close every session, end the thread once they are closed (or
  /// after the grace period).
  void shut_down() {
    on_tick();  // the last steps, time and notices ("run complete")
    hub.stopping = true;
    boost::system::error_code ec;
    acceptor.close(ec);
    tick.cancel();
    for_each_session([](detail::WsSession& s) { s.close(); });
    deadline = std::chrono::steady_clock::now() + kCloseGrace;
    wait_closed();
  }
  void wait_closed() {
    if (hub.open_sessions() == 0 || std::chrono::steady_clock::now() >= deadline) {
      io.stop();
      return;
    }
    tick.expires_after(std::chrono::milliseconds(10));
    tick.async_wait([this](boost::system::error_code) { wait_closed(); });
  }

  /// The recorder thread's side of a step's hand-off (stride, the newest time, the ring). A step of the other
  /// dimension than the run's has no feed here: ignored.
  template <class D>
  void offer(const typename io::live::ChannelTable<D>::Record& r) {
    auto* f = dynamic_cast<detail::FeedOf<D>*>(feed.get());
    if (!f) return;
    const std::int64_t step = detail::step_of(r);
    if (step < 0) return;
    newest_t_ns.store(io::live::t_ns_of(detail::time_of(r)), std::memory_order_relaxed);
    have_time.store(true, std::memory_order_release);
    if (step % stride != 0) return;
    ++hub.counters.steps_offered;
    if (!f->ring.try_push(r)) ++hub.counters.steps_dropped_handoff;
  }

  detail::Hub hub;
  detail::WebFiles files;
  std::unique_ptr<detail::Feed> feed;  // the steps of the run's dimension
  const std::int64_t stride;
  const std::chrono::microseconds tick_period;
  int port{0};
  std::atomic<std::uint64_t> newest_t_ns{0};
  std::atomic<bool> have_time{false};
  // The server's thread only:
  std::vector<TokenBucket> buckets;  // by channel id
  std::vector<io::live::Message> msgs;
  std::deque<detail::Outbox::Item> items;
  std::uint64_t last_time_sent{~std::uint64_t{0}};
  std::chrono::steady_clock::time_point deadline;
  // Last: destroyed first, with the sessions its handlers own, while the hub they refer to is still there.
  asio::io_context io;
  tcp::acceptor acceptor;
  asio::steady_timer tick;
  std::thread thread;
};

LiveServer::LiveServer(LiveServerOptions opts, Submit submit, spdlog::logger& log) {
  check(opts);
  impl_ = std::make_unique<Impl>(std::move(opts), std::move(submit), log);
  Impl& m = *impl_;
  const std::string where = m.hub.opts.bind + ":" + std::to_string(m.hub.opts.port);
  boost::system::error_code ec;
  const asio::ip::address addr = asio::ip::make_address(m.hub.opts.bind, ec);
  if (ec) throw std::invalid_argument("--live-bind = '" + m.hub.opts.bind + "': not an IP address");
  const tcp::endpoint ep(addr, static_cast<unsigned short>(m.hub.opts.port));
  m.acceptor.open(ep.protocol(), ec);
  if (!ec) m.acceptor.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) m.acceptor.bind(ep, ec);
  if (!ec) m.acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) throw std::runtime_error("cannot listen on " + where + ": " + ec.message());
  m.port = m.acceptor.local_endpoint().port();
  ServerInfo info{"tandem-ground-station", m.hub.opts.metadata, ""};
  info.metadata["rate_hz"] = std::to_string(m.hub.opts.rate_hz);
  info.metadata["dimension"] = std::to_string(m.hub.opts.dimension);  // the page draws a 3-D run in 3-D
  info.session_id = std::to_string(std::chrono::system_clock::now().time_since_epoch().count()) + "-" +
                    std::to_string(::getpid());
  m.hub.server_info = server_info_json(info);
  m.hub.advertise = advertise_json(m.feed->channels());
  if (!m.files.missing().empty()) log.warn("live server: {}", m.files.missing());
  m.start_accept();
  m.arm_tick();
  m.thread = std::thread([&m] {
    for (;;) {
      try {
        m.io.run();
        return;
      } catch (const std::exception& e) {
        m.hub.log.error("live server: {}", e.what());  // one handler failed; the others go on
      }
    }
  });
}

LiveServer::~LiveServer() {
  asio::post(impl_->io, [m = impl_.get()] { m->shut_down(); });
  impl_->thread.join();
}

int LiveServer::port() const { return impl_->port; }

void LiveServer::offer(const io::PartialRecord& r) { impl_->offer<core::Planar>(r); }

void LiveServer::offer(const core::StepRecord3& r) { impl_->offer<core::Spatial>(r); }

void LiveServer::event(const io::live::Event& e) { impl_->hub.outbox->push(e); }

void LiveServer::notice(int level, const std::string& text) {
  impl_->hub.outbox->push(detail::Note{0, static_cast<Level>(std::clamp(level, 0, 2)), text});
}

void LiveServer::set_desired_path(io::live::Path path, std::int64_t from_step) {
  impl_->hub.outbox->push(detail::PathUpdate{std::move(path), from_step});
}

void LiveServer::set_desired_path(io::live::Path3 path, std::int64_t from_step) {
  impl_->hub.outbox->push(detail::PathUpdate3{std::move(path), from_step});
}

nlohmann::json LiveServer::stats() const {
  const detail::Hub& h = impl_->hub;
  const detail::Counters& c = h.counters;
  nlohmann::json clients = nlohmann::json::array();
  {
    std::lock_guard<std::mutex> lk(h.records_mu);
    for (const auto& r : h.records)
      clients.push_back({{"id", r->id}, {"peer", r->peer}, {"commands_allowed", r->authorized},
                         {"frames_sent", r->frames_sent.load()}, {"frames_dropped", r->frames_dropped.load()},
                         {"commands", r->commands.load()}});
  }
  return {{"bind", h.opts.bind}, {"port", port()}, {"rate_hz", h.opts.rate_hz},
          {"allowed_origins", h.opts.allowed_origins}, {"token", !h.opts.token.empty()}, {"offer_stride_steps", impl_->stride},
          {"clients_connected", c.clients_connected.load()}, {"clients_refused", c.clients_refused.load()},
          {"steps_offered", c.steps_offered.load()}, {"steps_dropped_handoff", c.steps_dropped_handoff.load()},
          {"steps_streamed", c.steps_streamed.load()}, {"steps_decimated", c.steps_decimated.load()},
          {"messages_sent", c.messages_sent.load()}, {"messages_decimated", c.messages_decimated.load()},
          {"events_sent", c.events_sent.load()},
          {"frames_dropped_slow_clients", c.frames_dropped_slow_client.load()}, {"bytes_queued", c.bytes_queued.load()},
          {"malformed_messages", c.malformed.load()}, {"unknown_ops", c.unknown_ops.load()},
          {"oversized_messages", c.oversized.load()}, {"rate_limited_messages", c.rate_limited.load()},
          {"commands_received", c.commands_received.load()}, {"commands_unauthorized", c.commands_unauthorized.load()},
          {"commands_rate_limited", c.commands_rate_limited.load()}, {"http_requests", c.http_requests.load()},
          {"http_not_found", c.http_not_found.load()}, {"http_host_refused", c.http_host_refused.load()},
          {"http_origin_refused", c.http_origin_refused.load()}, {"http_slow_closed", c.http_slow_closed.load()},
          {"tick_period_ms", std::chrono::duration<double, std::milli>(impl_->tick_period).count()},
          {"outbox_dropped", h.outbox->dropped()},
          {"clients", clients}};
}

}  // namespace tandem::live
