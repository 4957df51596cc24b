#pragma once
/// @file live_options.hpp
/// The ground station's --live-* options (its live server, docs/ARCHITECTURE.md "Live server"), taken out of
/// the command line before the options every node shares are parsed.
#include <filesystem>
#include <string>
#include <vector>

namespace tandem::ground_station {

struct LiveOptions {
  int port{0};                  ///< --live-port: 0 = no live server
  std::string bind{"127.0.0.1"};  ///< --live-bind
  double rate_hz{50.0};         ///< --live-rate-hz: at most this many messages a second per channel, 1..1000
  std::string token_file;       ///< --live-token-file
  std::string web_dir;          ///< --live-web-dir ("" = the build's or install's share/tandem/web)
  std::vector<std::string> allowed_origins;  ///< --live-allow-origin ORIGIN (repeatable): pages that may watch
  std::string token;            ///< read from token_file by check_live_options
};

/// Removes the --live-* options and their values from args (argv[0] and the rest kept, in order) into *out.
/// Returns "" or the error, naming the option and the value.
std::string take_live_options(std::vector<char*>& args, LiveOptions* out);

/// Reads the token file and checks the combination: a bind address that is not loopback needs a token (else
/// anyone who reaches the port could command the run). Returns "" or the error.
std::string check_live_options(LiveOptions* o);

/// share/tandem/web next to the executable's bin/ (the build tree and an install alike).
std::filesystem::path default_web_dir();

}  // namespace tandem::ground_station
