#include "tandem/app/process.hpp"

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <pthread.h>
#include <stdexcept>
#include <sched.h>
#include <time.h>
#include <vector>

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "tandem/core/controller_kind.hpp"
#include "tandem/io/scenario_yaml.hpp"

namespace tandem::app {

std::shared_ptr<spdlog::logger> make_logger(const std::string& name, const std::string& log_dir) {
  std::vector<spdlog::sink_ptr> sinks;
  sinks.push_back(std::make_shared<spdlog::sinks::stderr_color_sink_mt>());
  if (!log_dir.empty()) {
    // A folder that cannot be written is a configuration error to report, not an uncaught exception (abort).
    const std::filesystem::path file = std::filesystem::path(log_dir) / (name + ".log");
    std::error_code ec;
    std::filesystem::create_directories(log_dir, ec);
    if (ec) throw std::runtime_error("--log-dir '" + log_dir + "': cannot create the folder: " + ec.message());
    if (std::FILE* f = std::fopen(file.c_str(), "a")) {
      std::fclose(f);
    } else {
      throw std::runtime_error("--log-dir '" + log_dir + "': cannot write " + file.string() + ": " + std::strerror(errno));
    }
    try {
      sinks.push_back(std::make_shared<spdlog::sinks::basic_file_sink_mt>(file.string(), true));
    } catch (const std::exception& e) {
      throw std::runtime_error("--log-dir '" + log_dir + "': " + e.what());
    }
  }
  auto log = std::make_shared<spdlog::logger>(name, sinks.begin(), sinks.end());
  log->set_pattern("[%H:%M:%S.%e] [%n] [%l] %v");
  log->set_level(spdlog::level::info);
  log->flush_on(spdlog::level::info);
  return log;
}

SignalWatcher::SignalWatcher(std::function<void(int)> on_signal) : cb_(std::move(on_signal)) {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  // A closed standard output must not end the run: writes to it then fail with EPIPE and are dropped.
  std::signal(SIGPIPE, SIG_IGN);
  // Nor a file-size limit (ulimit -f): a write beyond it fails with EFBIG and goes the way of a full disk, naming
  // the file, where SIGXFSZ killed the process without a word (exit 153, no summary.json).
  std::signal(SIGXFSZ, SIG_IGN);
  thread_ = std::thread([this, set] {
    const timespec tick{0, 50'000'000};
    while (!quit_.load()) {
      const int sig = sigtimedwait(&set, nullptr, &tick);
      if (sig > 0 && cb_) cb_(sig);
    }
  });
}

SignalWatcher::~SignalWatcher() {
  quit_.store(true);
  thread_.join();
}

TeardownGuard::TeardownGuard(int status, spdlog::logger& log, double limit_s) {
  dds::normal_process_priority(log);
  watchdog_ = std::thread([this, status, &log, limit_s] {
    std::unique_lock<std::mutex> lk(mu_);
    if (cv_.wait_for(lk, std::chrono::duration<double>(limit_s), [this] { return done_; })) return;
    log.error("the DDS teardown did not end within {} s; leaving with exit status {} without it", limit_s, status);
    log.flush();
    std::fflush(nullptr);
    std::_Exit(status);
  });
}

TeardownGuard::~TeardownGuard() {
  {
    std::lock_guard<std::mutex> lk(mu_);
    done_ = true;
  }
  cv_.notify_all();
  watchdog_.join();
}

core::Scenario load_scenario(NodeOptions* opts, spdlog::logger& log) {
  core::Scenario scenario = io::load_scenario(opts->scenario_path);
  if (!scenario.defaults_used.empty()) log.info("defaults used for keys the scenario omits: {}", io::join_keys(scenario.defaults_used));
  // --controller is part of the run as run (parsed and checked by parse_node_options): the scenario every
  // participant works from, records and hashes is the one with it applied.
  if (const auto kind = core::parse_controller_kind(opts->controller)) scenario.tool.controller = *kind;
  opts->scenario_hash = run_hash(scenario, *opts);
  return scenario;
}

std::string run_hash(const core::Scenario& scenario, const dds::NodeConfig& cfg) {
  // Every parameter, not the file: two launches that differ in any of them never take each other for their run.
  const nlohmann::json run = {{"parameters", io::scenario_to_json(scenario)},
                              {"mode", dds::to_string(cfg.mode)},
                              {"lease_s", cfg.lease_s},
                              {"peer_timeout_s", cfg.peer_timeout_s}};
  return io::fnv1a64_hex(run.dump());
}

}  // namespace tandem::app
