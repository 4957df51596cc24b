#pragma once
/// @file live_server.hpp
/// The ground station's live server (docs/ARCHITECTURE.md, "Live server"): HTTP and WebSocket on one port, on
/// Boost.Beast with one thread of its own.
/// - WebSocket, subprotocol foxglove.websocket.v1: the channels of io::live::channels() (a dimension: 3 run's:
///   io::live::space_channels(), the same ids and topics; serverInfo metadata "dimension" says which; advertised,
///   subscribed, streamed as JSON at most at rate_hz each, time stamped with simulation time; the server's time
///   frames carry the newest step's time), alarms and command answers as status messages, operator commands from
///   clients that publish {"command": "LINE"} on /command. Commands go to `submit`: the ground station's own parser,
///   validation, acknowledgement and log, as for its terminal and command port.
/// - HTTP: the live page (index.html, app.js, view3d.js, style.css, uPlot, and three.js for a 3-D run's view) from
///   web_dir.
/// The recorder hands steps over with offer(), which never blocks: a full hand-off drops the step (counted);
/// a slow or stuck client loses frames (counted) and never holds up the others or the run.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <spdlog/logger.h>

#include "tandem/core/samples3d.hpp"
#include "tandem/io/live_channels.hpp"
#include "tandem/io/recorder.hpp"

namespace tandem::live {

/// --live-rate-hz bounds: below 1 Hz the plots say nothing; above 1 kHz is faster than a step.
inline constexpr double kMinRateHz = 1.0;
inline constexpr double kMaxRateHz = 1000.0;

struct LiveServerOptions {
  std::string bind{"127.0.0.1"};  ///< address to listen on
  int port{0};                     ///< 0: the system picks one (port() tells)
  double rate_hz{50.0};            ///< at most this many messages a second on each channel, kMinRateHz..kMaxRateHz
  double control_period_s{0.001};  ///< the run's step [s]: the hand-off's stride
  /// With a token every client needs it to command, loopback or not; "" = none: clients on loopback whose Origin
  /// is absent or this server's own may command (docs/ARCHITECTURE.md, "Live server", "Security").
  std::string token;
  /// Origins of pages besides this server's own that may connect (watch), e.g. "https://app.foxglove.dev".
  std::vector<std::string> allowed_origins;
  std::filesystem::path web_dir;   ///< the page's files; empty or missing: the page answers 404 with why
  std::map<std::string, std::string> metadata;  ///< serverInfo metadata (scenario, steps, ...; "dimension" is added)
  /// 2: planar steps (offer(PartialRecord)) on io::live::channels(); 3: a dimension: 3 run's steps
  /// (offer(StepRecord3)) on io::live::space_channels(). Any other value is refused (std::invalid_argument).
  int dimension{2};
  io::live::Path desired_path;     ///< drawn in the scene (io::live::planned_path) until set_desired_path()
  io::live::Path3 desired_path3;   ///< the same for a dimension: 3 run (io::live::planned_path3)
  std::size_t max_clients{16};     ///< WebSocket clients at once; more are refused (HTTP 503)
  std::size_t max_message_bytes{64 * 1024};  ///< longest message read from a client; longer ones close it (1009)
};

/// One operator line and where its answers go (the ground station's StationNode::submit).
using Submit = std::function<void(const std::string& line, const std::function<void(const std::string&)>& reply)>;

class LiveServer {
 public:
  /// Listens on bind:port and starts its thread. Throws std::runtime_error "cannot listen on ADDR:PORT: why"
  /// (a port already taken: "Address already in use"), std::invalid_argument for bad options.
  LiveServer(LiveServerOptions opts, Submit submit, spdlog::logger& log);
  /// Closes every connection (going away) and joins the thread.
  ~LiveServer();
  LiveServer(const LiveServer&) = delete;
  LiveServer& operator=(const LiveServer&) = delete;

  int port() const;
  /// Recorder thread only (one producer). Every step may be offered; one in offer_stride() is kept. Never blocks.
  /// A planar server's; a dimension: 3 server ignores it.
  void offer(const io::PartialRecord& r);
  /// The same for a step of a dimension: 3 run (a planar server ignores it).
  void offer(const core::StepRecord3& r);
  /// An alarm, command or acknowledgement (any thread): on /events, alarms also as status messages to all.
  void event(const io::live::Event& e);
  /// A status message to every client (any thread): the run started, completed, failed.
  void notice(int level, const std::string& text);
  /// The desired path the scene draws from step `from_step` on (any thread): the plan after an accepted
  /// waypoint or hold command.
  void set_desired_path(io::live::Path path, std::int64_t from_step);
  /// The same for a dimension: 3 run.
  void set_desired_path(io::live::Path3 path, std::int64_t from_step);
  /// Counters for summary.json "live" (any thread).
  nlohmann::json stats() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace tandem::live
