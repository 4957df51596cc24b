#include "http_session.hpp"

#include <chrono>
#include <fstream>
#include <sstream>

#include <boost/beast/websocket.hpp>
#include <spdlog/logger.h>

#include "ws_session.hpp"

namespace tandem::live::detail {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace asio = boost::asio;
using tcp = asio::ip::tcp;

namespace {

std::string_view sv(beast::string_view s) { return {s.data(), s.size()}; }

constexpr std::uintmax_t kMaxFileBytes = 4 * 1024 * 1024;
/// A request's header must be in within this time of the connection's opening (or of the previous answer on a
/// kept-alive connection): a slow sender holds no slot for long.
constexpr auto kHeaderTimeout = std::chrono::seconds(5);
/// An answer must be taken by the client within this time.
constexpr auto kWriteTimeout = std::chrono::seconds(10);
constexpr std::size_t kMaxQuotedHeader = 80;

/// A header's value in a log line or an answer: bounded, control bytes shown as '?'.
std::string shown(std::string_view v) {
  std::string out(v.substr(0, kMaxQuotedHeader));
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  return "'" + out + (v.size() > kMaxQuotedHeader ? "...'" : "'");
}

struct Known {
  const char* path;
  const char* file;
  const char* type;
};
constexpr Known kFiles[] = {
    {"/", "index.html", "text/html; charset=utf-8"},
    {"/index.html", "index.html", "text/html; charset=utf-8"},
    {"/app.js", "app.js", "text/javascript; charset=utf-8"},
    {"/style.css", "style.css", "text/css; charset=utf-8"},
    {"/uPlot.iife.min.js", "uPlot.iife.min.js", "text/javascript; charset=utf-8"},
    {"/uPlot.min.css", "uPlot.min.css", "text/css; charset=utf-8"},
    // A dimension: 3 run's view (view3d.js), on three.js from npm: its ES module and the core it imports.
    {"/view3d.js", "view3d.js", "text/javascript; charset=utf-8"},
    {"/three.module.js", "three.module.js", "text/javascript; charset=utf-8"},
    {"/three.core.js", "three.core.js", "text/javascript; charset=utf-8"},
};

bool is_loopback(const asio::ip::address& a) {
  if (a.is_loopback()) return true;
  return a.is_v6() && a.to_v6().is_v4_mapped() &&
         asio::ip::make_address_v4(asio::ip::v4_mapped, a.to_v6()).is_loopback();
}

}  // namespace

WebFiles::WebFiles(const std::filesystem::path& dir) {
  std::string missing;
  for (const Known& k : kFiles) {
    const std::filesystem::path p = dir / k.file;
    std::error_code ec;
    const std::uintmax_t size = std::filesystem::file_size(p, ec);
    std::ifstream in(p, std::ios::binary);
    if (dir.empty() || ec || size > kMaxFileBytes || !in) {
      if (missing.find(k.file) == std::string::npos) missing += std::string(missing.empty() ? "" : ", ") + k.file;
      continue;
    }
    std::ostringstream s;
    s << in.rdbuf();
    files_[k.path] = File{k.type, std::make_shared<const std::string>(s.str())};
  }
  if (!missing.empty())
    missing_ = "the live page is not installed in '" + dir.string() + "' (missing " + missing +
               "): the build copies web/page, uPlot and three.js there (uPlot and three from web/node_modules: cd web "
               "&& npm ci --ignore-scripts, then build again), or give --live-web-dir DIR";
}

const WebFiles::File* WebFiles::find(const std::string& path) const {
  const auto it = files_.find(path);
  return it == files_.end() ? nullptr : &it->second;
}

HttpSession::HttpSession(tcp::socket socket, Hub& hub, const WebFiles& files)
    : stream_(std::move(socket)), hub_(hub), files_(files) {
  beast::error_code ec;
  const tcp::endpoint remote = stream_.socket().remote_endpoint(ec);
  if (!ec) {
    loopback_ = is_loopback(remote.address());
    peer_ = remote.address().to_string() + ":" + std::to_string(remote.port());
  } else {
    peer_ = "unknown peer";
  }
  const tcp::endpoint local = stream_.socket().local_endpoint(ec);
  if (!ec) local_address_ = local.address().to_string();
  ++hub_.http_open;
}

HttpSession::~HttpSession() {
  stop_waiting();
  --hub_.http_open;
}

void HttpSession::read() {
  parser_.emplace();
  parser_->header_limit(8 * 1024);  // an over-long request fails the read: the connection is closed
  parser_->body_limit(4 * 1024);
  stream_.expires_after(kHeaderTimeout);
  stop_waiting();
  waiting_ = hub_.waiting.insert(hub_.waiting.end(), weak_from_this());
  http::async_read(stream_, buffer_, *parser_, beast::bind_front_handler(&HttpSession::on_read, shared_from_this()));
}

void HttpSession::stop_waiting() {
  if (!waiting_) return;
  hub_.waiting.erase(*waiting_);
  waiting_.reset();
}

void HttpSession::close_slow() {
  stop_waiting();
  evicted_ = true;
  ++hub_.counters.http_slow_closed;
  log_refusal("connection from " + peer_ + " closed: " + std::to_string(Hub::kMaxWaitingHttp) +
              " connections were still sending their request headers and a new one came");
  beast::error_code ec;
  stream_.socket().close(ec);  // the read in flight ends (operation aborted) and the session with it
}

void HttpSession::log_refusal(const std::string& what) {
  if (!hub_.refusal_log.take(now_s())) return;
  const Counters& c = hub_.counters;
  hub_.log.warn("live server: {} (refused so far: {} for their Host, {} for their Origin, {} slow; logged at most "
                "every 10 s)",
                what, c.http_host_refused.load(), c.http_origin_refused.load(), c.http_slow_closed.load());
}

std::string HttpSession::refusal(const Request& req) {
  const auto host = req.find(http::field::host);
  const std::string_view host_v = host == req.end() ? std::string_view{} : sv(host->value());
  if (!host_names_this_server(host_v, local_address_)) {
    ++hub_.counters.http_host_refused;
    return "Host " + (host == req.end() ? std::string("(none)") : shown(host_v)) +
           " is not this server: a request must be sent to localhost, a loopback address or the address the "
           "server listens on (a DNS name pointed at it is refused: DNS rebinding)";
  }
  const auto origin = req.find(http::field::origin);
  const Origin o = classify_origin(origin != req.end(), origin == req.end() ? "" : sv(origin->value()), host_v,
                                   hub_.opts.allowed_origins);
  if (o == Origin::kForeign) {
    ++hub_.counters.http_origin_refused;
    return "Origin " + shown(sv(origin->value())) +
           " may not use this server: only its own page (http://" + std::string(host_v.substr(0, kMaxQuotedHeader)) +
           ") and the origins of --live-allow-origin may";
  }
  return "";
}

void HttpSession::on_read(beast::error_code ec, std::size_t) {
  stop_waiting();
  if (evicted_) return;
  if (ec == beast::error::timeout) {
    ++hub_.counters.http_slow_closed;
    log_refusal("connection from " + peer_ + " closed: no complete request header within 5 s");
    return;
  }
  if (ec == http::error::end_of_stream) {
    stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
    return;
  }
  if (ec) {
    if (ec == http::error::header_limit || ec == http::error::body_limit) {
      ++hub_.counters.oversized;
      hub_.log.warn("live server: request from {} over its size limit: closed", peer_);
    } else if (ec != beast::error::timeout && ec != asio::error::operation_aborted) {
      ++hub_.counters.malformed;
    }
    return;
  }
  ++hub_.counters.http_requests;
  Request req = parser_->release();
  if (std::string why = refusal(req); !why.empty()) {
    log_refusal("request from " + peer_ + " refused (403): " + why);
    respond(403, "text/plain; charset=utf-8", std::make_shared<const std::string>(why + "\n"), false, false);
    return;
  }
  if (websocket::is_upgrade(req)) {
    upgrade(std::move(req));
    return;
  }
  serve(req);
}

void HttpSession::serve(const Request& req) {
  const bool head = req.method() == http::verb::head;
  const bool keep = req.keep_alive();
  auto text = [](const std::string& s) { return std::make_shared<const std::string>(s + "\n"); };
  if (req.method() != http::verb::get && !head) {
    respond(405, "text/plain; charset=utf-8", text("only GET and HEAD"), false, false);
    return;
  }
  std::string path(req.target());
  if (const auto q = path.find('?'); q != std::string::npos) path.resize(q);
  if (const WebFiles::File* f = files_.find(path)) {
    respond(200, f->content_type, f->body, keep, head);
    return;
  }
  ++hub_.counters.http_not_found;
  const bool page = path == "/" || path == "/index.html";
  respond(404, "text/plain; charset=utf-8",
          text(page && !files_.missing().empty() ? files_.missing() : "not found: " + path.substr(0, 80)), keep, head);
}

void HttpSession::upgrade(Request req) {
  auto refuse = [&](unsigned status, const std::string& why) {
    ++hub_.counters.clients_refused;
    hub_.log.warn("live server: WebSocket from {} refused: {}", peer_, why);
    respond(status, "text/plain; charset=utf-8", std::make_shared<const std::string>(why + "\n"), false, false);
  };
  if (hub_.stopping) return refuse(503, "the run is over");
  if (!offers_subprotocol(sv(req[http::field::sec_websocket_protocol])))
    return refuse(400, std::string("this server speaks the subprotocol ") + kSubprotocol + ": offer it");
  if (hub_.open_sessions() >= hub_.opts.max_clients)
    return refuse(503, "already " + std::to_string(hub_.opts.max_clients) + " live clients");
  // The token (query ?token=... or "Authorization: Bearer ...") lets a client command; the Host and Origin have
  // been checked (refusal()).
  std::string given = query_value(sv(req.target()), "token");
  const std::string_view auth = sv(req[http::field::authorization]);
  if (given.empty() && auth.substr(0, 7) == "Bearer ") given = std::string(auth.substr(7));
  const auto origin = req.find(http::field::origin);
  const Origin o = classify_origin(origin != req.end(), origin == req.end() ? "" : sv(origin->value()),
                                   sv(req[http::field::host]), hub_.opts.allowed_origins);
  const Admission a = admit(loopback_, o, hub_.opts.token, given);
  if (!a.connect) return refuse(401, "wrong token");
  auto record = hub_.new_record(peer_, a.command, a.watch_only);
  std::make_shared<WsSession>(std::move(stream_), hub_, std::move(record))->run(std::move(req));
}

void HttpSession::respond(unsigned status, const std::string& content_type, std::shared_ptr<const std::string> body,
                          bool keep_alive, bool head_only) {
  auto res = std::make_shared<http::response<http::string_body>>(static_cast<http::status>(status), 11);
  res->set(http::field::server, "tandem-ground-station");
  res->set(http::field::content_type, content_type);
  res->set(http::field::cache_control, "no-cache");
  res->keep_alive(keep_alive);
  if (head_only) {
    res->content_length(body->size());
  } else {
    res->body() = *body;
    res->prepare_payload();
  }
  stream_.expires_after(kWriteTimeout);
  http::async_write(stream_, *res, [self = shared_from_this(), res](beast::error_code ec, std::size_t) {
    if (ec) return;
    if (!res->keep_alive()) {
      self->stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
      return;
    }
    self->read();
  });
}

}  // namespace tandem::live::detail
