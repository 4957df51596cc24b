#include "command_server.hpp"

#include "commands.hpp"

#include <array>
#include <cctype>
#include <cstdio>
#include <string_view>
#include <deque>
#include <iostream>
#include <mutex>
#include <poll.h>
#include <unistd.h>

#include <boost/asio/write.hpp>
#include <boost/asio/post.hpp>

namespace tandem::ground_station {

namespace asio = boost::asio;
using asio::ip::tcp;

namespace {

/// An HTTP request line, "METHOD SP target SP HTTP/x[.y]": what a web page's fetch() or WebSocket sends first.
bool is_http_request_line(std::string_view line) {
  const auto sp1 = line.find(' ');
  const auto sp2 = sp1 == std::string_view::npos ? sp1 : line.find(' ', sp1 + 1);
  if (sp1 == 0 || sp2 == std::string_view::npos || sp2 == sp1 + 1) return false;
  for (char c : line.substr(0, sp1))  // a method is a token (RFC 9110)
    if (!std::isalnum(static_cast<unsigned char>(c)) && std::string_view("!#$%&'*+-.^_`|~").find(c) == std::string_view::npos)
      return false;
  const std::string_view version = line.substr(sp2 + 1);
  return version.size() >= 6 && version.substr(0, 5) == "HTTP/" && std::isdigit(static_cast<unsigned char>(version[5]));
}

/// A line for the log: bounded, control bytes as '?'.
std::string shown(std::string_view line) {
  std::string out(line.substr(0, 80));
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  return "'" + out + (line.size() > 80 ? "...'" : "'");
}

/// One client connection: reads lines (bounded: an over-long line is refused and skipped, never buffered
/// whole), writes replies in order (replies may come from any thread).
class Connection : public std::enable_shared_from_this<Connection> {
 public:
  Connection(tcp::socket s, Submit& submit, Refused& refused)
      : socket_(std::move(s)),
        submit_(submit),
        refused_(refused),
        lines_([this](const std::string& line) { on_line(line); },
               [this](const std::string& error) { send("error: " + error); }) {}
  void start() {
    send("tandem-ground-station command port; 'help' lists the commands");
    read();
  }
  void send(const std::string& text) {
    auto self = shared_from_this();
    asio::post(socket_.get_executor(), [self, text] {
      const bool idle = self->out_.empty();
      self->out_.push_back(!text.empty() && text.back() == '\n' ? text : text + "\n");
      if (idle) self->write();
    });
  }

 private:
  void on_line(const std::string& line) {
    if (closed_) return;  // the rest of a refused connection's chunk
    const bool first = first_line_;
    first_line_ = false;
    if (first && is_http_request_line(line)) {
      refuse("an HTTP request " + shown(line) + " (a web page's fetch or WebSocket?)");
      return;
    }
    std::weak_ptr<Connection> weak = shared_from_this();
    submit_(line, [weak](const std::string& reply) {
      if (auto c = weak.lock()) c->send(reply);
    });
  }
  void read() {
    auto self = shared_from_this();
    socket_.async_read_some(asio::buffer(chunk_), [self](const boost::system::error_code& ec, std::size_t n) {
      if (ec || self->closed_) return;  // closed
      // Text starts with a printable byte or white space; a TLS ClientHello (0x16) or any other binary
      // protocol does not, and none of it is read as lines.
      const auto b0 = static_cast<unsigned char>(self->chunk_[0]);
      if (self->first_line_ && self->lines_.buffered() == 0 && n > 0 && b0 < 0x20 && b0 != '\t' && b0 != '\r' &&
          b0 != '\n') {
        char hex[8];
        std::snprintf(hex, sizeof hex, "0x%02x", b0);
        self->refuse(std::string("bytes that are not text (the first is ") + hex + ": TLS or another binary protocol)");
        return;
      }
      self->lines_.feed(self->chunk_.data(), n);
      if (!self->closed_) self->read();
    });
  }
  /// Closes the connection before anything in it runs; the station's log says why.
  void refuse(const std::string& what) {
    closed_ = true;
    boost::system::error_code ec;
    const auto remote = socket_.remote_endpoint(ec);
    const std::string peer = ec ? "unknown peer" : remote.address().to_string() + ":" + std::to_string(remote.port());
    if (refused_)
      refused_("command port: connection from " + peer + " closed, nothing in it run: it opened with " + what);
    socket_.shutdown(tcp::socket::shutdown_both, ec);
    socket_.close(ec);
  }
  void write() {
    auto self = shared_from_this();
    asio::async_write(socket_, asio::buffer(out_.front()), [self](const boost::system::error_code& ec, std::size_t) {
      if (ec) return;
      self->out_.pop_front();
      if (!self->out_.empty()) self->write();
    });
  }

  tcp::socket socket_;
  Submit& submit_;
  Refused& refused_;
  bool first_line_{true};
  bool closed_{false};
  std::array<char, 4096> chunk_{};
  LineReader lines_;
  std::deque<std::string> out_;
};

}  // namespace

CommandPort::CommandPort(int port, Submit submit, Refused refused)
    : submit_(std::move(submit)),
      refused_(std::move(refused)),
      acceptor_(io_, tcp::endpoint(asio::ip::make_address("127.0.0.1"), static_cast<unsigned short>(port))) {
  port_ = acceptor_.local_endpoint().port();
  accept();
  thread_ = std::thread([this] { io_.run(); });
}

CommandPort::~CommandPort() {
  io_.stop();
  thread_.join();
}

void CommandPort::accept() {
  acceptor_.async_accept([this](const boost::system::error_code& ec, tcp::socket s) {
    if (!ec) std::make_shared<Connection>(std::move(s), submit_, refused_)->start();
    accept();
  });
}

StdinReader::StdinReader(Submit submit) : submit_(std::move(submit)) {
  thread_ = std::thread([this] {
    // Replies may arrive from DDS threads while another one prints.
    auto reply = [this](const std::string& text) {
      std::lock_guard<std::mutex> lk(out_mu_);
      std::fputs(text.c_str(), stdout);
      if (text.empty() || text.back() != '\n') std::fputc('\n', stdout);
      std::fflush(stdout);
    };
    LineReader lines([&](const std::string& line) { submit_(line, reply); },
                     [&](const std::string& error) { reply("error: " + error); });
    while (!quit_.load()) {
      pollfd p{STDIN_FILENO, POLLIN, 0};
      const int r = poll(&p, 1, 100);
      if (r <= 0) continue;
      char chunk[4096];
      const ssize_t n = ::read(STDIN_FILENO, chunk, sizeof chunk);
      if (n <= 0) {  // end of input: no more commands from the terminal
        lines.finish();
        return;
      }
      lines.feed(chunk, static_cast<std::size_t>(n));
    }
  });
}

StdinReader::~StdinReader() {
  quit_.store(true);
  thread_.join();
}

}  // namespace tandem::ground_station
