// The command port and what a web page can send it: a browser's fetch() or WebSocket to 127.0.0.1:PORT writes an
// HTTP request, whose body a page chooses ("stop\n"). A connection that opens with an HTTP request line, or with
// bytes that are not text (a TLS ClientHello), is closed before anything in it runs, and the refusal is logged.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <mutex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "command_server.hpp"

namespace gs = tandem::ground_station;

namespace {

struct Port {
  std::mutex mu;
  std::vector<std::string> submitted;
  std::vector<std::string> refusals;
  gs::CommandPort port{0,
                       [this](const std::string& line, const std::function<void(const std::string&)>& reply) {
                         {
                           std::lock_guard<std::mutex> lk(mu);
                           submitted.push_back(line);
                         }
                         reply("got " + line);
                       },
                       [this](const std::string& why) {
                         std::lock_guard<std::mutex> lk(mu);
                         refusals.push_back(why);
                       }};
};

int connect_to(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<unsigned short>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (fd >= 0 && ::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

/// Everything the port writes until it closes the connection (true) or 10 s pass (false).
bool read_to_close(int fd, std::string* received) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (std::chrono::steady_clock::now() < end) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 100) <= 0) continue;
    char buf[4096];
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n <= 0) return true;
    received->append(buf, static_cast<std::size_t>(n));
  }
  return false;
}

/// Sends `bytes` on a new connection; what came back before the port closed it (fails if it stays open).
std::string send_and_expect_close(int port, const std::string& bytes) {
  const int fd = connect_to(port);
  EXPECT_GE(fd, 0);
  EXPECT_EQ(::send(fd, bytes.data(), bytes.size(), MSG_NOSIGNAL), static_cast<ssize_t>(bytes.size()));
  std::string received;
  EXPECT_TRUE(read_to_close(fd, &received)) << "the command port kept the connection open: " << received;
  ::close(fd);
  return received;
}

}  // namespace

TEST(CommandPort, AnHttpRequestIsClosedAndNothingInItRuns) {
  Port p;
  // What fetch("http://127.0.0.1:N/", {method: "POST", mode: "no-cors", body: "stop\n"}) writes.
  const std::string post =
      "POST / HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(p.port.port()) +
      "\r\nOrigin: http://evil.example\r\nContent-Type: text/plain;charset=UTF-8\r\nContent-Length: 5\r\n\r\nstop\n";
  const std::string got = send_and_expect_close(p.port.port(), post);
  EXPECT_EQ(got.find("got"), std::string::npos) << got;
  EXPECT_EQ(got.find("error"), std::string::npos) << got;  // not one line of it reached the parser
  // A page's WebSocket to the port: a GET upgrade, the same.
  send_and_expect_close(p.port.port(),
                        "GET /?x HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n\r\nstop\n");
  std::lock_guard<std::mutex> lk(p.mu);
  EXPECT_TRUE(p.submitted.empty()) << p.submitted.front();
  ASSERT_EQ(p.refusals.size(), 2u);
  EXPECT_NE(p.refusals[0].find("HTTP request"), std::string::npos) << p.refusals[0];
  EXPECT_NE(p.refusals[0].find("'POST / HTTP/1.1'"), std::string::npos) << p.refusals[0];
}

TEST(CommandPort, BytesThatAreNotTextAreClosedAndNothingInThemRuns) {
  Port p;
  // The start of a TLS ClientHello (fetch("https://127.0.0.1:N/")), with a newline and a command in its
  // random bytes: refused on its first byte.
  const std::string hello("\x16\x03\x01\x02\x00\x01\x00\x01\xfc\x03\x03\nstop\n", 16);
  send_and_expect_close(p.port.port(), hello);
  std::lock_guard<std::mutex> lk(p.mu);
  EXPECT_TRUE(p.submitted.empty()) << p.submitted.front();
  ASSERT_EQ(p.refusals.size(), 1u);
  EXPECT_NE(p.refusals[0].find("0x16"), std::string::npos) << p.refusals[0];
}

TEST(CommandPort, AnOperatorsLinesStillRun) {
  Port p;
  const int fd = connect_to(p.port.port());
  ASSERT_GE(fd, 0);
  const std::string lines = "status\nstop\n";
  ASSERT_EQ(::send(fd, lines.data(), lines.size(), MSG_NOSIGNAL), static_cast<ssize_t>(lines.size()));
  std::string received;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (received.find("got stop\n") == std::string::npos && std::chrono::steady_clock::now() < end) {
    pollfd q{fd, POLLIN, 0};
    if (::poll(&q, 1, 100) <= 0) continue;
    char buf[4096];
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n <= 0) break;
    received.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  EXPECT_NE(received.find("got status\ngot stop\n"), std::string::npos) << received;
  std::lock_guard<std::mutex> lk(p.mu);
  EXPECT_EQ(p.submitted, (std::vector<std::string>{"status", "stop"}));
  EXPECT_TRUE(p.refusals.empty());
}
