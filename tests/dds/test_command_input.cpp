// Operator input of the ground station without DDS: the line parser (bytes, lengths, bounded quoting, the shared
// limits) and the bounded line reader of the terminal and the command port, the port itself on a real socket.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "command_server.hpp"
#include "commands.hpp"
#include "tandem/core/limits.hpp"
#include "tandem/core/scenario.hpp"

namespace gs = tandem::ground_station;
namespace core = tandem::core;

namespace {

core::CommandLimits paper_limits() { return {}; }  // kinematic base, L = 10 m, T = 1 ms (paper.yaml's)

std::string error_of(const std::string& line, const core::CommandLimits& lim = paper_limits()) {
  return gs::parse_command(line, lim).error;
}

}  // namespace

TEST(CommandLine, NulAndControlBytesAreRefusedByPosition) {
  using namespace std::string_literals;
  EXPECT_EQ(error_of("waypoint 6\0garbage 1 1"s), "control byte 0x00 at column 11: refused");
  EXPECT_FALSE(gs::parse_command("waypoint 6\0garbage 1 1"s).command);
  for (int c = 1; c < 0x20; ++c) {
    if (c == '\t') continue;
    const std::string line = "hold" + std::string(1, static_cast<char>(c));
    char expect[64];
    std::snprintf(expect, sizeof expect, "control byte 0x%02x at column 5: refused", c);
    EXPECT_EQ(error_of(line), expect) << c;
  }
  EXPECT_EQ(error_of("stop\x7f"), "control byte 0x7f at column 5: refused");
  EXPECT_EQ(error_of("waypoint\t7\t2\t5"), "");  // tabs separate words
  EXPECT_TRUE(gs::parse_command("waypoint\t7\t2\t5").command);
}

TEST(CommandLine, LongLinesAndLongWordsAreQuotedBounded) {
  const std::string at_limit = "hold" + std::string(gs::kMaxLineBytes - 4, ' ');
  EXPECT_EQ(error_of(at_limit), "");
  EXPECT_EQ(error_of(at_limit + " "), "line of 4097 bytes: at most 4096");
  EXPECT_EQ(error_of(std::string(1 << 20, 'x')), "line of 1048576 bytes: at most 4096");
  // A long word: quoted to 40 bytes and an ellipsis, wherever it appears.
  const std::string word(3000, '7');
  const std::string q = "'" + std::string(40, '7') + "\u2026'";
  EXPECT_EQ(error_of("waypoint " + word + "x 1 1"), "waypoint: X = " + q + " is not a finite number");
  EXPECT_EQ(error_of("disturb " + word), "disturb: expected AXIS (x|y) and KIND (sin|step|off)");
  EXPECT_EQ(error_of("disturb " + word + " sin"), "disturb: AXIS = " + q + ": must be x or y");
  EXPECT_EQ(error_of("disturb x " + word), "disturb: KIND = " + q + ": must be sin, step or off");
  EXPECT_EQ(error_of(std::string(3000, 'f')), "'" + std::string(40, 'f') + "\u2026': unknown command (try 'help')");
  EXPECT_EQ(gs::bounded_quote(std::string(39, 'a') + "\u00e9\u00e9"), "'" + std::string(39, 'a') + "\u2026'");  // no cut UTF-8
  EXPECT_EQ(gs::bounded_quote("a\x01" "b"), "'a\\x01b'");
}

TEST(CommandLine, NumbersArePrintedBounded) {
  EXPECT_EQ(error_of("waypoint 1 1 1e300"), "waypoint: waypoints[0].duration_s = 1e+300: must be <= 1e+06 s");
  EXPECT_EQ(error_of("waypoint 1 1 1e999"), "waypoint: DURATION = '1e999' is not a finite number");
  EXPECT_EQ(error_of("disturb x sin 0.1 1 0 1e300"), "disturb: disturbance.x.start_s = 1e+300: must be <= 1e+06 s");
}

TEST(CommandLine, TheSharedLimitsApply) {
  const core::CommandLimits lim = paper_limits();
  // The operator's typo: 50 m instead of 0.50 on the 10 m cable.
  EXPECT_EQ(error_of("disturb x step 50"),
            "disturb: disturbance.x.amplitude_m = 50: |A| must be < cable.length_m = 10 m (peak displacement)");
  EXPECT_EQ(error_of("disturb x step 0.50"), "");
  EXPECT_EQ(error_of("disturb y step 9.99"), "");
  EXPECT_NE(error_of("disturb y step -10").find("disturbance.y.amplitude_m = -10"), std::string::npos);
  EXPECT_NE(error_of("disturb x sin 1e5 1 0").find("amplitude_m = 100000"), std::string::npos);
  EXPECT_NE(error_of("disturb x sin 1e300 1 0").find("amplitude_m = 1e+300"), std::string::npos);
  EXPECT_NE(error_of("disturb x sin 0.1 1e12 0").find("angular_frequency_radps = 1e+12: must be <= pi / control_period_s"),
            std::string::npos);
  EXPECT_EQ(error_of("disturb x sin 0.1 3141 0"), "");
  EXPECT_EQ(error_of("disturb x sin 0.1 3142 0"),
            "disturb: disturbance.x.angular_frequency_radps = 3142: must be <= pi / control_period_s = 3141.59 rad/s (Nyquist)");
  EXPECT_EQ(error_of("disturb x off 5"), "");
  EXPECT_EQ(error_of("disturb x off -1"), "disturb: disturbance.x.start_s = -1: must be >= 0 and finite");
  // The dynamic base: forces, bounded by its weight.
  core::CommandLimits dyn = lim;
  dyn.dynamic_base = true;
  dyn.base_weight_n = 39.24;
  EXPECT_EQ(error_of("disturb x step 20", dyn), "");
  EXPECT_EQ(error_of("disturb x step 50", dyn),
            "disturb: disturbance.x.amplitude_n = 50: |A| must be < the base's weight M g = 39.24 N");
  // Waypoints: the same rule as the scenario's and the tool's.
  EXPECT_EQ(error_of("waypoint 1e4 1 1"), "");
  EXPECT_EQ(error_of("waypoint 10000.01 1 1"), "waypoint: waypoints[0].position_m[0] = 10000: |x| must be <= 10000 m");
  EXPECT_EQ(error_of("waypoint 1 1 1 2 2 0.0001"),
            "waypoint: waypoints[1].duration_s = 0.0001: must be >= control_period_s = 0.001 s");
  std::string many = "waypoint";
  for (int i = 0; i < 65; ++i) many += " 1 1 1";
  EXPECT_EQ(error_of(many), "waypoint: 65 waypoints: at most 64 per command");
}

TEST(CommandLine, SameRefusalAsTheScenario) {
  // The operator's "disturb x step 50" is the scenario's base.disturbance.x {kind: step, amplitude_m: 50}.
  core::AxisDisturbance d;
  d.kind = core::DisturbanceKind::kStep;
  d.amplitude = 50.0;
  EXPECT_EQ(error_of("disturb x step 50"),
            "disturb: " + core::check_disturbance(d, "disturbance.x", paper_limits()));
}

namespace {
struct Collected {
  std::vector<std::string> lines, errors;
};
gs::LineReader reader(Collected& c, std::size_t max = gs::kMaxLineBytes) {
  return gs::LineReader([&c](const std::string& l) { c.lines.push_back(l); },
                        [&c](const std::string& e) { c.errors.push_back(e); }, max);
}
}  // namespace

TEST(LineReader, SplitsLinesAcrossChunksAndCrLf) {
  Collected c;
  auto r = reader(c);
  r.feed("ho", 2);
  r.feed("ld\r\nsta", 7);
  r.feed("tus\n\nstop", 9);
  EXPECT_EQ(c.lines, (std::vector<std::string>{"hold", "status", ""}));
  r.finish();
  EXPECT_EQ(c.lines.back(), "stop");
  EXPECT_TRUE(c.errors.empty());
}

TEST(LineReader, LineAtTheLimitPassesOneMoreIsRefused) {
  Collected c;
  auto r = reader(c, 16);
  const std::string ok(16, 'a');
  r.feed((ok + "\n").data(), 17);
  r.feed((ok + "\r\n").data(), 18);
  ASSERT_EQ(c.lines.size(), 2u);
  EXPECT_EQ(c.lines[0], ok);
  EXPECT_EQ(c.lines[1], ok);
  const std::string over(17, 'b');
  r.feed((over + "\n").data(), 18);
  EXPECT_EQ(c.lines.size(), 2u);
  ASSERT_EQ(c.errors.size(), 1u);
  EXPECT_EQ(c.errors[0], "line longer than 16 bytes refused: '" + over + "'");
}

TEST(LineReader, HugeLineWithoutNewlineStaysBoundedAndTheStreamGoesOn) {
  Collected c;
  auto r = reader(c);
  // 256 MiB without a newline, in 64 KiB chunks: one refusal, at most the limit held, then the next line works.
  std::vector<char> chunk(64 * 1024, '9');
  std::size_t max_held = 0;
  for (int i = 0; i < 4096; ++i) {
    r.feed(chunk.data(), chunk.size());
    max_held = std::max(max_held, r.buffered());
  }
  EXPECT_LE(max_held, gs::kMaxLineBytes + 1);
  ASSERT_EQ(c.errors.size(), 1u);
  EXPECT_EQ(c.errors[0], "line longer than 4096 bytes refused (discarded up to its newline): '" + std::string(40, '9') +
                             "\u2026'");
  EXPECT_TRUE(c.lines.empty());
  r.feed("999\nstatus\n", 11);
  EXPECT_EQ(c.lines, std::vector<std::string>{"status"});
  EXPECT_EQ(c.errors.size(), 1u);
}

TEST(CommandPort, LongLineIsRefusedAndTheConnectionStaysUsable) {
  std::mutex mu;
  std::condition_variable cv;
  std::vector<std::string> submitted;
  gs::CommandPort port(0, [&](const std::string& line, const std::function<void(const std::string&)>& reply) {
    {
      std::lock_guard<std::mutex> lk(mu);
      submitted.push_back(line);
    }
    cv.notify_all();
    reply("got " + line);
  });
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<unsigned short>(port.port()));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  std::string received;
  auto read_until = [&](const std::string& what) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (received.find(what) == std::string::npos && std::chrono::steady_clock::now() < end) {
      pollfd p{fd, POLLIN, 0};
      if (::poll(&p, 1, 100) <= 0) continue;
      char buf[4096];
      const ssize_t n = ::read(fd, buf, sizeof buf);
      if (n <= 0) break;
      received.append(buf, static_cast<std::size_t>(n));
    }
    return received.find(what) != std::string::npos;
  };
  // 32 MiB without a newline, then the rest of it and a good line.
  const std::string chunk(1 << 20, '1');
  for (int i = 0; i < 32; ++i) {
    std::size_t off = 0;
    while (off < chunk.size()) {
      const ssize_t n = ::send(fd, chunk.data() + off, chunk.size() - off, MSG_NOSIGNAL);
      ASSERT_GT(n, 0);
      off += static_cast<std::size_t>(n);
    }
  }
  const std::string tail = "\nstatus\n";
  ASSERT_EQ(::send(fd, tail.data(), tail.size(), MSG_NOSIGNAL), static_cast<ssize_t>(tail.size()));
  EXPECT_TRUE(read_until("got status\n")) << received.substr(0, 300);
  EXPECT_NE(received.find("error: line longer than 4096 bytes refused (discarded up to its newline): '" +
                          std::string(40, '1') + "\u2026'\n"),
            std::string::npos)
      << received.substr(0, 300);
  EXPECT_LT(received.size(), 1000u);  // the refusal does not echo the line
  {
    std::lock_guard<std::mutex> lk(mu);
    EXPECT_EQ(submitted, std::vector<std::string>{"status"});
  }
  ::close(fd);
}
