#pragma once
// The live server's HTTP side (internal; the server's thread only): the page's files, and the upgrade of a
// request to a WebSocket session (subprotocol, client limit, who may command).
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include "hub.hpp"

namespace tandem::live::detail {

/// The page's files, read once from the web folder: only these names are served (no path from a request
/// reaches the file system).
class WebFiles {
 public:
  struct File {
    std::string content_type;
    std::shared_ptr<const std::string> body;
  };
  explicit WebFiles(const std::filesystem::path& dir);
  /// The file for a request path ("/" is index.html), or nullptr.
  const File* find(const std::string& path) const;
  /// "" when every file is there; else what is missing and how to get it.
  const std::string& missing() const { return missing_; }

 private:
  std::map<std::string, File> files_;
  std::string missing_;
};

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(boost::asio::ip::tcp::socket socket, Hub& hub, const WebFiles& files);
  ~HttpSession();
  void run() { read(); }
  /// Closes a connection still sending its request header, to make room for a new one (slowloris).
  void close_slow();

 private:
  using Request = boost::beast::http::request<boost::beast::http::string_body>;
  void read();
  void stop_waiting();
  /// "" when the request's Host names this server and its Origin may connect; else why not (answered 403).
  std::string refusal(const Request& req);
  void log_refusal(const std::string& what);
  void on_read(boost::beast::error_code ec, std::size_t n);
  void serve(const Request& req);
  void upgrade(Request req);
  void respond(unsigned status, const std::string& content_type, std::shared_ptr<const std::string> body,
               bool keep_alive, bool head_only);

  boost::beast::tcp_stream stream_;
  boost::beast::flat_buffer buffer_;
  std::optional<boost::beast::http::request_parser<boost::beast::http::string_body>> parser_;
  Hub& hub_;
  const WebFiles& files_;
  std::string peer_;
  std::string local_address_;  // where the connection came in (a Host may name it)
  bool loopback_{false};
  bool evicted_{false};
  std::optional<std::list<std::weak_ptr<HttpSession>>::iterator> waiting_;  // in hub_.waiting while reading
};

}  // namespace tandem::live::detail
