// tandem-catenary run as a subprocess: JSON lines in, one JSON line out per input line, flushed.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tandem/core/cable.hpp"
#include "tandem/core/catenary.hpp"

namespace {

using nlohmann::json;
using tandem::core::CatenaryParams;
using tandem::core::Vec2;
using tandem::core::Vec3;

const std::string kBinary = std::string(TANDEM_BIN_DIR) + "/tandem-catenary";
constexpr int kReadTimeoutMs = 10000;

// A child process with its stdin and stdout connected to pipes (stderr to a third pipe).
class Child {
 public:
  explicit Child(const std::vector<std::string>& args) {
    ::signal(SIGPIPE, SIG_IGN);  // a dead child must fail the test, not kill it
    int in[2], out[2], err[2];
    if (::pipe(in) != 0 || ::pipe(out) != 0 || ::pipe(err) != 0) return;
    pid_ = ::fork();
    if (pid_ == 0) {
      ::dup2(in[0], 0);
      ::dup2(out[1], 1);
      ::dup2(err[1], 2);
      for (int fd : {in[0], in[1], out[0], out[1], err[0], err[1]}) ::close(fd);
      std::vector<char*> argv;
      argv.push_back(const_cast<char*>(kBinary.c_str()));
      for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      ::execv(kBinary.c_str(), argv.data());
      ::_exit(127);
    }
    ::close(in[0]);
    ::close(out[1]);
    ::close(err[1]);
    in_ = in[1];
    out_ = out[0];
    err_ = err[0];
  }
  ~Child() {
    close_stdin();
    if (pid_ > 0 && !waited_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    if (out_ >= 0) ::close(out_);
    if (err_ >= 0) ::close(err_);
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  bool started() const { return pid_ > 0 && in_ >= 0; }

  bool send(const std::string& text) {
    std::size_t off = 0;
    while (off < text.size()) {
      const ssize_t n = ::write(in_, text.data() + off, text.size() - off);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return false;
      off += static_cast<std::size_t>(n);
    }
    return true;
  }

  // Next line of stdout (without '\n'), or nullopt on EOF/timeout.
  std::optional<std::string> read_line(int timeout_ms = kReadTimeoutMs) { return read_from(out_, out_buf_, timeout_ms); }

  void close_stdin() {
    if (in_ >= 0) ::close(in_);
    in_ = -1;
  }

  // Closes stdin, drains stdout and stderr, returns the exit code (or -1).
  int finish(std::string* rest_out = nullptr, std::string* all_err = nullptr) {
    close_stdin();
    std::string o = drain(out_, out_buf_), e = drain(err_, err_buf_);
    if (rest_out) *rest_out = o;
    if (all_err) *all_err = e;
    int status = 0;
    if (::waitpid(pid_, &status, 0) != pid_) return -1;
    waited_ = true;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

 private:
  static std::optional<std::string> read_from(int fd, std::string& buf, int timeout_ms) {
    for (;;) {
      const auto nl = buf.find('\n');
      if (nl != std::string::npos) {
        std::string line = buf.substr(0, nl);
        buf.erase(0, nl + 1);
        return line;
      }
      pollfd p{fd, POLLIN, 0};
      const int pr = ::poll(&p, 1, timeout_ms);
      if (pr < 0 && errno == EINTR) continue;
      if (pr <= 0) return std::nullopt;
      char chunk[4096];
      const ssize_t n = ::read(fd, chunk, sizeof(chunk));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return std::nullopt;
      buf.append(chunk, static_cast<std::size_t>(n));
    }
  }
  static std::string drain(int fd, std::string& buf) {
    std::string all = buf;
    buf.clear();
    char chunk[4096];
    for (;;) {
      pollfd p{fd, POLLIN, 0};
      if (::poll(&p, 1, kReadTimeoutMs) <= 0) break;
      const ssize_t n = ::read(fd, chunk, sizeof(chunk));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      all.append(chunk, static_cast<std::size_t>(n));
    }
    return all;
  }

  pid_t pid_{-1};
  int in_{-1}, out_{-1}, err_{-1};
  bool waited_{false};
  std::string out_buf_, err_buf_;
};

// Sends one line, reads exactly one reply (the tool must flush per line for this not to time out).
json ask(Child& c, const std::string& line) {
  EXPECT_TRUE(c.send(line + "\n"));
  const auto reply = c.read_line();
  EXPECT_TRUE(reply.has_value()) << "no reply to: " << line;
  if (!reply) return json();
  return json::parse(*reply);  // the output itself must always be valid JSON
}

void expect_vec_eq(const json& j, const Vec2& v) {
  ASSERT_TRUE(j.is_array());
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[0].get<double>(), v.x());  // round-trip precision: bitwise equal
  EXPECT_EQ(j[1].get<double>(), v.y());
}
void expect_vec_eq(const json& j, const Vec3& v) {
  ASSERT_TRUE(j.is_array());
  ASSERT_EQ(j.size(), 3u);
  EXPECT_EQ(j[0].get<double>(), v.x());
  EXPECT_EQ(j[1].get<double>(), v.y());
  EXPECT_EQ(j[2].get<double>(), v.z());
}

TEST(CatenaryCli, HelpAndUsageErrors) {
  {
    Child c({"--help"});
    ASSERT_TRUE(c.started());
    std::string out;
    EXPECT_EQ(c.finish(&out), 0);
    EXPECT_NE(out.find("usage: tandem-catenary"), std::string::npos);
  }
  {
    Child c({"--frobnicate"});
    ASSERT_TRUE(c.started());
    std::string out, err;
    EXPECT_EQ(c.finish(&out, &err), 2);
    EXPECT_NE(err.find("usage"), std::string::npos);
    EXPECT_NE(err.find("--frobnicate"), std::string::npos);
  }
}

TEST(CatenaryCli, Valid2dAnd3dAgreeWithLibrary) {
  Child c({});
  ASSERT_TRUE(c.started());
  const CatenaryParams prm{10.0, 0.5, 9.81};
  struct P2 {
    Vec2 b, t;
  };
  for (const P2& p : {P2{Vec2(0, 0), Vec2(7, 2)}, P2{Vec2(0, 0), Vec2(5, 0)}, P2{Vec2(1.5, -2), Vec2(-3.25, -9)},
                      P2{Vec2(0, 0), Vec2(0, 3)}, P2{Vec2(0, 0), Vec2(5, -8.4)}}) {
    json in = {{"p_base", {p.b.x(), p.b.y()}}, {"p_tool", {p.t.x(), p.t.y()}}, {"length_m", 10},
               {"lambda_kgpm", 0.5}};  // g_mps2 defaults to 9.81
    const json out = ask(c, in.dump());
    const auto ref = tandem::core::solve_catenary(p.b, p.t, prm);
    ASSERT_EQ(out.value("status", ""), "ok") << out.dump();
    EXPECT_EQ(out["a_m"].get<double>(), ref.a_m);
    EXPECT_EQ(out["horizontal_tension_n"].get<double>(), ref.horizontal_tension_n);
    expect_vec_eq(out["force_on_tool_n"], ref.force_on_tool_n);
    expect_vec_eq(out["force_on_base_n"], ref.force_on_base_n);
    expect_vec_eq(out["vertex_m"], ref.vertex_m);
  }
  // 3-D, with an explicit g.
  const CatenaryParams moon{12.5, 0.2, 1.62};
  const json in3 = json::parse(
      R"({"p_base":[1,2,3],"p_tool":[4.5,-1.25,7],"length_m":12.5,"lambda_kgpm":0.2,"g_mps2":1.62})");
  const json out3 = ask(c, in3.dump());
  const auto ref3 = tandem::core::solve_catenary(Vec3(1, 2, 3), Vec3(4.5, -1.25, 7), moon);
  ASSERT_EQ(out3.value("status", ""), "ok") << out3.dump();
  EXPECT_EQ(out3["a_m"].get<double>(), ref3.a_m);
  expect_vec_eq(out3["force_on_tool_n"], ref3.force_on_tool_n);
  expect_vec_eq(out3["force_on_base_n"], ref3.force_on_base_n);
  EXPECT_EQ(c.finish(), 0);
}

TEST(CatenaryCli, TautLine) {
  Child c({});
  ASSERT_TRUE(c.started());
  const json out = ask(c, R"({"p_base":[0,0],"p_tool":[6,8],"length_m":10,"lambda_kgpm":0.5})");
  EXPECT_EQ(out.value("status", ""), "taut");
  EXPECT_NE(out.value("error", "").find("line 1"), std::string::npos);
  EXPECT_FALSE(out.contains("force_on_tool_n"));
  const json out3 = ask(c, R"({"p_base":[0,0,0],"p_tool":[6,0,8.5],"length_m":10,"lambda_kgpm":0.5})");
  EXPECT_EQ(out3.value("status", ""), "taut");
  EXPECT_EQ(c.finish(), 0);
}

TEST(CatenaryCli, BadLinesNeverStopTheStream) {
  const std::string good = R"({"p_base":[0,0],"p_tool":[7,2],"length_m":10,"lambda_kgpm":0.5})";
  struct Bad {
    std::string line;
    std::string expect;  // substring of the error
  };
  const std::vector<Bad> bads = {
      {R"({"p_base":[0,0],"p_tool":[7,2],"length_m":10)", "parse error"},
      {R"({"p_base":[0,0],"p_tool":[7,2],"length_m":10,"lambda_kgpm":0.5,})", "parse error"},
      {"", "empty line"},
      {"   ", "empty line"},
      {R"({"p_base":[0,0],"p_tool":[7,2],"length_m":NaN,"lambda_kgpm":0.5})", "parse error"},
      {R"({"p_base":[0,0],"p_tool":[7,2],"length_m":nan,"lambda_kgpm":0.5})", "parse error"},
      {R"({"p_base":[0,0],"p_tool":[7,2],"lambda_kgpm":0.5})", "missing key length_m"},
      {R"({"p_tool":[7,2],"length_m":10,"lambda_kgpm":0.5})", "missing key p_base"},
      {R"({"p_base":[0,0],"p_tool":[7,2],"length_m":10})", "missing key lambda_kgpm"},
      {R"({"p_base":[0,0],"p_tool":[7,2],"length_m":-1,"lambda_kgpm":0.5})", "length_m = -1: must be > 0"},
      {R"({"p_base":[0,0],"p_tool":[7,2],"length_m":0,"lambda_kgpm":0.5})", "length_m = 0: must be > 0"},
      {R"({"p_base":[0,0],"p_tool":[7,2],"length_m":"10","lambda_kgpm":0.5})", "length_m = \"10\": expected a number"},
      {R"({"p_base":[0,0],"p_tool":[7,2],"length_m":10,"lambda_kgpm":true})", "lambda_kgpm = true: expected a number"},
      {R"({"p_base":[0,0],"p_tool":[7,2],"length_m":10,"lambda_kgpm":0.5,"g_mps2":-9.81})", "g_mps2 = -9.81"},
      {R"({"p_base":[0,0],"p_tool":[7],"length_m":10,"lambda_kgpm":0.5})", "p_tool: expected an array of 2 or 3 numbers"},
      {R"({"p_base":[0,0],"p_tool":"7,2","length_m":10,"lambda_kgpm":0.5})", "p_tool: expected an array of 2 or 3 numbers"},
      {R"({"p_base":[0,"x"],"p_tool":[7,2],"length_m":10,"lambda_kgpm":0.5})", "p_base: expected an array of 2 or 3 numbers"},
      {R"({"p_base":[0,0,0,0],"p_tool":[7,2],"length_m":10,"lambda_kgpm":0.5})", "p_base: expected an array"},
      {R"({"p_base":[0,0,0],"p_tool":[7,2],"length_m":10,"lambda_kgpm":0.5})", "same dimension"},
      {R"({"p_base":[0,0],"p_tool":[7,2],"length_m":10,"lambda_kgpm":0.5,"colour":"red"})", "unknown key \"colour\""},
      {R"({"p_base":[0,0],"p_tool":[7,2],"length_m":1e999,"lambda_kgpm":0.5})", "parse error: number overflow"},
      {R"({"p_base":[0,0],"p_tool":[7,2],"length_m":10,"lambda_kgpm":0.5,"segments":2.5})", "segments = 2.5"},
      {R"({"p_base":[0,0],"p_tool":[7,2],"length_m":10,"lambda_kgpm":0.5,"segments":0})", "segments = 0"},
      {R"({"p_base":[0,0],"p_tool":[7,2],"length_m":10,"lambda_kgpm":0.5,"axial_stiffness_n":1e5})", "axial_stiffness_n"},
      {R"([1,2,3])", "expected a JSON object"},
      {R"("hello")", "expected a JSON object"},
      {"garbage", "parse error"},
  };
  Child c({});
  ASSERT_TRUE(c.started());
  // Write everything at once (bad and good interleaved), then read: exactly one line per input line.
  std::string all;
  for (const Bad& b : bads) all += b.line + "\n" + good + "\n";
  ASSERT_TRUE(c.send(all));
  const auto ref = tandem::core::solve_catenary(Vec2(0, 0), Vec2(7, 2), CatenaryParams{10, 0.5, 9.81});
  int line_no = 0;
  for (const Bad& b : bads) {
    const auto bad_reply = c.read_line();
    ASSERT_TRUE(bad_reply.has_value()) << b.line;
    ++line_no;
    const json jb = json::parse(*bad_reply);
    EXPECT_EQ(jb.value("status", ""), "invalid") << b.line << " -> " << *bad_reply;
    const std::string err = jb.value("error", "");
    EXPECT_NE(err.find(b.expect), std::string::npos) << b.line << " -> " << err;
    EXPECT_EQ(err.rfind("line " + std::to_string(line_no) + ": ", 0), 0u) << err;
    const auto good_reply = c.read_line();
    ASSERT_TRUE(good_reply.has_value());
    ++line_no;
    const json jg = json::parse(*good_reply);
    ASSERT_EQ(jg.value("status", ""), "ok") << "after bad line: " << b.line;
    expect_vec_eq(jg["force_on_tool_n"], ref.force_on_tool_n);
  }
  std::string rest;
  EXPECT_EQ(c.finish(&rest), 0);
  EXPECT_EQ(rest, "") << "extra output lines";
}

TEST(CatenaryCli, FinalLineWithoutNewlineAndCrLf) {
  Child c({});
  ASSERT_TRUE(c.started());
  ASSERT_TRUE(c.send("{\"p_base\":[0,0],\"p_tool\":[5,0],\"length_m\":10,\"lambda_kgpm\":0.5}\r\n"
                     "{\"p_base\":[0,0],\"p_tool\":[7,2],\"length_m\":10,\"lambda_kgpm\":0.5}"));
  std::string rest;
  c.close_stdin();
  const auto l1 = c.read_line();
  const auto l2 = c.read_line();
  ASSERT_TRUE(l1 && l2);
  EXPECT_EQ(json::parse(*l1).value("status", ""), "ok");
  EXPECT_EQ(json::parse(*l2).value("status", ""), "ok");
  EXPECT_EQ(c.finish(&rest), 0);
  EXPECT_EQ(rest, "");
}

TEST(CatenaryCli, SegmentsLumpedMassStatics) {
  Child c({});
  ASSERT_TRUE(c.started());
  const double w = 0.5 * 9.81, L = 10.0;
  // 2-D: N + 1 nodes from base to tool; forces sum to the cable weight; close to the catenary for large N.
  const json out = ask(c, R"({"p_base":[0,0],"p_tool":[7,2],"length_m":10,"lambda_kgpm":0.5,"segments":200})");
  ASSERT_EQ(out.value("status", ""), "ok") << out.dump();
  EXPECT_EQ(out["segments"].get<int>(), 200);
  ASSERT_EQ(out["nodes_m"].size(), 201u);
  EXPECT_NEAR(out["nodes_m"][0][0].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(out["nodes_m"][200][0].get<double>(), 7.0, 1e-9);
  EXPECT_NEAR(out["nodes_m"][200][1].get<double>(), 2.0, 1e-9);
  const Vec2 ft(out["force_on_tool_n"][0].get<double>(), out["force_on_tool_n"][1].get<double>());
  const Vec2 fb(out["force_on_base_n"][0].get<double>(), out["force_on_base_n"][1].get<double>());
  EXPECT_NEAR((ft + fb - Vec2(0, -w * L)).norm(), 0.0, 1e-9 * w * L);
  const auto cat = tandem::core::solve_catenary(Vec2(0, 0), Vec2(7, 2), CatenaryParams{L, 0.5, 9.81});
  EXPECT_NEAR((ft - cat.force_on_tool_n).norm(), 0.0, 1e-3 * cat.force_on_tool_n.norm());

  // 3-D: the same cable rotated about z gives rotated nodes and forces.
  const json out3 =
      ask(c, R"({"p_base":[1,1,0],"p_tool":[1,8,2],"length_m":10,"lambda_kgpm":0.5,"segments":200,"axial_stiffness_n":1e9})");
  const json out2 =
      ask(c, R"({"p_base":[0,0],"p_tool":[7,2],"length_m":10,"lambda_kgpm":0.5,"segments":200,"axial_stiffness_n":1e9})");
  ASSERT_EQ(out3.value("status", ""), "ok") << out3.dump();
  ASSERT_EQ(out2.value("status", ""), "ok") << out2.dump();
  EXPECT_NEAR(out3["force_on_tool_n"][0].get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(out3["force_on_tool_n"][1].get<double>(), out2["force_on_tool_n"][0].get<double>(), 1e-9);
  EXPECT_NEAR(out3["force_on_tool_n"][2].get<double>(), out2["force_on_tool_n"][1].get<double>(), 1e-9);
  ASSERT_EQ(out3["nodes_m"].size(), 201u);
  EXPECT_NEAR(out3["nodes_m"][100][1].get<double>(), 1.0 + out2["nodes_m"][100][0].get<double>(), 1e-9);
  EXPECT_NEAR(out3["nodes_m"][100][2].get<double>(), out2["nodes_m"][100][1].get<double>(), 1e-9);

  const json taut = ask(c, R"({"p_base":[0,0],"p_tool":[11,0],"length_m":10,"lambda_kgpm":0.5,"segments":10})");
  EXPECT_EQ(taut.value("status", ""), "taut") << taut.dump();
  EXPECT_EQ(c.finish(), 0);
}

}  // namespace

namespace {

// Bounded input: the line, the bytes in it, and what an error quotes of it.
TEST(CatenaryCli, LinesAreBoundedAndRefusalsQuoteABoundedPrefix) {
  const std::string good = R"({"p_base":[0,0],"p_tool":[7,2],"length_m":10,"lambda_kgpm":0.5})";
  Child c({});
  ASSERT_TRUE(c.started());
  // A 16 MB number: one refusal, short, and the stream goes on.
  const std::string big = R"({"p_base":[0,0],"p_tool":[7,2],"length_m":)" + std::string(16u << 20, '1') + "}";
  ASSERT_TRUE(c.send(big + "\n"));
  auto reply = c.read_line();
  ASSERT_TRUE(reply.has_value());
  EXPECT_LT(reply->size(), 300u) << reply->substr(0, 300);
  json j = json::parse(*reply);
  EXPECT_EQ(j.value("status", ""), "invalid");
  EXPECT_EQ(j.value("error", "").rfind("line 1: line longer than 4096 bytes refused (skipped up to its newline): '", 0), 0u)
      << j.value("error", "");
  EXPECT_EQ(ask(c, good).value("status", ""), "ok");
  // At the limit: 4096 bytes parse (padded with blanks); 4097 do not.
  std::string at_limit = good + std::string(4096 - good.size(), ' ');
  EXPECT_EQ(ask(c, at_limit).value("status", ""), "ok");
  j = ask(c, at_limit + " ");
  EXPECT_EQ(j.value("error", ""), "line 4: line of 4097 bytes: at most 4096");
  EXPECT_EQ(ask(c, at_limit + "\r").value("status", ""), "ok");  // CR LF ends the line like LF
  // NUL and control bytes, by column.
  using namespace std::string_literals;
  j = ask(c, R"({"p_base":[0,0],"p_tool":[7,2],"length_m":1)"s + "\0"s + R"(garbage,"lambda_kgpm":0.5})");
  EXPECT_EQ(j.value("error", ""), "line 6: control byte 0x00 at column 44: refused");
  j = ask(c, "\x1b[2J" + good);
  EXPECT_EQ(j.value("error", ""), "line 7: control byte 0x1b at column 1: refused");
  EXPECT_EQ(ask(c, "\t" + good).value("status", ""), "ok");
  // Numbers in messages: at most 6 significant digits; long keys and tokens quoted to 40 bytes.
  j = ask(c, R"({"p_base":[0,0],"p_tool":[7,2],"length_m":-1e300,"lambda_kgpm":0.5})");
  EXPECT_EQ(j.value("error", ""), "line 9: length_m = -1e+300: must be > 0");
  j = ask(c, R"({"p_base":[0,0],"p_tool":[7,2],"length_m":10,"lambda_kgpm":0.5,")" + std::string(3000, 'k') + R"(":1})");
  EXPECT_EQ(j.value("error", ""), "line 10: unknown key \"" + std::string(40, 'k') + "\u2026\"");
  j = ask(c, R"({"p_base":[0,0],"p_tool":[7,2],"length_m":1)" + std::string(3000, '0') + R"(,"lambda_kgpm":0.5})");
  EXPECT_LT(j.value("error", "").size(), 200u) << j.value("error", "");
  EXPECT_NE(j.value("error", "").find("number overflow"), std::string::npos) << j.value("error", "");
  j = ask(c, R"({"p_base":[0,0],"p_tool":[7,2],"length_m":10,"lambda_kgpm":0.5,"segments":257})");
  EXPECT_EQ(j.value("error", ""), "line 12: cable.segments = 257: must be <= 256 (CableState carries at most 257 nodes)");
  EXPECT_EQ(ask(c, R"({"p_base":[0,0],"p_tool":[7,2],"length_m":10,"lambda_kgpm":0.5,"segments":256})").value("status", ""),
            "ok");
  std::string rest;
  EXPECT_EQ(c.finish(&rest), 0);
  EXPECT_EQ(rest, "");
}

}  // namespace
