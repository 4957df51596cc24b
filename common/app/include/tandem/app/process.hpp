#pragma once
/// @file process.hpp
/// The process shell of a participant: logger, signals, real-time priority, the scenario, and
/// participant_main / stepping_main, the main of the three stepping participants.
#include <atomic>
#include <condition_variable>
#include <exception>
#include <functional>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>

#include <spdlog/logger.h>

#include "tandem/app/options.hpp"
#include "tandem/core/dimension.hpp"
#include "tandem/core/scenario.hpp"
#include "tandem/dds/node.hpp"

namespace tandem::app {

/// Console (stderr) + <log_dir>/<name>.log when log_dir is set. Throws std::runtime_error naming the folder and
/// the OS error when the folder cannot be created or the log file cannot be written (a configuration error: the
/// caller prints it and exits 2).
std::shared_ptr<spdlog::logger> make_logger(const std::string& name, const std::string& log_dir);

/// SIGINT / SIGTERM handling without globals: blocks both in every thread (construct it before any other
/// thread, i.e. before the DDS participant) and waits for them on its own thread. It also ignores SIGPIPE: a
/// closed standard output (`launch.sh ... | head -1`) only makes console writes fail (EPIPE), and the run
/// goes on, logging to its file and writing every output; and SIGXFSZ: a write beyond a file-size limit
/// (`ulimit -f`) fails with EFBIG and is reported as a full disk is.
class SignalWatcher {
 public:
  explicit SignalWatcher(std::function<void(int)> on_signal);
  ~SignalWatcher();
  SignalWatcher(const SignalWatcher&) = delete;
  SignalWatcher& operator=(const SignalWatcher&) = delete;

 private:
  std::atomic<bool> quit_{false};
  std::function<void(int)> cb_;
  std::thread thread_;
};

/// The end of a participant, once its run is over and its exit status known: every thread back to normal
/// scheduling, then the DDS entities go (the caller destroys them while this guard lives). Should that teardown
/// not end within `limit_s` — seen with Fast DDS 2.9: a writer's periodic heartbeat looping in its history while
/// the writer is deleted, which held the deleting thread for good — the process logs it and leaves with `status`
/// (std::_Exit): a run's result is never held hostage by its teardown, and no stuck thread stays behind at any
/// priority to starve the next run on the machine.
class TeardownGuard {
 public:
  TeardownGuard(int status, spdlog::logger& log, double limit_s = 10.0);
  ~TeardownGuard();  ///< the teardown ended in time: the watchdog goes
  TeardownGuard(const TeardownGuard&) = delete;
  TeardownGuard& operator=(const TeardownGuard&) = delete;

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  bool done_{false};
  std::thread watchdog_;
};

/// Loads opts->scenario_path (io::load_scenario: throws, naming the key, on a bad scenario; either dimension),
/// logs the keys it left at their defaults, applies --controller (the scenario's tool.controller is then the
/// run's), and sets opts->scenario_hash to run_hash(), the identity the transport announces.
core::Scenario load_scenario(NodeOptions* opts, spdlog::logger& log);

/// What the four participants agree on at the start (RunControl.scenario_hash), 16 hex digits: FNV-1a 64 of every
/// parameter of the run as run, the scenario's (io::scenario_to_json, --controller applied: summary.json's
/// "parameters") and the options that change the run (--mode, --lease-s, --peer-timeout-s). Two launches that
/// differ in any of them announce different hashes.
std::string run_hash(const core::Scenario& scenario, const dds::NodeConfig& cfg);


/// The main of a stepping participant (base, tool, cable): options, logger, scenario (planar or 3-D), real-time
/// priority
/// and signal handling, then `run_node(opts, scenario, sync, log)` returns the exit status
/// (0 run completed, 1 run failed, 2 bad command line or scenario).
template <class RunNode>
int participant_main(int argc, char** argv, dds::Role role, const std::string& name, const std::string& usage,
                     RunNode run_node) {
  int code = 0;
  auto opts = parse_node_options(argc, argv, role, usage, &code);
  if (!opts) return code;
  std::shared_ptr<spdlog::logger> log;
  try {
    log = make_logger(name, opts->log_dir);
  } catch (const std::exception& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return 2;
  }
  core::Scenario scenario;
  try {
    scenario = load_scenario(&*opts, *log);
  } catch (const std::exception& e) {
    log->error("{}", e.what());
    return 2;
  }
  // Real-time priority comes once the node has joined its run (dds::raise_process_priority).
  dds::NodeSync sync;
  SignalWatcher signals([&](int) {
    sync.interrupted.store(true);
    sync.cv.notify_all();
  });
  try {
    return run_node(static_cast<const NodeOptions&>(*opts), static_cast<const core::Scenario&>(scenario), sync, *log);
  } catch (const std::invalid_argument& e) {  // the logic refused the scenario: a configuration error
    log->error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    log->error("{}", e.what());
    return 1;
  }
}

/// The main of tandem-base-uav, tandem-tool-uav or tandem-cable-sim: participant_main under the role's
/// participant name, its --help text stepping_usage(role, usage), the node built and run by
/// `run_node(opts, scenario, sync, log)`.
template <class RunNode>
int stepping_main(int argc, char** argv, dds::Role role, const SteppingUsage& usage, RunNode run_node) {
  return participant_main(argc, argv, role, dds::participant_name(role), stepping_usage(role, usage), run_node);
}

/// Builds `Node node(args...)`, runs it (`node.run()` returns the exit status), then destroys it under a
/// TeardownGuard; returns the status.
template <class Node, class... Args>
int run_guarded(spdlog::logger& log, Args&&... args) {
  std::optional<Node> node;
  node.emplace(std::forward<Args>(args)...);
  const int status = node->run();
  TeardownGuard guard(status, log);
  node.reset();
  return status;
}

/// The same for a node built as `Node node(opts, scenario, sync, log)` whose `node.run()` returns the exit status.
template <class Node>
int stepping_main(int argc, char** argv, dds::Role role, const SteppingUsage& usage) {
  return stepping_main(argc, argv, role, usage,
                       [](const NodeOptions& opts, const core::Scenario& scenario, dds::NodeSync& sync,
                          spdlog::logger& log) { return run_guarded<Node>(log, opts, scenario, sync, log); });
}

/// The same for a node written once over the dimension, `Node<D>` (built as above), run on the scenario's
/// dimension: core::with_dimension, the process's one dispatch.
template <template <class> class Node>
int stepping_main(int argc, char** argv, dds::Role role, const SteppingUsage& usage) {
  return stepping_main(argc, argv, role, usage,
                       [](const NodeOptions& opts, const core::Scenario& scenario, dds::NodeSync& sync,
                          spdlog::logger& log) {
                         return core::with_dimension(scenario.dimension, [&](auto d) {
                           return run_guarded<Node<decltype(d)>>(log, opts, scenario, sync, log);
                         });
                       });
}

}  // namespace tandem::app
