#include "command_server.hpp"

#include <cstdio>
#include <deque>
#include <iostream>
#include <mutex>
#include <poll.h>
#include <unistd.h>

#include <boost/asio/read_until.hpp>
#include <boost/asio/streambuf.hpp>
#include <boost/asio/write.hpp>
#include <boost/asio/post.hpp>

namespace tandem::ground_station {

namespace asio = boost::asio;
using asio::ip::tcp;

namespace {

/// One client connection: reads lines, writes replies in order (replies may come from any thread).
class Connection : public std::enable_shared_from_this<Connection> {
 public:
  Connection(tcp::socket s, Submit& submit) : socket_(std::move(s)), submit_(submit) {}
  void start() {
    send("tandem-ground-station command port; 'help' lists the commands");
    read();
  }
  void send(const std::string& text) {
    auto self = shared_from_this();
    asio::post(socket_.get_executor(), [self, text] {
      const bool idle = self->out_.empty();
      self->out_.push_back(text.back() == '\n' ? text : text + "\n");
      if (idle) self->write();
    });
  }

 private:
  void read() {
    auto self = shared_from_this();
    asio::async_read_until(socket_, in_, '\n', [self](const boost::system::error_code& ec, std::size_t) {
      if (ec) return;  // closed
      std::istream is(&self->in_);
      std::string line;
      std::getline(is, line);
      if (!line.empty() && line.back() == '\r') line.pop_back();
      std::weak_ptr<Connection> weak = self;
      self->submit_(line, [weak](const std::string& reply) {
        if (auto c = weak.lock()) c->send(reply);
      });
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
  asio::streambuf in_;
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
    std::string buf;
    while (!quit_.load()) {
      pollfd p{STDIN_FILENO, POLLIN, 0};
      const int r = poll(&p, 1, 100);
      if (r <= 0) continue;
      char chunk[512];
      const ssize_t n = ::read(STDIN_FILENO, chunk, sizeof chunk);
      if (n <= 0) return;  // end of input: no more commands from the terminal
      buf.append(chunk, static_cast<std::size_t>(n));
      for (std::size_t nl; (nl = buf.find('\n')) != std::string::npos;) {
        const std::string line = buf.substr(0, nl);
        buf.erase(0, nl + 1);
        submit_(line, reply);
      }
    }
  });
}

StdinReader::~StdinReader() {
  quit_.store(true);
  thread_.join();
}

}  // namespace tandem::ground_station
