#include "ws_session.hpp"

#include <chrono>

#include <spdlog/logger.h>

namespace tandem::live::detail {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace asio = boost::asio;

namespace {
constexpr std::size_t kMaxSubscriptions = 64;
constexpr std::size_t kMaxClientChannels = 16;
constexpr std::size_t kMaxQuoted = 80;

std::string quoted(const std::string& s) {
  std::string out = "'";
  for (std::size_t i = 0; i < s.size() && i < kMaxQuoted; ++i)
    out += static_cast<unsigned char>(s[i]) < 0x20 ? '?' : s[i];
  return out + (s.size() > kMaxQuoted ? "...'" : "'");
}

const io::live::Channel* channel_by_id(std::uint32_t id) {
  for (const auto& c : io::live::channels())
    if (c.id == id) return &c;
  return nullptr;
}
}  // namespace

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

WsSession::WsSession(beast::tcp_stream&& stream, Hub& hub, std::shared_ptr<ClientRecord> record)
    : ws_(std::move(stream)), hub_(hub), record_(std::move(record)) {}

WsSession::~WsSession() { record_->open = false; }

void WsSession::run(http::request<http::string_body> req) {
  // The WebSocket stream keeps its own time-outs: a dead peer (no pong within 20 s) is closed.
  beast::get_lowest_layer(ws_).expires_never();
  websocket::stream_base::timeout t = websocket::stream_base::timeout::suggested(beast::role_type::server);
  t.idle_timeout = std::chrono::seconds(20);
  t.keep_alive_pings = true;
  ws_.set_option(t);
  ws_.set_option(websocket::stream_base::decorator([](websocket::response_type& res) {
    res.set(http::field::sec_websocket_protocol, kSubprotocol);
    res.set(http::field::server, "tandem-ground-station");
  }));
  ws_.read_message_max(hub_.opts.max_message_bytes);
  ws_.async_accept(req, beast::bind_front_handler(&WsSession::on_accept, shared_from_this()));
}

void WsSession::on_accept(beast::error_code ec) {
  if (ec) {
    hub_.log.warn("live client {} ({}): WebSocket handshake failed: {}", id(), record_->peer, ec.message());
    return;
  }
  open_ = true;
  hub_.sessions.push_back(weak_from_this());
  ++hub_.counters.clients_connected;
  hub_.log.info("live client {} ({}) connected; {}", id(), record_->peer,
                record_->authorized ? "commands accepted" : record_->watch_only);
  enqueue(Frame{true, {}, 0, std::make_shared<const std::string>(hub_.server_info)}, false);
  enqueue(Frame{true, {}, 0, std::make_shared<const std::string>(hub_.advertise)}, false);
  read();
}

void WsSession::read() {
  ws_.async_read(buffer_, beast::bind_front_handler(&WsSession::on_read, shared_from_this()));
}

void WsSession::on_read(beast::error_code ec, std::size_t) {
  if (ec) {
    if (ec == websocket::error::message_too_big) {
      ++hub_.counters.oversized;
      hub_.log.warn("live client {} ({}): message over {} bytes: connection closed (1009)", id(), record_->peer,
                    hub_.opts.max_message_bytes);
    }
    end(ec == websocket::error::closed ? "closed by the client" : ec.message());
    return;
  }
  const double now = now_s();
  const std::string data = beast::buffers_to_string(buffer_.data());
  buffer_.consume(buffer_.size());
  if (!input_.take(now)) {
    ++hub_.counters.rate_limited;
    if (flood_notices_.take(now)) send_status(Level::kWarning, "more than 200 messages a second from this client: dropped");
  } else if (ws_.got_text()) {
    on_text(data);
  } else {
    on_binary(data);
  }
  read();
}

void WsSession::on_text(const std::string& text) {
  const double now = now_s();
  const ClientText m = parse_client_text(text);
  if (const auto* s = std::get_if<Subscribe>(&m)) {
    for (const Subscription& sub : s->items) {
      const io::live::Channel* c = channel_by_id(sub.channel_id);
      std::string why;
      if (!c) why = "no channel " + std::to_string(sub.channel_id);
      else if (subs_.count(sub.id)) why = "subscription id " + std::to_string(sub.id) + " is in use";
      else if (by_channel_.count(c->id)) why = "channel " + std::to_string(c->id) + " is subscribed already";
      else if (subs_.size() >= kMaxSubscriptions) why = "at most " + std::to_string(kMaxSubscriptions) + " subscriptions";
      if (!why.empty()) {
        ++hub_.counters.malformed;
        complain(Level::kError, "subscribe refused: " + why, now);
        continue;
      }
      subs_[sub.id] = c->id;
      by_channel_[c->id] = sub.id;
    }
  } else if (const auto* u = std::get_if<Unsubscribe>(&m)) {
    for (std::uint32_t sid : u->items) {
      const auto it = subs_.find(sid);
      if (it == subs_.end()) {
        complain(Level::kWarning, "unsubscribe: no subscription " + std::to_string(sid), now);
        continue;
      }
      by_channel_.erase(it->second);
      subs_.erase(it);
    }
  } else if (const auto* a = std::get_if<ClientAdvertise>(&m)) {
    for (const ClientChannel& c : a->items) {
      std::string why;
      if (c.encoding != "json") why = "encoding " + quoted(c.encoding) + " is not supported (supportedEncodings: json)";
      else if (c.topic != kCommandTopic) why = "topic " + quoted(c.topic) + ": only /command is taken";
      else if (client_channels_.size() >= kMaxClientChannels && !client_channels_.count(c.id))
        why = "at most " + std::to_string(kMaxClientChannels) + " client channels";
      if (!why.empty()) {
        ++hub_.counters.malformed;
        complain(Level::kError, "advertise of channel " + std::to_string(c.id) + " refused: " + why, now);
        continue;
      }
      client_channels_[c.id] = c;
    }
  } else if (const auto* ua = std::get_if<ClientUnadvertise>(&m)) {
    for (std::uint32_t cid : ua->items) client_channels_.erase(cid);
  } else if (const auto* op = std::get_if<UnknownOp>(&m)) {
    ++hub_.counters.unknown_ops;
    complain(Level::kWarning, "unknown op '" + op->op + "': ignored", now);
  } else if (const auto* bad = std::get_if<Malformed>(&m)) {
    ++hub_.counters.malformed;
    complain(Level::kError, "malformed message: " + bad->why, now);
  }
}

void WsSession::on_binary(const std::string& bytes) {
  const double now = now_s();
  const ClientBinary m = parse_client_binary(bytes);
  if (const auto* op = std::get_if<UnknownOp>(&m)) {
    ++hub_.counters.unknown_ops;
    complain(Level::kWarning, "unsupported " + op->op + ": ignored", now);
    return;
  }
  if (const auto* bad = std::get_if<Malformed>(&m)) {
    ++hub_.counters.malformed;
    complain(Level::kError, "malformed message: " + bad->why, now);
    return;
  }
  const auto& msg = std::get<ClientMessage>(m);
  if (!client_channels_.count(msg.channel_id)) {
    ++hub_.counters.malformed;
    complain(Level::kError, "message on client channel " + std::to_string(msg.channel_id) + ", which is not advertised",
             now);
    return;
  }
  auto line = command_line_of(msg.payload);
  if (const auto* bad = std::get_if<Malformed>(&line)) {
    ++hub_.counters.malformed;
    // A command always gets its answer (not throttled like other bad input).
    send_status(Level::kError, "command refused: " + bad->why);
    return;
  }
  on_command(std::get<std::string>(line));
}

void WsSession::on_command(const std::string& line) {
  ++hub_.counters.commands_received;
  ++record_->commands;
  if (!record_->authorized) {
    ++hub_.counters.commands_unauthorized;
    hub_.log.warn("live client {} ({}): command {} refused ({})", id(), record_->peer, quoted(line),
                  record_->watch_only);
    send_status(Level::kError, record_->watch_only);
    return;
  }
  if (!commands_.take(now_s())) {
    ++hub_.counters.commands_rate_limited;
    send_status(Level::kError, "command refused: more than 10 commands a second from this client");
    return;
  }
  hub_.log.info("live client {} ({}): command {}", id(), record_->peer, quoted(line));
  // The answers come back on any thread (an acknowledgement on a DDS thread): through the outbox.
  std::weak_ptr<Outbox> outbox = hub_.outbox;
  const std::uint64_t client = id();
  hub_.submit(line, [outbox, client](const std::string& text) {
    if (auto o = outbox.lock()) o->push(Note{client, reply_level(text), text});
  });
}

bool WsSession::subscription(std::uint16_t channel_id, std::uint32_t* sub_id) const {
  const auto it = by_channel_.find(channel_id);
  if (it == by_channel_.end()) return false;
  *sub_id = it->second;
  return true;
}

void WsSession::send_message(std::uint32_t sub_id, std::uint64_t t_ns, const std::shared_ptr<const std::string>& payload) {
  Frame f{false, message_header(sub_id, t_ns), 13, payload};
  enqueue(std::move(f), true);
}

void WsSession::send_time(std::uint64_t t_ns) {
  Frame f;
  const TimeFrame t = time_frame(t_ns);
  std::copy(t.begin(), t.end(), f.head.begin());
  f.head_len = static_cast<std::uint8_t>(t.size());
  enqueue(std::move(f), true);
}

void WsSession::send_status(Level level, const std::string& message) {
  enqueue(Frame{true, {}, 0, std::make_shared<const std::string>(status_json(level, message))}, false);
}

void WsSession::complain(Level level, const std::string& message, double now) {
  if (complaints_.take(now)) send_status(level, message);
}

bool WsSession::enqueue(Frame f, bool droppable) {
  if (!open_ || closing_) return false;
  const std::size_t frames = droppable ? kMaxQueuedFrames : 2 * kMaxQueuedFrames;
  const std::size_t bytes = droppable ? kMaxQueuedBytes : 2 * kMaxQueuedBytes;
  if (out_.size() >= frames || out_bytes_ + f.size() > bytes) {
    ++record_->frames_dropped;
    ++hub_.counters.frames_dropped_slow_client;
    return false;
  }
  out_bytes_ += f.size();
  hub_.counters.bytes_queued += f.size();
  out_.push_back(std::move(f));
  if (!writing_) write_next();
  return true;
}

void WsSession::write_next() {
  writing_ = true;
  const Frame& f = out_.front();
  ws_.text(f.text);
  const std::array<asio::const_buffer, 2> bufs{asio::buffer(f.head.data(), f.head_len),
                                               f.body ? asio::buffer(*f.body) : asio::const_buffer{}};
  ws_.async_write(bufs, [self = shared_from_this()](beast::error_code ec, std::size_t) {
    self->writing_ = false;
    self->out_bytes_ -= self->out_.front().size();
    self->out_.pop_front();
    if (ec) {
      self->end(ec.message());
      return;
    }
    ++self->record_->frames_sent;
    if (!self->out_.empty() && !self->closing_) self->write_next();
  });
}

void WsSession::close() {
  if (!open_ || closing_) return;
  closing_ = true;
  ws_.async_close(websocket::close_code::going_away, [self = shared_from_this()](beast::error_code) {});
}

void WsSession::end(const std::string& why) {
  if (!open_) return;
  open_ = false;
  record_->open = false;
  hub_.log.info("live client {} ({}) disconnected: {} ({} frames sent, {} dropped)", id(), record_->peer, why,
                record_->frames_sent.load(), record_->frames_dropped.load());
}

}  // namespace tandem::live::detail
