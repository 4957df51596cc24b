#pragma once
/// @file command_server.hpp
/// Operator input: a line-based TCP command port on 127.0.0.1 (Boost.Asio, its own thread) and the
/// terminal (stdin, polled on its own thread). Each line goes to `submit` with a reply that writes back
/// to where the line came from.
#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>

namespace tandem::ground_station {

using Submit = std::function<void(const std::string& line, const std::function<void(const std::string&)>& reply)>;

/// Why the command port closed a connection without running anything in it (for the station's log).
using Refused = std::function<void(const std::string& why)>;

class CommandPort {
 public:
  /// Listens on 127.0.0.1:port. Throws boost::system::system_error if the port cannot be bound. A connection
  /// that opens with an HTTP request line (a web page's fetch() or WebSocket) or with bytes that are not text
  /// (a TLS ClientHello) is closed before any of its lines runs, and `refused` is told why (any thread).
  CommandPort(int port, Submit submit, Refused refused = {});
  ~CommandPort();
  CommandPort(const CommandPort&) = delete;
  CommandPort& operator=(const CommandPort&) = delete;
  int port() const { return port_; }

 private:
  void accept();
  Submit submit_;
  Refused refused_;
  boost::asio::io_context io_;
  boost::asio::ip::tcp::acceptor acceptor_;
  int port_{0};
  std::thread thread_;
};

class StdinReader {
 public:
  explicit StdinReader(Submit submit);
  ~StdinReader();
  StdinReader(const StdinReader&) = delete;
  StdinReader& operator=(const StdinReader&) = delete;

 private:
  Submit submit_;
  std::mutex out_mu_;
  std::atomic<bool> quit_{false};
  std::thread thread_;
};

}  // namespace tandem::ground_station
