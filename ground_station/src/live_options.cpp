#include "live_options.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <boost/asio/ip/address.hpp>

#include "tandem/live/live_server.hpp"
#include "tandem/live/protocol.hpp"

namespace tandem::ground_station {

namespace {
constexpr std::size_t kMinTokenBytes = 16;
constexpr std::uintmax_t kMaxTokenFileBytes = 4096;
}  // namespace

std::string take_live_options(std::vector<char*>& args, LiveOptions* out) {
  std::vector<char*> rest;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string a = args[i] ? args[i] : "";
    const bool ours = a == "--live-port" || a == "--live-bind" || a == "--live-rate-hz" || a == "--live-token-file" ||
                      a == "--live-web-dir" || a == "--live-allow-origin";
    if (i == 0 || !ours) {
      rest.push_back(args[i]);
      continue;
    }
    if (i + 1 >= args.size() || !args[i + 1]) return a + " needs a value";
    const std::string v = args[++i];
    char* end = nullptr;
    if (a == "--live-port") {
      const long p = std::strtol(v.c_str(), &end, 10);
      if (v.empty() || *end != '\0' || p < 0 || p > 65535) return "--live-port = '" + v + "': must be 0..65535";
      out->port = static_cast<int>(p);
    } else if (a == "--live-rate-hz") {
      const double r = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0' || !std::isfinite(r) || r < live::kMinRateHz || r > live::kMaxRateHz)
        return "--live-rate-hz = '" + v + "': must be a number in [1, 1000] (messages a second on each channel)";
      out->rate_hz = r;
    } else if (a == "--live-bind") {
      out->bind = v;
    } else if (a == "--live-token-file") {
      out->token_file = v;
    } else if (a == "--live-allow-origin") {
      if (std::string why = live::check_allowed_origin(v); !why.empty())
        return "--live-allow-origin = '" + v + "': " + why;
      out->allowed_origins.push_back(v);
    } else {
      out->web_dir = v;
    }
  }
  args = std::move(rest);
  return "";
}

std::string check_live_options(LiveOptions* o) {
  if (o->port == 0) return "";
  boost::system::error_code ec;
  const auto addr = boost::asio::ip::make_address(o->bind, ec);
  if (ec) return "--live-bind = '" + o->bind + "': not an IP address (e.g. 127.0.0.1, 0.0.0.0, ::1)";
  if (!o->token_file.empty()) {
    std::error_code fec;
    const auto size = std::filesystem::file_size(o->token_file, fec);
    std::ifstream in(o->token_file, std::ios::binary);
    if (fec || !in) return "--live-token-file '" + o->token_file + "': cannot read it";
    if (size > kMaxTokenFileBytes)
      return "--live-token-file '" + o->token_file + "': " + std::to_string(size) + " bytes, at most 4096";
    std::ostringstream s;
    s << in.rdbuf();
    std::string t = s.str();
    while (!t.empty() && (t.back() == '\n' || t.back() == '\r' || t.back() == ' ' || t.back() == '\t')) t.pop_back();
    for (unsigned char c : t)
      if (c <= 0x20 || c >= 0x7f || c == '&' || c == '%' || c == '+' || c == '#')
        return "--live-token-file '" + o->token_file +
               "': the token must be one word of printable ASCII without & % + # (it goes into a URL)";
    if (t.size() < kMinTokenBytes)
      return "--live-token-file '" + o->token_file + "': a token of at least " + std::to_string(kMinTokenBytes) +
             " characters, e.g. from: head -c 24 /dev/urandom | base64 | tr -d '+/='";
    o->token = t;
  }
  if (!addr.is_loopback() && o->token.empty())
    return "--live-bind " + o->bind +
           " is not loopback: anyone who reaches it could command the run; give --live-token-file FILE (clients then "
           "send the token as ws://HOST:PORT/?token=...), or bind 127.0.0.1";
  return "";
}

std::filesystem::path default_web_dir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  return exe.parent_path().parent_path() / "share" / "tandem" / "web";
}

}  // namespace tandem::ground_station
