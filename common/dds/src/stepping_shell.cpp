#include "tandem/dds/stepping_shell.hpp"

#include <algorithm>
#include <cmath>

#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>

#include "tandem/dds/qos.hpp"

namespace tandem::dds {

using Clock = std::chrono::steady_clock;

Clock::duration to_period(double period_s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period_s));
}

struct Pacer::Timer {
  boost::asio::io_context io;
  boost::asio::steady_timer timer{io};
};

Pacer::Pacer(Clock::time_point t0, Clock::duration period) : t0_(t0), period_(period), timer_(std::make_unique<Timer>()) {}

Pacer::~Pacer() = default;

void Pacer::wait(std::int64_t k) {
  timer_->timer.expires_at(t0_ + k * period_);
  timer_->timer.wait();
}

void Pacer::count(std::int64_t k, NodeStats& stats) const {
  ++stats.ticks;
  stats.steps = k + 1;
  const double late_s = std::chrono::duration<double>(Clock::now() - (t0_ + (k + 1) * period_)).count();
  if (late_s > 0.0) {
    ++stats.deadline_misses;
    stats.max_overrun_s = std::max(stats.max_overrun_s, late_s);
  }
}

namespace {

// The order a lockstep error names lost peers in: a vehicle names the cable simulator first.
std::vector<Role> peers_of(Role self) {
  switch (self) {
    case Role::kBase: return {Role::kCable, Role::kTool, Role::kGroundStation};
    case Role::kTool: return {Role::kCable, Role::kBase, Role::kGroundStation};
    default: return {Role::kBase, Role::kTool, Role::kGroundStation};
  }
}

}  // namespace

ShellConfig shell_config(Role role, const NodeConfig& opts, std::int64_t steps, double period_s) {
  ShellConfig c;
  c.role = role;
  c.mode = opts.mode;
  c.steps = steps;
  c.period_s = period_s;
  c.peer_timeout_s = opts.peer_timeout_s;
  c.join_timeout_s = opts.join_timeout_s;
  c.resend_interval_s = opts.resend_interval_s;
  c.stale_after_s = opts.stale_after_s;
  c.tick_phase = role == Role::kCable ? 0.5 : 0.0;
  c.flow_controlled = role != Role::kCable;
  c.recorder_window_steps = kRecorderWindowSteps;
  return c;
}

SteppingShell::SteppingShell(const ShellConfig& cfg, NodeSync& sync, spdlog::logger& log)
    : cfg_(cfg), sync_(sync), log_(log), peers_(peers_of(cfg.role)) {}

int SteppingShell::run(RunLink& link, StepProcess& process) {
  link_ = &link;
  process_ = &process;
  std::unique_lock<std::mutex> lk(sync_.mu);
  const JoinResult join = link.join(lk, [this] { return process_->unmatched_endpoints(); });
  if (!join.ok) {
    log_.error("{}", join.error);
    // Not our run (refused): publish nothing more, no RUN_ABORT into it.
    if (!join.refused) link.finish(lk, false, join.error, stats_, 0.0, {});
    return join.exit_status();
  }
  if (cfg_.mode == Mode::kLockstep) {
    log_.info("run {} started (lockstep, {} steps)", join.run_id, cfg_.steps);
    const auto t0 = Clock::now();
    std::string error = run_lockstep(lk);
    return end_run(lk, t0, std::move(error));
  }
  log_.info("run {} started (real time, {} steps of {} s)", join.run_id, cfg_.steps, cfg_.period_s);
  // From the ground station's start time: the same instant for every participant (the cable half a period later).
  const auto t0 = join.t0 + std::chrono::duration_cast<Clock::duration>(to_period(cfg_.period_s) * cfg_.tick_phase);
  std::string error = run_realtime(lk, t0);
  return end_run(lk, t0, std::move(error));
}

// ---- lockstep ----

std::string SteppingShell::run_lockstep(std::unique_lock<std::mutex>& lk) {
  lk.unlock();
  process_->open_step(0);
  lk.lock();
  last_step_end_ = Clock::now();
  const BarrierTiming timing{std::chrono::duration<double>(cfg_.resend_interval_s),
                             std::chrono::duration<double>(cfg_.peer_timeout_s)};
  const auto st = drive_lockstep(
      lk, sync_.cv, timing, gate_, [this] { return k_; }, [this] { return k_ >= cfg_.steps || !error_.empty() || refused_locked(); },
      [this] { return may_step_locked(); }, [this](std::unique_lock<std::mutex>& l) { step_locked(l); },
      [this] { return !abort_reason_locked(true).empty(); }, [this] { process_->resend_latest(); });
  if (st == WaitStatus::kStopped) return abort_reason_locked(true);
  if (st == WaitStatus::kReady) return error_.empty() && refused_locked() ? refusal_ : error_;
  if (cfg_.flow_controlled && ready_locked()) {
    return "step " + std::to_string(k_) + ": the ground station recorded only " +
           std::to_string(link_->recorded_steps()) + " steps within " + std::to_string(cfg_.peer_timeout_s) + " s";
  }
  // Every missing input is named: a dead peer also starves the others, so the first name may not be it.
  return "step " + std::to_string(k_) + ": no " + missing_inputs_locked() + " within " +
         std::to_string(cfg_.peer_timeout_s) + " s";
}

bool SteppingShell::ready_locked() const {
  return std::all_of(inputs_.begin(), inputs_.end(), [this](const auto& in) { return in->has(k_); });
}

bool SteppingShell::may_step_locked() const {
  return ready_locked() && !refused_locked() &&
         (!cfg_.flow_controlled || k_ + 1 < link_->recorded_steps() + cfg_.recorder_window_steps);
}

std::string SteppingShell::missing_inputs_locked() const {
  std::string names;
  for (const auto& in : inputs_) {
    if (in->has(k_)) continue;
    names += (names.empty() ? "" : " nor ") + in->spec().name;
  }
  return names;
}

void SteppingShell::step_locked(std::unique_lock<std::mutex>& lk) {
  const std::int64_t k = k_;
  // Stall detector: the longest time between two steps, logged at the end.
  if (const double w = std::chrono::duration<double>(Clock::now() - last_step_end_).count(); w > longest_wait_s_) {
    longest_wait_s_ = w;
    longest_wait_step_ = k;
  }
  for (const auto& in : inputs_) in->take(k, true, false, 0.0);
  lk.unlock();
  std::string error = run_step(k);
  lk.lock();
  error_ = std::move(error);
  k_ = k + 1;
  for (const auto& in : inputs_) in->set_floor(k_);
  stats_.steps = k_;
  const bool more = error_.empty() && k_ < cfg_.steps;
  if (!more) gate_.close();
  lk.unlock();
  if (more) process_->open_step(k + 1);  // the exchange's critical path first, the recorder's outputs after
  process_->close_step(k);
  lk.lock();
  last_step_end_ = Clock::now();
}

std::string SteppingShell::run_step(std::int64_t k) {
  std::string error = process_->step(k);
  // What the step used is checked in both modes (an estimate replaces what it must not use).
  for (const auto& in : inputs_) {
    if (in->on_estimate()) continue;
    if (std::string e = in->taken_error(); !e.empty()) return e + " at step " + std::to_string(k);
  }
  return error;
}

// ---- real time ----

std::string SteppingShell::run_realtime(std::unique_lock<std::mutex>& lk, Clock::time_point t0) {
  Pacer pacer(t0, to_period(cfg_.period_s));
  // A stopped stream does not end a real-time run (a vehicle in flight keeps flying): the step uses the last
  // sample, or the process's estimate (OnStale::kEstimate).
  std::vector<StaleWatch> watches;
  for (const auto& in : inputs_)
    watches.emplace_back(stale_steps(), in->spec().name, in->spec().stop_note, in->spec().back_note);
  const auto have_inputs = [this] {
    return std::all_of(inputs_.begin(), inputs_.end(), [](const auto& in) { return in->has_latest(); });
  };
  std::string error;
  for (std::int64_t k = 0; k < cfg_.steps; ++k) {
    lk.unlock();
    pacer.wait(k);
    process_->open_step(k);
    lk.lock();
    if (k == 0) {  // the first samples need our first output: tick 0 waits for them (bounded)
      sync_.cv.wait_for(lk, std::chrono::duration<double>(cfg_.peer_timeout_s),
                        [&] { return have_inputs() || !abort_reason_locked(false).empty(); });
    }
    if (error = abort_reason_locked(false); !error.empty()) break;
    const auto missing = std::find_if(inputs_.begin(), inputs_.end(), [](const auto& in) { return !in->has_latest(); });
    if (missing != inputs_.end()) {
      error = "no " + (*missing)->spec().name + " within " + std::to_string(cfg_.peer_timeout_s) + " s of the start";
      break;
    }
    for (std::size_t i = 0; i < inputs_.size(); ++i) {
      InputPort& in = *inputs_[i];
      const bool stopped = watches[i].update(k, in.latest_step(), log_, [&] { return link_->lost_peer({in.spec().from}); });
      in.on_estimate_ = stopped && in.spec().on_stale == OnStale::kEstimate;
      in.take(k, false, !stopped, cfg_.period_s);
      if (!in.on_estimate_) count_age(k, in.latest_step());
    }
    lk.unlock();
    error = run_step(k);
    process_->close_step(k);
    lk.lock();
    pacer.count(k, stats_);
    if (!error.empty()) break;
  }
  return error;
}

std::int64_t SteppingShell::stale_steps() const {
  return std::max<std::int64_t>(1, std::llround(cfg_.stale_after_s / cfg_.period_s));
}

void SteppingShell::count_age(std::int64_t k, std::int64_t sample_step) {
  const double age_s = sample_age_s(k, sample_step, cfg_.period_s);
  stats_.max_sample_age_s = std::max(stats_.max_sample_age_s, age_s);
  stats_.sum_sample_age_s += age_s;
  ++stats_.age_samples;
}

// ---- both modes ----

std::string SteppingShell::abort_reason_locked(bool lost_peers_end_the_run) const {
  if (sync_.interrupted.load()) return "interrupted";
  if (const auto stop = link_->stop()) return "stopped by the ground station: " + stop->message;
  if (!lost_peers_end_the_run) return "";
  return link_->lost_peer(peers_);
}

int SteppingShell::end_run(std::unique_lock<std::mutex>& lk, Clock::time_point t0, std::string error) {
  stats_.wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  stats_.dropped = drops_.dropped();
  stats_.duplicates = drops_.duplicate;
  stats_.stale = drops_.stale;
  if (!error.empty()) {
    if (const auto stop = link_->stop(); stop && stop->ok) {  // the operator's stop: not a failure
      log_.info("stopped by the ground station at step {}: {}", stats_.steps, stop->message);
      error.clear();
    }
  }
  process_->log_end(log_, stats_);
  const bool ok = error.empty();
  const bool lockstep = cfg_.mode == Mode::kLockstep;
  if (!ok) {
    log_.error("run failed: {}", error);
  } else if (lockstep) {
    log_.info("done: {} steps in {:.3f} s ({:.0f} steps/s); longest step wait {:.1f} ms (step {})", stats_.steps,
              stats_.wall_time_s, static_cast<double>(stats_.steps) / stats_.wall_time_s, longest_wait_s_ * 1e3,
              longest_wait_step_);
  } else {
    log_.info("done: {} ticks, {} deadline misses (worst {:.4f} s late), max sample age {:.4f} s", stats_.ticks,
              stats_.deadline_misses, stats_.max_overrun_s, stats_.max_sample_age_s);
  }
  // Lockstep: a peer may still miss our last output.
  std::function<void()> resend;
  if (lockstep) resend = [this] { process_->resend_latest(); };
  link_->finish(lk, ok, ok ? "done" : error, stats_, cfg_.join_timeout_s, resend);
  return ok ? 0 : 1;
}

}  // namespace tandem::dds
