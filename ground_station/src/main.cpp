// tandem-ground-station: starts, records and commands a distributed Tandem run (docs/ARCHITECTURE.md).
#include <cstdio>
#include <iostream>
#include <string_view>
#include <vector>

#include "command_server.hpp"
#include "station_node.hpp"
#include "tandem/app/process.hpp"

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
    "  --command-port N        line-based command port on 127.0.0.1:N (0 = off, the default)\n"
    "  --commands FILE         commands (one per line, as typed) published just before the start\n"
    "  --no-stdin              do not read commands from the terminal\n"
    "  --log-dir DIR           also log to DIR/tandem-ground-station.log\n"
    "  --dds-profile FILE      Fast DDS XML profile for the participant (else $TANDEM_DDS_PROFILE)\n"
    "  --join-timeout-s S      give up when a participant is not ready after S seconds (default 30);\n"
    "                          the error names who is missing\n"
    "  --peer-timeout-s S      peers' stall timeout; the ground station's own backstop is S + 1 s (default 2)\n"
    "  --stale-after-s S       real time: raise an alarm when a stream is S s behind the newest (0.05)\n"
    "  --help                  this text\n"
    "\n"
    "commands (terminal / command port / commands file):\n"
    "  waypoint X Y DURATION [X Y DURATION ...] | hold\n"
    "  disturb x|y sin AMP FREQ_RADPS PHASE_RAD [START_S] | disturb x|y step AMP [START_S] | disturb x|y off\n"
    "  status | stop | help\n"
    "real time: started while a run is in progress (this ground station was restarted), it rejoins that run and\n"
    "continues the --out folder its predecessor left (run.json there names the run).\n"
    "exit status: 0 run completed (or stopped by the operator), 1 run failed (real time: also completed with\n"
    "alarms; also an output that could not be written: the message names the file and the OS error),\n"
    "2 bad command line, scenario or run folder\n";
}

int main(int argc, char** argv) {
  namespace ta = tandem::app;
  namespace td = tandem::dds;
  namespace gs = tandem::ground_station;
  int code = 0;
  // --overwrite is the ground station's own; the options every node shares are parsed by parse_node_options.
  bool overwrite = false;
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (i > 0 && std::string_view(argv[i]) == "--overwrite") overwrite = true;
    else args.push_back(argv[i]);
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
  tandem::core::Scenario scenario;
  try {
    scenario = ta::load_scenario(&*opts, *log);
  } catch (const std::exception& e) {
    log->error("{}", e.what());
    return 2;
  }
  td::NodeSync sync;
  ta::SignalWatcher signals([&](int) {
    sync.interrupted.store(true);
    sync.cv.notify_all();
  });
  try {
    gs::StationNode station(*opts, scenario, sync, *log, overwrite);
    auto submit = [&station](const std::string& line, const std::function<void(const std::string&)>& reply) {
      station.submit(line, reply);
    };
    std::unique_ptr<gs::CommandPort> port;
    if (opts->command_port > 0) {
      try {
        port = std::make_unique<gs::CommandPort>(opts->command_port, submit);
      } catch (const std::exception& e) {
        log->error("command port 127.0.0.1:{}: {}", opts->command_port, e.what());
        return 2;
      }
      log->info("command port listening on 127.0.0.1:{}", port->port());
    }
    std::unique_ptr<gs::StdinReader> terminal;
    if (opts->read_stdin) terminal = std::make_unique<gs::StdinReader>(submit);
    return station.run();
  } catch (const std::exception& e) {
    log->error("{}", e.what());
    return 1;
  }
}
