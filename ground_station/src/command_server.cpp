#include "command_server.hpp"

#include "commands.hpp"

#include <array>
#include <cstdio>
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

/// One client connection: reads lines (bounded: an over-long line is refused and skipped, never buffered
/// whole), writes replies in order (replies may come from any thread).
class Connection : public std::enable_shared_from_this<Connection> {
 public:
  Connection(tcp::socket s, Submit& submit)
      : socket_(std::move(s)),
        submit_(submit),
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
    std::weak_ptr<Connection> weak = shared_from_this();
    submit_(line, [weak](const std::string& reply) {
      if (auto c = weak.lock()) c->send(reply);
    });
  }
  void read() {
    auto self = shared_from_this();
    socket_.async_read_some(asio::buffer(chunk_), [self](const boost::system::error_code& ec, std::size_t n) {
      if (ec) return;  // closed
      self->lines_.feed(self->chunk_.data(), n);
      self->read();
    });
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
  std::array<char, 4096> chunk_{};
  LineReader lines_;
  std::deque<std::string> out_;
};

}  // namespace

CommandPort::CommandPort(int port, Submit submit)
    : submit_(std::move(submit)),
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
    if (!ec) std::make_shared<Connection>(std::move(s), submit_)->start();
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
