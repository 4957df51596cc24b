#include "tandem/dds/stepping_node.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>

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

CommandAcks::CommandAcks(Participant& p, Role responder) : writer_(p, kCommandAckTopic, command_writer_qos()) {
  msg_.responder_role(static_cast<std::uint8_t>(responder));
}

void CommandAcks::send(std::uint64_t id, std::int64_t step, double t_s, const core::CommandResult& r,
                       spdlog::logger& log) {
  msg_.command_id(id);
  msg_.step(step);
  msg_.t_s(t_s);
  msg_.accepted(r.accepted);
  msg_.reason(r.reason.substr(0, 250));
  if (!writer_.write(msg_)) log.warn("command {}: ack not sent", id);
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

SteppingNode::SteppingNode(Role role, const NodeConfig& opts, const core::Scenario& scenario, NodeSync& sync,
                           spdlog::logger& log, const std::string& controller)
    : opts_(opts), scenario_(scenario), sync_(sync), log_(log), hash_(opts.scenario_hash),
      peers_(peers_of(role)), flow_controlled_(role != Role::kCable) {
  limits_ = sample_limits(scenario);
  ParticipantConfig cfg;
  cfg.name = participant_name(role);
  cfg.domain = opts.domain;
  cfg.role_slot = static_cast<int>(role);
  cfg.profile_file = opts.dds_profile;
  cfg.security_dir = opts.security_dir;
  cfg.security_role = security_role(role);
  participant_ = std::make_unique<Participant>(cfg);
  log_.info("DDS participant '{}' on domain {}; QoS: {}", cfg.name, cfg.domain, participant_->qos_origin());
  session_ = std::make_unique<Session>(*participant_, role, sync_.mu, sync_.cv, log_);
  session_->set_identity(hash_, opts.mode, controller);
}

SteppingNode::~SteppingNode() {
  // The node has destroyed its endpoints already.
  session_.reset();
  participant_.reset();
}

bool SteppingNode::may_step_locked() const {
  return ready_locked() && (!flow_controlled_ || k_ + 1 < session_->recorded_steps() + kRecorderWindowSteps);
}

std::string SteppingNode::drive_locked(std::unique_lock<std::mutex>& lk) {
  const BarrierTiming timing{std::chrono::duration<double>(opts_.resend_interval_s),
                             std::chrono::duration<double>(opts_.peer_timeout_s)};
  const std::int64_t n = scenario_.steps();
  const auto st = drive_lockstep(
      lk, sync_.cv, timing, gate_, [this] { return k_; }, [this, n] { return k_ >= n || !error_.empty(); },
      [this] { return may_step_locked(); }, [this](std::unique_lock<std::mutex>& l) { step_locked(l); },
      [this] { return !check_abort_locked(true).empty(); }, [this] { resend_latest(); });
  if (st == WaitStatus::kStopped) return check_abort_locked(true);
  if (st == WaitStatus::kReady) return error_;
  if (flow_controlled_ && ready_locked()) {
    return "step " + std::to_string(k_) + ": the ground station recorded only " +
           std::to_string(session_->recorded_steps()) + " steps within " + std::to_string(opts_.peer_timeout_s) + " s";
  }
  // The node names every missing input: a dead peer also starves the others, so the first name may not be it.
  return "step " + std::to_string(k_) + ": no " + missing_inputs_locked() + " within " +
         std::to_string(opts_.peer_timeout_s) + " s";
}

std::string SteppingNode::check_abort_locked(bool lost_peers_end_the_run) const {
  if (sync_.interrupted.load()) return "interrupted";
  if (session_->stop()) return "stopped by the ground station: " + session_->stop()->message().to_string();
  if (!lost_peers_end_the_run) return "";
  return session_->lost_peer(peers_);
}

JoinResult SteppingNode::join_locked(std::unique_lock<std::mutex>& lk) {
  JoinResult join = join_run(*session_, sync_, lk, [this] { return endpoints_matched(); }, hash_,
                             opts_.join_timeout_s, log_);
  if (!join.ok) {
    log_.error("{}", join.error);
    // Not our run (refused): publish nothing more, no RUN_ABORT into it.
    if (!join.refused) finish_run(*session_, sync_, lk, false, join.error, stats_, 0.0, opts_.resend_interval_s, {}, log_);
    return join;
  }
  raise_process_priority(opts_.rt_priority, log_);  // our run: from here on at real-time priority
  if (opts_.mode == Mode::kLockstep) {
    log_.info("run {} started (lockstep, {} steps)", join.run_id, scenario_.steps());
  } else {
    log_.info("run {} started (real time, {} steps of {} s)", join.run_id, scenario_.steps(),
              scenario_.control_period_s);
  }
  return join;
}

int SteppingNode::end_run_locked(std::unique_lock<std::mutex>& lk, Clock::time_point t0, std::string error,
                                 const std::string& done_note) {
  stats_.wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  stats_.dropped = drops_.dropped();
  stats_.duplicates = drops_.duplicate;
  if (!error.empty() && session_->stop() && session_->stop()->ok()) {  // the operator's stop: not a failure
    log_.info("stopped by the ground station at step {}: {}", stats_.steps, session_->stop()->message().to_string());
    error.clear();
  }
  const bool ok = error.empty();
  const bool lockstep = opts_.mode == Mode::kLockstep;
  if (!ok) {
    log_.error("run failed: {}", error);
  } else if (lockstep) {
    log_.info("done: {} steps in {:.3f} s ({:.0f} steps/s){}", stats_.steps, stats_.wall_time_s,
              static_cast<double>(stats_.steps) / stats_.wall_time_s, done_note);
  } else {
    log_.info("done: {} ticks, {} deadline misses (worst {:.4f} s late), max sample age {:.4f} s", stats_.ticks,
              stats_.deadline_misses, stats_.max_overrun_s, stats_.max_sample_age_s);
  }
  // Lockstep: a peer may still miss our last output.
  std::function<void()> resend;
  if (lockstep) resend = [this] { resend_latest(); };
  finish_run(*session_, sync_, lk, ok, ok ? "done" : error, stats_, opts_.join_timeout_s, opts_.resend_interval_s,
             resend, log_);
  return ok ? 0 : 1;
}

std::string SteppingNode::no_first_input_error(const std::string& what) const {
  return "no " + what + " within " + std::to_string(opts_.peer_timeout_s) + " s of the start";
}

std::int64_t SteppingNode::stale_steps() const {
  return std::max<std::int64_t>(1, std::llround(opts_.stale_after_s / scenario_.control_period_s));
}

void SteppingNode::count_sample_ages(std::int64_t k, std::initializer_list<std::int64_t> sample_steps) {
  double sum_s = 0.0;
  for (const std::int64_t s : sample_steps) {
    const double age_s = sample_age_s(k, s, scenario_.control_period_s);
    stats_.max_sample_age_s = std::max(stats_.max_sample_age_s, age_s);
    sum_s += age_s;
  }
  stats_.sum_sample_age_s += sum_s;
  stats_.age_samples += sample_steps.size();
}

}  // namespace tandem::dds
