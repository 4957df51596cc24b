// StationNode's run, on the run thread: wait for the peers, open the run folder, start (or rejoin), record what
// the step assembly releases, stop, gather the reports and write the summary.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>

#include "station_node.hpp"
#include "tandem/ground_station/station_folder.hpp"
#include "tandem/io/run_folder.hpp"

namespace tandem::ground_station {

namespace td = tandem::dds;
using Clock = std::chrono::steady_clock;

namespace {

const td::Role kPeers[] = {td::Role::kBase, td::Role::kTool, td::Role::kCable};
const td::Role kStreamRole[kStreams] = {td::Role::kBase, td::Role::kTool, td::Role::kCable, td::Role::kTool};

std::string timestamp_run_id() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", &tm);
  return buf;
}

PeerCounters counters_of(const msg::RunControl& m) {
  return {m.ok(), m.message().to_string(), m.step(), m.dropped_samples(), m.duplicate_samples(), m.resends(),
          m.deadline_misses(), m.ticks(), m.max_overrun_s(), m.max_sample_age_s(), m.mean_sample_age_s(),
          m.wall_time_s()};
}

}  // namespace

std::string StationNode::wait_for_peers(std::unique_lock<std::mutex>& lk) {
  const auto give_up = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                          std::chrono::duration<double>(opts_.join_timeout_s));
  log_.info("waiting for tandem-base-uav, tandem-tool-uav, tandem-cable-sim on domain {} (scenario {} {})",
            opts_.domain, scenario_.name, hash_);
  std::string last_missing;
  std::optional<Clock::time_point> running_seen;
  for (;;) {
    std::optional<msg::RunControl> running;  // a peer's RUN_RUNNING: a real-time run is in progress
    if (sync_.interrupted.load()) return "interrupted while waiting for the participants";
    if (std::string holder = session_->role_holder(); !holder.empty()) {
      foreign_run_ = true;  // another live ground station runs this domain's run: leave it alone
      return holder + "; this ground station leaves it alone";
    }
    // Missing: not announced (the cause); not ready: announced, waiting for their own peers (a consequence).
    std::vector<std::string> missing, not_ready;
    for (td::Role r : kPeers) {
      const auto& p = session_->peer(r);
      const std::string name = td::participant_name(r);
      if (!p.announced()) {
        missing.push_back(name + (p.discovered ? " (discovered, no announcement)" : " (not seen)"));
        continue;
      }
      if (p.last->scenario_hash().to_string() != hash_) {
        return name + " runs scenario " + p.last->scenario_hash().to_string() + ", the ground station " + hash_ +
               " (" + opts_.scenario_path + "): every participant must load the same scenario";
      }
      if (p.last->mode().to_string() != td::to_string(opts_.mode)) {
        return name + " runs in " + p.last->mode().to_string() + " mode, the ground station in " +
               td::to_string(opts_.mode);
      }
      if (p.last->state() == msg::RUN_ABORT) return name + " gave up: " + p.last->message().to_string();
      if (p.last->state() == msg::RUN_RUNNING) {
        if (opts_.mode == td::Mode::kLockstep) {
          foreign_run_ = true;
          return name + " is already stepping lockstep run " + p.last->run_id().to_string() +
                 " (a lockstep run stops once it loses its ground station; start the participants again); "
                 "this ground station leaves it alone";
        }
        if (!running) running = p.last;
        else if (running->run_id() != p.last->run_id())
          return "participants run different runs (" + running->run_id().to_string() + ", " + p.last->run_id().to_string() + ")";
        continue;
      }
      if (p.last->state() != msg::RUN_READY) not_ready.push_back(name);
    }
    // A real-time run in progress (this ground station was restarted): rejoin it once both vehicles are seen
    // running and the recorder's readers of their states have matched; the cable simulator is waited for
    // briefly (it may be the one that is gone: then its stream raises the alarm).
    if (running) {
      const auto& base = session_->peer(td::Role::kBase);
      const auto& tool = session_->peer(td::Role::kTool);
      const bool vehicles = base.in_state(msg::RUN_RUNNING) && tool.in_state(msg::RUN_RUNNING) &&
                            vehicle_reader_->matched() >= 1 && tool_vehicle_reader_->matched() >= 1 &&
                            telemetry_reader_->matched() >= 1;
      if (!running_seen) running_seen = Clock::now();
      const bool cable = session_->peer(td::Role::kCable).in_state(msg::RUN_RUNNING) && cable_reader_->matched() >= 1;
      if (vehicles && (cable || Clock::now() - *running_seen > std::chrono::seconds(2))) {
        rejoin_ = running;
        return "";
      }
    }
    if (running) not_ready.push_back("rejoining run " + running->run_id().to_string() + ": the vehicles' streams");
    if (missing.empty() && not_ready.empty() && !endpoints_matched()) not_ready.push_back("the ground station's endpoints");
    if (missing.empty() && not_ready.empty()) return "";
    auto join = [](const std::vector<std::string>& v) {
      std::string out;
      for (const auto& x : v) out += (out.empty() ? "" : ", ") + x;
      return out;
    };
    std::string list = missing.empty() ? "nobody missing" : join(missing);
    if (!not_ready.empty()) list += "; not ready yet: " + join(not_ready) + (missing.empty() ? "" : " (waiting for their peers)");
    if (list != last_missing) {
      log_.info("waiting for: {}", list);
      last_missing = list;
    }
    if (Clock::now() >= give_up) {
      return "timed out after " + std::to_string(static_cast<int>(opts_.join_timeout_s)) + " s waiting for: " + list;
    }
    sync_.cv.wait_for(lk, std::chrono::milliseconds(50));
  }
}

void StationNode::update_alarms_locked(std::int64_t now_step) {
  std::array<StreamLoss, kStreams> loss;
  for (int st = 0; st < kStreams; ++st) {
    const auto& peer = session_->peer(kStreamRole[st]);
    loss[st] = {peer.lost, peer.lost_detail};
  }
  for (const AlarmChange& c : alarms_.update(now_step, assembly_.last_steps(), loss)) {
    if (c.raised) {
      log_.error("{}", c.text);
      std::printf("%s\n", c.text.c_str());
      std::fflush(stdout);
    } else {
      log_.info("{}", c.text);
    }
  }
}

std::string StationNode::record(std::unique_lock<std::mutex>& lk, bool* operator_stop) {
  const std::int64_t n = scenario_.steps();
  const bool realtime = opts_.mode == td::Mode::kRealtime;
  // A healthy peer reports a stall itself within its peer timeout; this is the backstop.
  const auto stall = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(opts_.peer_timeout_s + 1.0));
  // The peers that may still send: once none is left (each lost or done), what is held is all there will be.
  auto all_finished = [this] {
    for (td::Role r : kPeers) {
      const auto& p = session_->peer(r);
      if (!(p.lost || p.in_state(msg::RUN_DONE) || p.in_state(msg::RUN_ABORT))) return false;
    }
    return true;
  };
  auto last_progress = Clock::now();
  while (assembly_.next() < n) {
    const std::int64_t newest = assembly_.newest();
    const bool finished = realtime && all_finished();
    const std::vector<io::PartialRecord> ready = assembly_.release(finished);
    if (realtime && newest >= 0) update_alarms_locked(newest);
    if (!ready.empty()) {
      const std::int64_t next = assembly_.next();
      const double latest_t_s = assembly_.latest_t_s();
      lk.unlock();
      const std::string error = write_rows(*recorder_, ready);
      if (next / td::kRecorderProgressEvery != reported_ / td::kRecorderProgressEvery) {
        // Progress for the vehicles' flow control.
        reported_ = next;
        session_->set_progress(reported_, latest_t_s);
        session_->publish(msg::RUN_START, "recording", true);
      }
      lk.lock();
      last_progress = Clock::now();
      if (!error.empty()) return error;
      continue;
    }
    if (stop_requested_) {
      *operator_stop = true;
      return "";
    }
    if (sync_.interrupted.load()) return "interrupted at step " + std::to_string(assembly_.next());
    for (td::Role r : kPeers) {
      const auto& p = session_->peer(r);
      if (p.in_state(msg::RUN_ABORT)) return std::string(td::participant_name(r)) + " stopped: " + p.last->message().to_string();
    }
    if (!realtime) {
      if (std::string lost = session_->lost_peer({td::Role::kBase, td::Role::kTool, td::Role::kCable}); !lost.empty())
        return "lost " + lost;
    } else if (finished && assembly_.next() < n && !assembly_.holding()) {
      // Real time: a lost peer raises its streams' alarms and the run goes on, unless nobody is left to step it.
      return "every participant is gone or done at step " + std::to_string(assembly_.next()) + " of " + std::to_string(n);
    }
    if (Clock::now() - last_progress > stall) {
      return "no progress for " + std::to_string(opts_.peer_timeout_s + 1.0) + " s at step " +
             std::to_string(assembly_.next()) + ": missing " + assembly_.missing_for(assembly_.next());
    }
    sync_.cv.wait_for(lk, std::chrono::milliseconds(realtime ? 10 : 50));
  }
  return "";
}

void StationNode::gather_reports(std::unique_lock<std::mutex>& lk) {
  const auto give_up = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                          std::chrono::duration<double>(opts_.peer_timeout_s + 1.0));
  auto all_in = [this] {
    for (td::Role r : kPeers) {
      const auto& p = session_->peer(r);
      if (!(p.in_state(msg::RUN_DONE) || p.in_state(msg::RUN_ABORT) || p.lost || !p.announced())) return false;
    }
    return true;
  };
  while (!all_in() && Clock::now() < give_up) sync_.cv.wait_for(lk, std::chrono::milliseconds(20));
}

ReportInputs StationNode::report_inputs_locked(bool ok, const std::string& error, bool operator_stop) const {
  ReportInputs in;
  in.mode = td::to_string(opts_.mode);
  in.run_id = run_id_;
  in.domain = opts_.domain;
  in.controller = controller_;
  in.ok = ok;
  in.error = error;
  in.operator_stop = operator_stop;
  in.steps = scenario_.steps();
  in.steps_recorded = assembly_.next();
  in.wall_time_s = wall_time_s_;
  in.control_period_s = scenario_.control_period_s;
  in.drops = {drops_.dropped(), drops_.duplicate, drops_.non_finite, drops_.out_of_range, drops_.bad_time, drops_.bad_id};
  for (td::Role r : kPeers) {
    const auto& p = session_->peer(r);
    PeerReport rep{td::participant_name(r), p.in_state(msg::RUN_DONE) || p.in_state(msg::RUN_ABORT), std::nullopt, std::nullopt};
    if (p.last) rep.counters = counters_of(*p.last);
    if (p.lost) rep.lost = p.lost_detail;
    in.peers.push_back(rep);
  }
  in.steps_missing = assembly_.steps_missing();
  in.row_gaps = recorder_ ? recorder_->gaps() : io::RowGaps{};
  in.estimated_steps = assembly_.estimated_steps();
  if (rejoin_) in.rejoined_at_step = joined_at_step_;
  in.rows_on_disk_before = resumed_rows_;
  return in;
}

std::string StationNode::open_recorder() {
  if (dir_.empty()) {
    try {
      dir_ = io::make_unique_run_folder("runs", "");
    } catch (const std::exception& e) {
      folder_refused_ = true;  // a folder that cannot be created: a configuration error
      return e.what();
    }
  }
  const RunInfo info{run_id_, scenario_.name, hash_, td::to_string(opts_.mode), start_ns_};
  OpenedFolder f = open_station_folder(dir_, scenario_, info, rejoin_.has_value(), overwrite_, &folder_lock_);
  folder_refused_ = f.refused;
  recorder_ = std::move(f.recorder);
  resumed_rows_ = f.rows_on_disk;
  return f.error;
}

bool StationNode::submit_commands_file() {
  std::ifstream f(opts_.commands_file);
  if (!f) return false;
  int lineno = 0;
  for (std::string line; std::getline(f, line);) {
    ++lineno;
    const std::string where = opts_.commands_file + ":" + std::to_string(lineno) + ": ";
    submit(line, [where](const std::string& s) {
      std::printf("%s%s\n", where.c_str(), s.c_str());
      std::fflush(stdout);
    });
  }
  return true;
}

namespace {
// A commands file is read whole before the start: bounded like a scenario file, checked before anything joins.
constexpr std::uintmax_t kMaxCommandsFileBytes = 1024 * 1024;

std::string check_commands_file(const std::string& path) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) return "cannot read commands file '" + path + "': " + ec.message();
  if (size > kMaxCommandsFileBytes)
    return "commands file '" + path + "' of " + std::to_string(size) + " bytes: at most " +
           std::to_string(kMaxCommandsFileBytes) + " (1 MiB)";
  if (!std::ifstream(path)) return "cannot read commands file '" + path + "'";
  return "";
}
}  // namespace

int StationNode::run() {
  if (!opts_.commands_file.empty()) {
    if (const std::string why = check_commands_file(opts_.commands_file); !why.empty()) {
      log_.error("{}", why);
      std::fprintf(stderr, "tandem-ground-station: %s\n", why.c_str());
      return 2;  // a configuration error, found before this station takes part in anything
    }
  }
  if (!opts_.out_dir.empty()) {  // the default folder is named by the run id, claimed once it is known
    const FolderResult claim =
        claim_station_folder(opts_.out_dir, opts_.mode == td::Mode::kRealtime, overwrite_, &folder_lock_);
    if (!claim.error.empty()) {
      log_.error("{}", claim.error);
      std::fprintf(stderr, "tandem-ground-station: %s\n", claim.error.c_str());
      // No RUN_STOP: the folder may be another run's, whose participants on this domain must not be stopped.
      return claim.refused ? 2 : 1;
    }
  }
  session_->publish(msg::RUN_ANNOUNCE, "waiting for the participants", true);
  std::unique_lock<std::mutex> lk(sync_.mu);
  if (std::string why = wait_for_peers(lk); !why.empty()) {
    phase_ = Phase::kOver;
    const bool foreign = foreign_run_;
    lk.unlock();
    log_.error("{}", why);
    std::fprintf(stderr, "tandem-ground-station: %s\n", why.c_str());
    // A run in progress that is not ours: no stop, no command, nothing more published into it.
    if (foreign) return 2;
    session_->publish(msg::RUN_STOP, why, false);
    return 1;
  }
  session_->lock_peers();  // the peers accepted now are the run's
  controller_ = session_->peer(td::Role::kTool).last->controller().to_string();
  run_id_ = rejoin_ ? rejoin_->run_id().to_string() : timestamp_run_id();
  dir_ = opts_.out_dir;  // without --out: a new folder, unique even for stations started in the same second
  // Real time: step 0 runs at the same instant everywhere, a little after the start reaches everyone.
  start_ns_ = rejoin_ ? rejoin_->start_time_ns()
                      : td::system_now_ns() + (opts_.mode == td::Mode::kRealtime ? 100'000'000 : 0);
  const auto t0 = td::steady_from_system_ns(start_ns_);
  if (rejoin_) {
    joined_at_step_ = std::max<std::int64_t>(
        0, static_cast<std::int64_t>(std::chrono::duration<double>(Clock::now() - t0).count() / scenario_.control_period_s));
    alarms_.joined_at(joined_at_step_);
  }
  lk.unlock();
  if (std::string why = open_recorder(); !why.empty()) {
    log_.error("{}", why);
    std::fprintf(stderr, "tandem-ground-station: %s\n", why.c_str());
    // Rejoining, the participants keep their run: a stop from here would end it for a folder mistake.
    if (!rejoin_) session_->publish(msg::RUN_STOP, why, false);
    return folder_refused_ ? 2 : 1;
  }
  if (!opts_.commands_file.empty() && rejoin_) {
    log_.warn("commands file {} not sent: rejoining run {}, whose start already had them", opts_.commands_file, run_id_);
  } else if (!opts_.commands_file.empty() && !submit_commands_file()) {
    const std::string why = "cannot read commands file '" + opts_.commands_file + "'";
    log_.error("{}", why);
    session_->publish(msg::RUN_STOP, why, false);
    return 1;
  }
  session_->set_run_id(run_id_);
  lk.lock();
  phase_ = Phase::kRunning;
  assembly_.continue_from(resumed_rows_);  // continue after the rows on disk
  lk.unlock();
  if (rejoin_) {
    log_.info("rejoining run {} (real time) at step {} into {}; {} steps already on disk", run_id_, joined_at_step_,
              dir_.string(), resumed_rows_);
    std::printf("rejoining %s run %s at step %lld of %lld, recording into %s\n", scenario_.name.c_str(), run_id_.c_str(),
                static_cast<long long>(joined_at_step_), scenario_.steps(), dir_.string().c_str());
  } else {
    log_.info("all participants ready (tool controller {}); starting run {} in {} mode into {}", controller_, run_id_,
              td::to_string(opts_.mode), dir_.string());
    std::printf("running %s: %lld steps, %s, recording into %s\n", scenario_.name.c_str(), scenario_.steps(),
                td::to_string(opts_.mode), dir_.string().c_str());
  }
  std::fflush(stdout);
  session_->set_start_time_ns(start_ns_);
  session_->publish(msg::RUN_START, rejoin_ ? "rejoined" : "start", true);
  lk.lock();
  bool operator_stop = false;
  std::string error = record(lk, &operator_stop);
  if (error.empty()) error = alarms_.completion_error();
  wall_time_s_ = std::chrono::duration<double>(Clock::now() - t0).count();
  phase_ = Phase::kOver;
  lk.unlock();
  try {
    recorder_->close();  // checked: rows that did not reach the disk fail the run
  } catch (const std::exception& e) {
    if (error.empty()) error = e.what();
  }
  const bool ok = error.empty();
  session_->set_progress(assembly_.next(), assembly_.latest_t_s());
  session_->publish(msg::RUN_STOP, ok ? (operator_stop ? "stopped by the operator" : "run complete") : error, ok);
  if (!ok) log_.error("run failed: {}", error);
  lk.lock();
  gather_reports(lk);
  const nlohmann::json extra = report_extras(report_inputs_locked(ok, error, operator_stop), alarms_, command_log_);
  lk.unlock();
  return finish(ok, error, extra);
}

int StationNode::finish(bool ok, const std::string& error, const nlohmann::json& extra) {
  const io::TrackingMetrics m = recorder_->metrics();
  const std::string name = controller_.empty() ? "unknown" : controller_;
  std::string output_error;  // summary.json or tracking.gp not written: the run failed too
  try {
    io::write_summary(dir_, scenario_, {{name, m}}, extra);
    std::string why;
    if (!io::write_tracking_plot(dir_ / "tracking.png", {{name, dir_}}, &why)) log_.warn("no tracking.png: {}", why);
  } catch (const std::exception& e) {
    output_error = e.what();
    log_.error("{}", output_error);
  }
  const std::string failure = ok ? output_error : error;
  const ConsoleInputs console{scenario_.name, hash_, scenario_.steps(), name, m, failure,
                              std::filesystem::absolute(dir_).string()};
  std::fputs(console_summary(console, extra).c_str(), stdout);
  std::fflush(stdout);
  if (!failure.empty()) std::fprintf(stderr, "tandem-ground-station: %s\n", failure.c_str());
  return failure.empty() ? 0 : 1;
}

}  // namespace tandem::ground_station
