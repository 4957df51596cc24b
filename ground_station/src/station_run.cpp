// StationNode<D>'s run, on the run thread (once for both dimensions; what differs is at the end): wait for the peers, open the run folder, start (or rejoin), record what
// the step assembly releases, stop, gather the reports and write the summary.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "station_node.hpp"
#include "tandem/core/controller_kind.hpp"
#include "tandem/ground_station/station_folder.hpp"
#include "tandem/io/plot.hpp"
#include "tandem/io/run_folder.hpp"

namespace tandem::ground_station {

namespace td = tandem::dds;
using Clock = std::chrono::steady_clock;

namespace {

const td::Role kPeers[] = {td::Role::kBase, td::Role::kTool, td::Role::kCable};

PeerRunState state_of(msg::RunState s) {
  switch (s) {
    case msg::RUN_ANNOUNCE: return PeerRunState::kAnnounce;
    case msg::RUN_READY: return PeerRunState::kReady;
    case msg::RUN_START: return PeerRunState::kStart;
    case msg::RUN_STOP: return PeerRunState::kStop;
    case msg::RUN_DONE: return PeerRunState::kDone;
    case msg::RUN_ABORT: return PeerRunState::kAbort;
    case msg::RUN_RUNNING: return PeerRunState::kRunning;
  }
  return PeerRunState::kAnnounce;
}

PeerCounters counters_of(const msg::RunControl& m) {
  return {m.ok(),           m.message().to_string(), m.step(),          m.dropped_samples(),   m.duplicate_samples(),
          m.resends(),      m.deadline_misses(),     m.ticks(),         m.max_overrun_s(),     m.max_sample_age_s(),
          m.mean_sample_age_s(), m.wall_time_s(),    m.stale_samples()};
}

}  // namespace

template <class D>
Peers StationNode<D>::peers_locked() const {
  Peers out;
  for (int i = 0; i < kPeerCount; ++i) {
    const td::PeerState& p = session_->peer(kPeers[i]);
    PeerView& v = out[static_cast<std::size_t>(i)];
    v.name = td::participant_name(kPeers[i]);
    v.discovered = p.discovered;
    v.lost = p.lost;
    v.lost_detail = p.lost_detail;
    v.left = p.left;
    v.other_run = p.other_run;
    if (p.lost) v.lost_for_s = std::chrono::duration<double>(Clock::now() - p.lost_at).count();
    if (const auto& m = p.last) {
      v.last = PeerAnnouncement{state_of(m->state()), m->scenario_hash().to_string(), m->mode().to_string(),
                                m->run_id().to_string(), m->message().to_string(), m->start_time_ns(),
                                m->controller().to_string()};
    }
  }
  return out;
}

template <class D>
std::string StationNode<D>::wait_for_peers(std::unique_lock<std::mutex>& lk) {
  const auto began = Clock::now();
  log_.info("waiting for tandem-base-uav, tandem-tool-uav, tandem-cable-sim on domain {} (scenario {} {})",
            opts_.domain, scenario_.name, hash_);
  PeerWait wait({opts_.scenario_hash, opts_.scenario_path, td::to_string(opts_.mode), opts_.join_timeout_s,
                 core::to_string(scenario_.tool.controller)});
  for (;;) {
    WaitObservation obs;
    obs.interrupted = sync_.interrupted.load();
    obs.role_holder = session_->role_holder();
    obs.peers = peers_locked();
    obs.vehicle_streams_matched = streams_->vehicle_streams_matched();
    obs.cable_stream_matched = streams_->cable_stream_matched();
    obs.endpoints_matched = endpoints_matched();
    obs.elapsed_s = std::chrono::duration<double>(Clock::now() - began).count();
    const WaitDecision d = wait.look(obs);
    if (!d.waiting_for.empty()) log_.info("waiting for: {}", d.waiting_for);
    switch (d.action) {
      case WaitDecision::Action::kWait:
        break;
      case WaitDecision::Action::kStart:
        return "";
      case WaitDecision::Action::kRejoin:
        rejoin_ = d.rejoin;
        return "";
      case WaitDecision::Action::kGiveUp:
        foreign_run_ = d.foreign;
        return d.error;
    }
    sync_.cv.wait_for(lk, std::chrono::milliseconds(50));
  }
}

template <class D>
void StationNode<D>::close_recorder() {
  recorder_->close();
}

template <class D>
std::string StationNode<D>::write_rows_planned(std::vector<Record>&& rows, std::vector<PlanChange>&& changes,
                                               const std::function<std::string(std::vector<Record>&&)>& write) {
  // A plan applied at step k is drawn from row k on; the rows before k are written with the plan before it.
  // A change for a step already written (the plan came after its row) applies from the next row.
  auto batch = [&](std::size_t from, std::size_t to) {
    return write({std::make_move_iterator(rows.begin() + from), std::make_move_iterator(rows.begin() + to)});
  };
  std::size_t done = 0;
  for (PlanChange& c : changes) {
    std::size_t end = done;
    while (end < rows.size() && rows[end].step() < c.from_step) ++end;
    if (end > done) {
      if (std::string e = batch(done, end); !e.empty()) return e;
      done = end;
    }
    recorder_->set_desired_path(std::move(c.path));
  }
  if (done == 0) return write(std::move(rows));
  return done < rows.size() ? batch(done, rows.size()) : "";
}

template <class D>
std::string StationNode<D>::write_events(std::vector<io::live::Event> events) {
  if (events.empty()) return "";
  try {
    for (const io::live::Event& e : events) recorder_->record_event(e);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

template <class D>
void StationNode<D>::gather_reports(std::unique_lock<std::mutex>& lk) {
  const auto give_up = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                          std::chrono::duration<double>(opts_.peer_timeout_s + 1.0));
  while (!reports_in(peers_locked()) && Clock::now() < give_up) sync_.cv.wait_for(lk, std::chrono::milliseconds(20));
}

template <class D>
ReportInputs StationNode<D>::report_inputs_locked(bool ok, const std::string& error, bool operator_stop) const {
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

template <class D>
std::string StationNode<D>::open_recorder() {
  if (dir_.empty()) {
    try {
      dir_ = io::make_unique_run_folder("runs", "");
    } catch (const std::exception& e) {
      folder_refused_ = true;  // a folder that cannot be created: a configuration error
      return e.what();
    }
  }
  const RunInfo info{run_id_, scenario_.name, hash_, td::to_string(opts_.mode), start_ns_};
  BasicOpenedFolder<D> f = open_station_folder<D>(dir_, scenario_, info, rejoin_.has_value(), overwrite_, &folder_lock_);
  folder_refused_ = f.refused;
  recorder_ = std::move(f.recorder);
  resumed_rows_ = f.rows_on_disk;
  return f.error;
}

template <class D>
bool StationNode<D>::submit_commands_file() {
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

template <class D>
int StationNode<D>::run() {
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
  run_id_ = rejoin_ ? rejoin_->run_id : io::time_now("%Y%m%d-%H%M%S");
  dir_ = opts_.out_dir;  // without --out: a new folder, unique even for stations started in the same second
  // Real time: step 0 runs at the same instant everywhere, a little after the start reaches everyone.
  start_ns_ = rejoin_ ? rejoin_->start_time_ns
                      : td::system_now_ns() + (opts_.mode == td::Mode::kRealtime ? 100'000'000 : 0);
  const auto t0 = td::steady_from_system_ns(start_ns_);
  if (rejoin_) {
    joined_at_step_ = joined_at_step(std::chrono::duration<double>(Clock::now() - t0).count(), scenario_.control_period_s);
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
  if (live_)
    live_->notice(0, std::string(rejoin_ ? "rejoined " : "running ") + scenario_.name + " (" + td::to_string(opts_.mode) +
                         "): " + std::to_string(scenario_.steps()) + " steps, run " + run_id_);
  lk.lock();
  bool operator_stop = false;
  std::string error = record(lk, &operator_stop);
  if (error.empty()) error = alarms_.completion_error();
  wall_time_s_ = std::chrono::duration<double>(Clock::now() - t0).count();
  phase_ = Phase::kOver;
  std::vector<io::live::Event> events;
  events.swap(events_);
  lk.unlock();
  if (const std::string e = write_events(std::move(events)); error.empty()) error = e;
  try {
    close_recorder();  // checked: rows that did not reach the disk fail the run
  } catch (const std::exception& e) {
    if (error.empty()) error = e.what();
  }
  const bool ok = error.empty();
  session_->set_progress(assembly_.next(), assembly_.latest_t_s());
  session_->publish(msg::RUN_STOP, ok ? (operator_stop ? "stopped by the operator" : "run complete") : error, ok);
  if (!ok) log_.error("run failed: {}", error);
  lk.lock();
  gather_reports(lk);
  nlohmann::json extra = report_extras(report_inputs_locked(ok, error, operator_stop), alarms_, desk_->log());
  // The plans the tool flew, as it published them (from which step, set by which command, the path drawn).
  extra["plans"] = plans_;
  if (plans_refused_ > 0) extra["plans_refused"] = plans_refused_;
  // As tandem-sim's summary: what the recorder adds in D (3-D: the steps at which a bound acted).
  extra["runs"][controller_.empty() ? "unknown" : controller_].update(io::recorder_summary(*recorder_, scenario_));
  if (live_) {
    extra["live"] = live_->stats();
    live_->notice(ok ? 0 : 2, ok ? (operator_stop ? "run stopped by the operator" : "run complete") : "RUN FAILED: " + error);
  }
  lk.unlock();
  return finish(ok, error, extra);
}

template <class D>
int StationNode<D>::finish(bool ok, const std::string& error, const nlohmann::json& extra) {
  const io::TrackingMetrics m = recorder_->metrics();
  const std::string name = controller_.empty() ? "unknown" : controller_;
  std::string output_error;  // summary.json or tracking.gp not written: the run failed too
  try {
    io::write_summary(dir_, scenario_, {{name, m}}, extra);
    std::string why;
    if (!draw_tracking(name, &why)) log_.warn("no tracking.png: {}", why);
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

template <>
bool StationNode<core::Planar>::draw_tracking(const std::string& name, std::string* why) const {
  return io::write_tracking_plot(dir_ / "tracking.png", {{name, dir_}}, why);
}

template <>
bool StationNode<core::Spatial>::draw_tracking(const std::string& name, std::string* why) const {
  return io::write_tracking_plot3(dir_ / "tracking.png", {{name, dir_}}, cable_snapshots_, why);
}

// The members of this file, once per dimension (station_node.cpp instantiates its own).
#define TANDEM_STATION_RUN(D)                                                                                 \
  template Peers StationNode<D>::peers_locked() const;                                                        \
  template std::string StationNode<D>::wait_for_peers(std::unique_lock<std::mutex>&);                        \
  template void StationNode<D>::close_recorder();                                                             \
  template std::string StationNode<D>::write_rows_planned(std::vector<Record>&&, std::vector<PlanChange>&&,   \
                                                          const std::function<std::string(std::vector<Record>&&)>&); \
  template std::string StationNode<D>::write_events(std::vector<io::live::Event>);                            \
  template void StationNode<D>::gather_reports(std::unique_lock<std::mutex>&);                                \
  template ReportInputs StationNode<D>::report_inputs_locked(bool, const std::string&, bool) const;           \
  template std::string StationNode<D>::open_recorder();                                                       \
  template bool StationNode<D>::submit_commands_file();                                                       \
  template int StationNode<D>::run();                                                                         \
  template int StationNode<D>::finish(bool, const std::string&, const nlohmann::json&);
TANDEM_STATION_RUN(core::Planar)
TANDEM_STATION_RUN(core::Spatial)
#undef TANDEM_STATION_RUN

}  // namespace tandem::ground_station
