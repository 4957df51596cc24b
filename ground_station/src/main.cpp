// tandem-ground-station: starts, records and commands a distributed Tandem run (docs/ARCHITECTURE.md).
#include <cstdio>
#include <iostream>
#include <charconv>
#include <optional>
#include <string_view>
#include <vector>

#include "command_server.hpp"
#include "live_options.hpp"
#include "station_node.hpp"
#include "tandem/app/process.hpp"
#include "tandem/live/live_server.hpp"

namespace {
constexpr const char* kUsage =
    "usage: tandem-ground-station --scenario FILE [options]\n"
    "\n"
    "Waits for tandem-base-uav, tandem-tool-uav and tandem-cable-sim (each announces its role and scenario\n"
    "hash on RunControl), checks that all run the same scenario and mode, starts the run, records every step\n"
    "into the run folder (tool.csv, base.csv, cable.csv, run.mcap, summary.json, tracking.png - the files of tandem-sim),\n"
    "prints a summary and stops the others. While running it takes commands from its terminal and from the\n"
    "command port; each is published with a command id and its acknowledgement is printed.\n"
    "\n"
    "options:\n"
    "  --scenario FILE         scenario (YAML)\n"
    "  --out DIR               run folder (default runs/<run id>); refused when another run is writing into\n"
    "                          it, or when it holds a run (tool.csv, summary.json, run.json) that is not the\n"
    "                          real-time run this ground station rejoins\n"
    "  --overwrite             write over the run a folder already holds\n"
    "  --domain N              DDS domain id (default 17)\n"
    "  --mode lockstep|realtime  must match the other participants' (default lockstep)\n"
    "  --controller sf|ehgo    the run's tracking controller (default: the scenario's tool.controller); a run\n"
    "                          parameter: the four participants must be given the same\n"
    "  --command-port N        line-based command port on 127.0.0.1:N (0 = off, the default)\n"
    "  --commands FILE         commands (one per line, as typed) published just before the start\n"
    "  --no-stdin              do not read commands from the terminal\n"
    "  --log-dir DIR           also log to DIR/tandem-ground-station.log\n"
    "  --dds-profile FILE      Fast DDS XML profile for the participant (else $TANDEM_DDS_PROFILE)\n"
    "  --security-dir DIR      DDS-Security material of this role, DIR/ground_station/ and the shared files\n"
    "                          (deploy/security/make_security.sh DIR; else $TANDEM_SECURITY_DIR; none: no\n"
    "                          DDS-Security unless the profile sets it)\n"
    "  --lease-s S             the built-in QoS's lease: a peer silent for S seconds is lost (default 1;\n"
    "                          a profile sets its own)\n"
    "  --join-timeout-s S      give up when a participant is not ready after S seconds (default 30);\n"
    "                          the error names who is missing\n"
    "  --peer-timeout-s S      peers' stall timeout; the ground station's own backstop is S + 1 s (default 2)\n"
    "  --stale-after-s S       real time: raise an alarm when a stream is S s behind the newest (0.05)\n"
    "  --live-port N           live server (HTTP page and Foxglove WebSocket, foxglove.websocket.v1) on port N\n"
    "                          (0 = off, the default; deploy/launch.sh: 8765). A port already taken is\n"
    "                          reported and the run goes on without it\n"
    "  --live-bind ADDR        its address (default 127.0.0.1); an address that is not loopback needs a token\n"
    "  --live-rate-hz R        at most R messages a second on each channel, 1..1000 (default 50)\n"
    "  --live-token-file FILE  commands from every client, loopback too, need this token (without one: from\n"
    "                          loopback only) (ws://HOST:PORT/?token=TOKEN, or the page at\n"
    "                          http://HOST:PORT/?token=TOKEN)\n"
    "  --live-allow-origin O   a web page of origin O (e.g. https://app.foxglove.dev) may connect and watch;\n"
    "                          repeatable. Others than the server's own page are refused (403)\n"
    "  --live-web-dir DIR      the live page's files (default: share/tandem/web beside bin/)\n"
    "  --check-config          check the command line and the scenario only: print 'dimension: N' (the\n"
    "                          scenario's) and exit 0, or the first problem and exit 2; joins no run, opens\n"
    "                          no folder (deploy/launch.sh asks this before it starts anything)\n"
    "  --help                  this text\n"
    "\n"
    "commands (terminal / command port / commands file):\n"
    "  waypoint X Y DURATION [X Y DURATION ...] | hold\n"
    "  disturb x|y sin AMP FREQ_RADPS PHASE_RAD [START_S] | disturb x|y step AMP [START_S] | disturb x|y off\n"
    "  status | stop | help\n"
    "dimension: 3 scenarios: lockstep or real time; commands are 'waypoint X Y Z DURATION [YAW]' (one waypoint a\n"
    "line), hold and disturb x|y|z ... (the same forms and limits); the live server draws the run in 3-D.\n"
    "real time: started while a run is in progress (this ground station was restarted), it rejoins that run and\n"
    "continues the --out folder its predecessor left (run.json there names the run).\n"
    "exit status: 0 run completed (or stopped by the operator), 1 run failed (real time: also completed with\n"
    "alarms; also an output that could not be written: the message names the file and the OS error),\n"
    "2 bad command line, scenario or run folder\n";
}

namespace {

/// A scenario's disturbance of one axis as the tail of the operator's line that would set it ("off",
/// "sin A W PHI T0", "step A T0"): the live page starts its toggle from it.
std::string disturbance_line(const tandem::core::AxisDisturbance& d) {
  // Shortest form that reads back as the same double (0.1, not 0.10000000000000001).
  auto num = [](double v) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
  };
  switch (d.kind) {
    case tandem::core::DisturbanceKind::kOff: return "off";
    case tandem::core::DisturbanceKind::kSinusoid:
      return "sin " + num(d.amplitude) + ' ' + num(d.angular_frequency_radps) + ' ' + num(d.phase_rad) + ' ' +
             num(d.start_s);
    case tandem::core::DisturbanceKind::kStep: return "step " + num(d.amplitude) + ' ' + num(d.start_s);
  }
  return "off";
}

/// The scene's path until the tool's first plan: the scenario's planned path, in the run's dimension.
void set_planned_path(tandem::live::LiveServerOptions& lo, tandem::io::live::Path p) { lo.desired_path = std::move(p); }
void set_planned_path(tandem::live::LiveServerOptions& lo, tandem::io::live::Path3 p) { lo.desired_path3 = std::move(p); }
/// The base's disturbance per axis as the scenario sets it (planar: x, y; a 3-D run's: x, y, z).
const tandem::core::PlanarDisturbance& base_disturbance(const tandem::core::Scenario& s, tandem::core::Planar) {
  return s.base.disturbance;
}
const tandem::core::SpatialDisturbance& base_disturbance(const tandem::core::Scenario& s, tandem::core::Spatial) {
  return s.space.base_disturbance;
}

/// The live server of a run of dimension D, or nullptr when it cannot listen (a port already taken): reported, and
/// the run goes on.
template <class D>
std::unique_ptr<tandem::live::LiveServer> start_live_server(const tandem::ground_station::LiveOptions& o,
                                                            const tandem::core::Scenario& scenario,
                                                            const tandem::app::NodeOptions& node,
                                                            const tandem::ground_station::Submit& submit,
                                                            spdlog::logger& log) {
  tandem::live::LiveServerOptions lo;
  lo.bind = o.bind;
  lo.port = o.port;
  lo.rate_hz = o.rate_hz;
  lo.control_period_s = scenario.control_period_s;
  lo.token = o.token;
  lo.allowed_origins = o.allowed_origins;
  lo.dimension = D::kDimension;  // the run's own channels, path and disturbance
  set_planned_path(lo, tandem::io::live::ChannelTable<D>::planned_path(scenario));
  lo.web_dir = o.web_dir.empty() ? tandem::ground_station::default_web_dir() : std::filesystem::path(o.web_dir);
  lo.metadata = {{"scenario", scenario.name},
                 {"steps", std::to_string(scenario.steps())},
                 {"control_period_s", std::to_string(scenario.control_period_s)},
                 {"duration_s", std::to_string(scenario.duration_s)},
                 {"mode", tandem::dds::to_string(node.mode)},
                 {"domain", std::to_string(node.domain)},
                 {"base_mode", tandem::core::to_string(scenario.base.mode)}};
  const auto& disturbance = base_disturbance(scenario, D{});
  for (int i = 0; i < D::kDimension; ++i)
    lo.metadata[std::string("disturbance_") + "xyz"[i]] = disturbance_line(disturbance.axis[i]);
  try {
    auto live = std::make_unique<tandem::live::LiveServer>(lo, submit, log);
    const std::string host = o.bind.find(':') != std::string::npos ? "[" + o.bind + "]" : o.bind;
    log.info("live server on http://{}:{}/ (Foxglove: ws://{}:{}, subprotocol foxglove.websocket.v1)", host,
             live->port(), host, live->port());
    return live;
  } catch (const std::exception& e) {
    log.error("live server: {}; the run goes on without it", e.what());
    return nullptr;
  }
}

}  // namespace

int main(int argc, char** argv) {
  namespace ta = tandem::app;
  namespace td = tandem::dds;
  namespace gs = tandem::ground_station;
  int code = 0;
  // --overwrite is the ground station's own; the options every node shares are parsed by parse_node_options.
  bool overwrite = false, check_only = false;
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (i > 0 && std::string_view(argv[i]) == "--overwrite") overwrite = true;
    else if (i > 0 && std::string_view(argv[i]) == "--check-config") check_only = true;
    else args.push_back(argv[i]);
  }
  gs::LiveOptions live_opts;
  if (std::string why = gs::take_live_options(args, &live_opts); !why.empty()) {
    std::cerr << "tandem-ground-station: " << why << "\n\n" << kUsage;
    return 2;
  }
  args.push_back(nullptr);
  auto opts =
      ta::parse_node_options(static_cast<int>(args.size()) - 1, args.data(), td::Role::kGroundStation, kUsage, &code);
  if (!opts) return code;
  std::shared_ptr<spdlog::logger> log;
  try {
    log = ta::make_logger("tandem-ground-station", opts->log_dir);
  } catch (const std::exception& e) {
    std::cerr << "tandem-ground-station: " << e.what() << "\n";
    return 2;
  }
  // --check-config: the first problem on one line, as the parser's own errors read ("tandem-ground-station: ...").
  if (check_only) {
    log->set_pattern("tandem-ground-station: %v");
    log->set_level(spdlog::level::err);
  }
  tandem::core::Scenario scenario;
  try {
    scenario = ta::load_scenario(&*opts, *log);
  } catch (const std::exception& e) {
    log->error("{}", e.what());
    return 2;
  }
  if (std::string why = gs::check_live_options(&live_opts); !why.empty()) {
    log->error("{}", why);
    return 2;
  }
  if (check_only) {
    std::printf("dimension: %d\n", scenario.dimension);
    return 0;
  }
  td::NodeSync sync;
  ta::SignalWatcher signals([&](int) {
    sync.interrupted.store(true);
    sync.cv.notify_all();
  });
  try {
    // The run's dimension as a type, once (tandem/core/dimension.hpp): the station and its live server are D's.
    return tandem::core::with_dimension(scenario.dimension, [&]<class D>(D) -> int {
      // Declared before the station, so that it outlives the station's DDS teardown (tandem/app/process.hpp).
      std::optional<ta::TeardownGuard> teardown;
      gs::StationNode<D> station(*opts, scenario, sync, *log, overwrite);
      auto submit = [&station](const std::string& line, const std::function<void(const std::string&)>& reply) {
        station.submit(line, reply);
      };
      std::unique_ptr<gs::CommandPort> port;
      if (opts->command_port > 0) {
        try {
          port = std::make_unique<gs::CommandPort>(opts->command_port, submit,
                                                   [&log](const std::string& why) { log->warn("{}", why); });
        } catch (const std::exception& e) {
          log->error("command port 127.0.0.1:{}: {}", opts->command_port, e.what());
          return 2;
        }
        log->info("command port listening on 127.0.0.1:{}", port->port());
      }
      std::unique_ptr<tandem::live::LiveServer> live;
      if (live_opts.port > 0) live = start_live_server<D>(live_opts, scenario, *opts, submit, *log);
      // The station forgets the live server before it goes (its DDS callbacks may still report acknowledgements).
      struct Detach {
        gs::StationNode<D>& s;
        ~Detach() { s.set_live(nullptr); }
      } detach{station};
      station.set_live(live.get());
      std::unique_ptr<gs::StdinReader> terminal;
      if (opts->read_stdin) terminal = std::make_unique<gs::StdinReader>(submit);
      const int status = station.run();  // every output is closed and checked by now
      teardown.emplace(status, *log);
      return status;
    });
  } catch (const std::exception& e) {
    log->error("{}", e.what());
    return 1;
  }
}
