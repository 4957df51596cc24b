#include "tool_node.hpp"

#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>

#include "tandem/dds/convert.hpp"
#include "tandem/io/scenario_yaml.hpp"

namespace tandem::tool_uav {

namespace td = tandem::dds;
using Clock = std::chrono::steady_clock;

ToolNode::ToolNode(const td::NodeOptions& opts, const core::Scenario& scenario, core::ControllerKind kind,
                   td::NodeSync& sync, spdlog::logger& log)
    : opts_(opts), scenario_(scenario), hash_(io::scenario_hash(scenario)), sync_(sync), log_(log),
      logic_(scenario, kind) {
  limits_.period_s = scenario.control_period_s;
  td::ParticipantConfig cfg;
  cfg.name = td::participant_name(td::Role::kTool);
  cfg.domain = opts.domain;
  cfg.profile_file = opts.dds_profile;
  cfg.security_dir = opts.security_dir;
  cfg.security_role = td::security_role(td::Role::kTool);
  participant_ = std::make_unique<td::Participant>(cfg);
  log_.info("DDS participant '{}' on domain {}; QoS: {}", cfg.name, cfg.domain, participant_->qos_origin());
  session_ = std::make_unique<td::Session>(*participant_, td::Role::kTool, sync_.mu, sync_.cv, log_);
  session_->set_identity(hash_, opts.mode, core::to_string(kind));
  state_writer_ = std::make_unique<td::Writer<msg::VehicleStatePubSubType>>(*participant_, td::kVehicleStateToolTopic,
                                                                            td::step_writer_qos());
  ack_writer_ = std::make_unique<td::Writer<msg::CommandAckPubSubType>>(*participant_, td::kCommandAckTopic,
                                                                        td::command_writer_qos());
  telemetry_writer_ = std::make_unique<td::Writer<msg::ToolTelemetryPubSubType>>(*participant_, td::kToolTelemetryTopic,
                                                                                td::step_writer_qos());
  vehicle_reader_ = std::make_unique<td::Reader<msg::VehicleStatePubSubType>>(
      *participant_, td::kVehicleStateBaseTopic, td::step_reader_qos(false), [this](const msg::VehicleState& m) { on_vehicle(m); });
  cable_reader_ = std::make_unique<td::Reader<msg::CableStatePubSubType>>(
      *participant_, td::kCableStateTopic, td::step_reader_qos(false), [this](const msg::CableState& m) { on_cable(m); });
  command_reader_ = std::make_unique<td::Reader<msg::TrajectoryCommandPubSubType>>(
      *participant_, td::kTrajectoryCommandTopic, td::command_reader_qos(),
      [this](const msg::TrajectoryCommand& m) { on_command(m); });
  ack_msg_.responder_role(static_cast<std::uint8_t>(td::Role::kTool));
}

ToolNode::~ToolNode() {
  // Readers first: their callbacks use this object.
  command_reader_.reset();
  cable_reader_.reset();
  vehicle_reader_.reset();
  ack_writer_.reset();
  telemetry_writer_.reset();
  state_writer_.reset();
  session_.reset();
  participant_.reset();
}

// ---- DDS callbacks: convert, validate, queue, notify (no physics here) ----

void ToolNode::on_vehicle(const msg::VehicleState& m) {
  const core::VehicleSample s = td::from_msg(m);
  bool wake = false;
  {
    std::unique_lock<std::mutex> lk(sync_.mu);
    const td::Verdict v = td::check(s, core::VehicleId::kBase, limits_);
    if (v != td::Verdict::kOk) {
      drops_.count(v);
      return;
    }
    if (opts_.mode == td::Mode::kRealtime) {
      if (!latest_base_ || s.step > latest_base_->step) latest_base_ = s;
      else if (s.step == latest_base_->step) ++drops_.duplicate;
      else ++drops_.out_of_order;
      return;
    }
    switch (base_in_.put(s)) {
      case td::PutResult::kNew: step_ready_locked(lk); break;  // this thread steps: no hand-off
      case td::PutResult::kDuplicate: ++drops_.duplicate; break;
      case td::PutResult::kStale: ++drops_.duplicate; break;  // a resend of a step already used
      case td::PutResult::kAhead: ++drops_.ahead; break;
    }
  }
  if (wake) sync_.cv.notify_one();
}

void ToolNode::on_cable(const msg::CableState& m) {
  core::CableSample s;
  td::from_msg(m, s);
  bool wake = false;
  {
    std::unique_lock<std::mutex> lk(sync_.mu);
    const td::Verdict v = td::check(s, limits_);
    if (v != td::Verdict::kOk) {
      drops_.count(v);
      return;
    }
    if (opts_.mode == td::Mode::kRealtime) {
      if (!latest_cable_ || s.step > latest_cable_->step) {
        latest_cable_ = std::move(s);
        wake = true;
      } else if (s.step == latest_cable_->step) {
        ++drops_.duplicate;
      } else {
        ++drops_.out_of_order;
      }
    } else {
      switch (cable_in_.put(s)) {
        case td::PutResult::kNew: step_ready_locked(lk); break;  // this thread steps: no hand-off
        case td::PutResult::kDuplicate: ++drops_.duplicate; break;
        case td::PutResult::kStale: ++drops_.duplicate; break;  // a resend of a step already used
        case td::PutResult::kAhead: ++drops_.ahead; break;
      }
    }
  }
  if (wake) sync_.cv.notify_one();
}

void ToolNode::on_command(const msg::TrajectoryCommand& m) {
  Pending p{m.command_id(), td::from_msg(m), ""};
  if (std::string why = td::check(*p.cmd, limits_); !why.empty()) {
    p.reason = why;
    p.cmd.reset();
  }
  std::lock_guard<std::mutex> lk(sync_.mu);
  commands_.push_back(std::move(p));
}

bool ToolNode::ready_locked() const { return cable_in_.has(k_) && base_in_.has(k_); }

bool ToolNode::may_step_locked() const {
  // Flow control: advancing to k_ + 1 needs the recording within the window.
  return ready_locked() && k_ + 1 < session_->recorded_steps() + td::kRecorderWindowSteps;
}

void ToolNode::step_ready_locked(std::unique_lock<std::mutex>& lk) {
  gate_.run_ready(lk, sync_.cv, [this] { return may_step_locked(); }, [this](std::unique_lock<std::mutex>& l) { step_locked(l); });
}

void ToolNode::step_locked(std::unique_lock<std::mutex>& lk) {
  const core::CableSample& cable = *cable_in_.find(k_);
  const core::VehicleSample base = *base_in_.find(k_);
  const std::int64_t k = k_;
  const std::int64_t n = scenario_.steps();
  // Stall detector: the longest time between two steps, logged at the end.
  const auto now = Clock::now();
  if (const double w = std::chrono::duration<double>(now - last_step_end_).count(); w > longest_wait_s_) {
    longest_wait_s_ = w;
    longest_wait_step_ = k;
  }
  apply_commands_locked(lk, k, base.p_m);  // a command takes effect at the next step this node processes
  const core::ToolTelemetry telemetry = logic_.advance(base, cable);
  const core::VehicleSample next = logic_.sample();
  if (cable.status != core::CableStatus::kOk) {
    error_ = std::string("cable: ") + core::to_string(cable.status) + " at step " + std::to_string(k);
  } else if (k + 1 < n && (!next.p_m.allFinite() || !next.v_mps.allFinite())) {
    error_ = "non-finite tool state at step " + std::to_string(k + 1);
  }
  k_ = k + 1;
  cable_in_.set_floor(k_);
  base_in_.set_floor(k_);
  stats_.steps = k_;
  const bool more = error_.empty() && k_ < n;
  if (more) out_.keep(next);
  else gate_.close();
  lk.unlock();
  if (more) publish_state(next, out_msg_);  // the exchange's critical path first, the recorder's telemetry after
  publish_telemetry(telemetry);
  lk.lock();
  last_step_end_ = Clock::now();
}

bool ToolNode::endpoints_matched() const {
  // Readers of our state (tandem/vehicle_state/tool_uav): cable, ground station (+ the base in dynamic mode).
  const int readers = scenario_.base.mode == core::BaseMode::kDynamic ? 3 : 2;
  return state_writer_->matched() >= readers && vehicle_reader_->matched() >= 1 && cable_reader_->matched() >= 1 &&
         command_reader_->matched() >= 1 && ack_writer_->matched() >= 1 && telemetry_writer_->matched() >= 1;
}

// ---- worker side ----

void ToolNode::publish_state(const core::VehicleSample& s, msg::VehicleState& m) {
  td::to_msg(s, m);
  if (!state_writer_->write(m)) log_.warn("VehicleState {}: write timed out (recorder not keeping up?)", s.step);
}

void ToolNode::publish_telemetry(const core::ToolTelemetry& t) {
  td::to_msg(t, telemetry_msg_);
  if (!telemetry_writer_->write(telemetry_msg_)) log_.warn("ToolTelemetry {}: write timed out", t.step);
}

void ToolNode::resend_latest() {
  std::vector<core::VehicleSample> again;
  {
    std::lock_guard<std::mutex> lk(sync_.mu);
    for (std::int64_t st : {k_ - 1, k_})
      if (const auto* p = out_.find(st)) again.push_back(*p);
    stats_.resends += again.size();
  }
  for (const auto& s : again) publish_state(s, resend_msg_);
}

void ToolNode::apply_commands(std::int64_t step, const core::Vec2& base_position_m) {
  std::unique_lock<std::mutex> lk(sync_.mu);
  apply_commands_locked(lk, step, base_position_m);
}

void ToolNode::apply_commands_locked(std::unique_lock<std::mutex>& lk, std::int64_t step, const core::Vec2& base_position_m) {
  if (commands_.empty()) return;
  std::deque<Pending> todo;
  todo.swap(commands_);
  lk.unlock();
  for (auto& p : todo) {
    core::CommandResult r{false, p.reason};
    if (p.cmd) r = logic_.apply(*p.cmd, base_position_m);
    if (r.accepted) log_.info("command {} accepted at step {}: {}", p.id, step,
                              p.cmd->hold ? std::string("hold") : std::to_string(p.cmd->waypoints.size()) + " waypoint(s)");
    else log_.warn("command {} refused at step {}: {}", p.id, step, r.reason);
    ack_msg_.command_id(p.id);
    ack_msg_.step(step);
    ack_msg_.t_s(static_cast<double>(step) * scenario_.control_period_s);
    ack_msg_.accepted(r.accepted);
    ack_msg_.reason(r.reason.substr(0, 250));
    if (!ack_writer_->write(ack_msg_)) log_.warn("command {}: ack not sent", p.id);
  }
  lk.lock();
}

std::string ToolNode::check_abort_locked(bool lost_peers_end_the_run) const {
  if (sync_.interrupted.load()) return "interrupted";
  if (session_->stop()) return "stopped by the ground station: " + session_->stop()->message().to_string();
  if (!lost_peers_end_the_run) return "";
  return session_->lost_peer({td::Role::kCable, td::Role::kBase, td::Role::kGroundStation});
}

int ToolNode::run() {
  return opts_.mode == td::Mode::kLockstep ? run_lockstep() : run_realtime();
}

int ToolNode::run_lockstep() {
  std::unique_lock<std::mutex> lk(sync_.mu);
  const td::JoinResult join = td::join_run(*session_, sync_, lk, [this] { return endpoints_matched(); }, hash_,
                                           opts_.join_timeout_s, log_);
  auto resend = [this] { resend_latest(); };
  if (!join.ok) {
    log_.error("{}", join.error);
    td::finish_run(*session_, sync_, lk, false, join.error, stats_, 0.0, opts_.resend_interval_s, {}, log_);
    return 1;
  }
  log_.info("run {} started (lockstep, {} steps)", join.run_id, scenario_.steps());
  const auto t0 = Clock::now();
  const td::BarrierTiming timing{std::chrono::duration<double>(opts_.resend_interval_s),
                                 std::chrono::duration<double>(opts_.peer_timeout_s)};
  const std::int64_t n = scenario_.steps();
  std::string error;
  {
    const core::VehicleSample s0 = logic_.sample();
    out_.keep(s0);
    lk.unlock();
    publish_state(s0, out_msg_);
    lk.lock();
  }
  last_step_end_ = Clock::now();
  const auto st = td::drive_lockstep(
      lk, sync_.cv, timing, gate_, [this] { return k_; }, [this, n] { return k_ >= n || !error_.empty(); },
      [this] { return may_step_locked(); }, [this](std::unique_lock<std::mutex>& l) { step_locked(l); },
      [this] { return !check_abort_locked(true).empty(); }, resend);
  if (st == td::WaitStatus::kStopped) {
    error = check_abort_locked(true);
  } else if (st == td::WaitStatus::kTimedOut) {
    if (ready_locked()) {
      error = "step " + std::to_string(k_) + ": the ground station recorded only " +
              std::to_string(session_->recorded_steps()) + " steps within " + std::to_string(opts_.peer_timeout_s) + " s";
    } else {
      // Name every missing input: a dead peer also starves the others, so the first name may not be it.
      const bool c = !cable_in_.has(k_), v = !base_in_.has(k_);
      error = "step " + std::to_string(k_) + ": no " +
              std::string(c && v ? "CableState from tandem-cable-sim nor VehicleState from tandem-base-uav"
                          : c    ? "CableState from tandem-cable-sim"
                                 : "VehicleState from tandem-base-uav") +
              " within " + std::to_string(opts_.peer_timeout_s) + " s";
    }
  } else {
    error = error_;
  }
  const double longest_wait_s = longest_wait_s_;
  const std::int64_t longest_wait_step = longest_wait_step_;
  stats_.wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  stats_.dropped = drops_.dropped();
  stats_.duplicates = drops_.duplicate;
  if (!error.empty() && session_->stop() && session_->stop()->ok()) {  // the operator's stop: not a failure
    log_.info("stopped by the ground station at step {}: {}", stats_.steps, session_->stop()->message().to_string());
    error.clear();
  }
  const bool ok = error.empty();
  if (ok) log_.info("done: {} steps in {:.3f} s ({:.0f} steps/s); longest step wait {:.1f} ms (step {})", stats_.steps,
                    stats_.wall_time_s, static_cast<double>(stats_.steps) / stats_.wall_time_s, longest_wait_s * 1e3,
                    longest_wait_step);
  else log_.error("run failed: {}", error);
  td::finish_run(*session_, sync_, lk, ok, ok ? "done" : error, stats_, opts_.join_timeout_s, opts_.resend_interval_s,
                 resend, log_);
  return ok ? 0 : 1;
}

int ToolNode::run_realtime() {
  std::unique_lock<std::mutex> lk(sync_.mu);
  const td::JoinResult join = td::join_run(*session_, sync_, lk, [this] { return endpoints_matched(); }, hash_,
                                           opts_.join_timeout_s, log_);
  if (!join.ok) {
    log_.error("{}", join.error);
    td::finish_run(*session_, sync_, lk, false, join.error, stats_, 0.0, opts_.resend_interval_s, {}, log_);
    return 1;
  }
  const double dt = scenario_.control_period_s;
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(dt));
  const std::int64_t n = scenario_.steps();
  log_.info("run {} started (real time, {} steps of {} s)", join.run_id, n, dt);
  boost::asio::io_context io;
  boost::asio::steady_timer timer(io);
  const auto t0 = join.t0;  // the ground station's start time: the same instant for every participant
  std::string error;
  // A stream whose newest sample is older than this has stopped. Without CableState the plant holds the
  // quasi-static catenary force (the model the controller cancels); without the base's state the controller
  // keeps the last base position it received. Neither ends the run: a vehicle in flight keeps flying.
  const auto stale_steps = std::max<std::int64_t>(1, std::llround(opts_.stale_after_s / dt));
  bool on_estimate = false, base_stale = false;
  std::int64_t estimated_steps = 0;
  for (std::int64_t k = 0; k < n; ++k) {
    lk.unlock();
    timer.expires_at(t0 + k * period);
    timer.wait();
    const core::VehicleSample s = logic_.sample();
    publish_state(s, out_msg_);
    lk.lock();
    if (k == 0) {  // the first cable sample needs our first state: wait for it once (bounded)
      sync_.cv.wait_for(lk, std::chrono::duration<double>(opts_.peer_timeout_s),
                        [this] { return (latest_cable_ && latest_base_) || !check_abort_locked(false).empty(); });
    }
    if (std::string why = check_abort_locked(false); !why.empty()) {
      error = why;
      break;
    }
    if (!latest_cable_ || !latest_base_) {
      error = std::string("no ") + (!latest_cable_ ? "CableState from tandem-cable-sim" : "VehicleState from tandem-base-uav") +
              " within " + std::to_string(opts_.peer_timeout_s) + " s of the start";
      break;
    }
    const bool cable_fresh = k - latest_cable_->step <= stale_steps;
    const bool base_fresh = k - latest_base_->step <= stale_steps;
    if (cable_fresh == on_estimate) {
      on_estimate = !cable_fresh;
      if (on_estimate) log_.warn("step {}: no CableState since step {} ({}): the plant holds the catenary estimate", k,
                                 latest_cable_->step, session_->lost_peer({td::Role::kCable}).empty() ? "stream stopped" : session_->lost_peer({td::Role::kCable}));
      else log_.info("step {}: CableState back (step {}); the plant uses the cable simulator again", k, latest_cable_->step);
    }
    if (base_fresh == base_stale) {
      base_stale = !base_fresh;
      if (base_stale) log_.warn("step {}: no base VehicleState since step {}: the controller keeps the last base position", k,
                                latest_base_->step);
      else log_.info("step {}: base VehicleState back (step {})", k, latest_base_->step);
    }
    const double base_age = td::sample_age_s(k, latest_base_->step, dt);
    stats_.max_sample_age_s = std::max(stats_.max_sample_age_s, base_age);
    stats_.sum_sample_age_s += base_age;
    ++stats_.age_samples;
    if (!on_estimate) {
      const double cable_age = td::sample_age_s(k, latest_cable_->step, dt);
      stats_.max_sample_age_s = std::max(stats_.max_sample_age_s, cable_age);
      stats_.sum_sample_age_s += cable_age;
      ++stats_.age_samples;
    }
    const std::optional<core::CableSample> cable = on_estimate ? std::nullopt : latest_cable_;
    const core::VehicleSample base = *latest_base_;
    lk.unlock();
    apply_commands(k, base.p_m);
    core::ToolTelemetry tel = logic_.advance(base, cable ? *cable : logic_.catenary_cable(base.p_m));
    tel.cable_estimated = on_estimate;
    publish_telemetry(tel);
    lk.lock();
    if (on_estimate) ++estimated_steps;
    ++stats_.ticks;
    stats_.steps = k + 1;
    const double late_s = std::chrono::duration<double>(Clock::now() - (t0 + (k + 1) * period)).count();
    if (late_s > 0.0) {
      ++stats_.deadline_misses;
      stats_.max_overrun_s = std::max(stats_.max_overrun_s, late_s);
    }
  }
  if (estimated_steps > 0)
    log_.warn("flew {} of {} steps on the catenary estimate (no CableState)", estimated_steps, stats_.steps);
  stats_.wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  stats_.dropped = drops_.dropped();
  stats_.duplicates = drops_.duplicate;
  if (!error.empty() && session_->stop() && session_->stop()->ok()) {  // the operator's stop: not a failure
    log_.info("stopped by the ground station at step {}: {}", stats_.steps, session_->stop()->message().to_string());
    error.clear();
  }
  const bool ok = error.empty();
  if (ok) log_.info("done: {} ticks, {} deadline misses (worst {:.4f} s late), max sample age {:.4f} s", stats_.ticks,
                    stats_.deadline_misses, stats_.max_overrun_s, stats_.max_sample_age_s);
  else log_.error("run failed: {}", error);
  td::finish_run(*session_, sync_, lk, ok, ok ? "done" : error, stats_, opts_.join_timeout_s, opts_.resend_interval_s,
                 {}, log_);
  return ok ? 0 : 1;
}

}  // namespace tandem::tool_uav
