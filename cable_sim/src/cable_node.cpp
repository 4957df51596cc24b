#include "cable_node.hpp"

#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>

#include "tandem/dds/convert.hpp"
#include "tandem/io/scenario_yaml.hpp"

namespace tandem::cable_sim {

namespace td = tandem::dds;
using Clock = std::chrono::steady_clock;

CableNode::CableNode(const td::NodeOptions& opts, const core::Scenario& scenario, td::NodeSync& sync, spdlog::logger& log)
    : opts_(opts), scenario_(scenario), hash_(io::scenario_hash(scenario)), sync_(sync), log_(log), logic_(scenario) {
  limits_.period_s = scenario.control_period_s;
  if (static_cast<std::size_t>(scenario.cable.segments) + 1 > td::kMaxCableNodes) {
    throw std::invalid_argument("scenario.cable.segments = " + std::to_string(scenario.cable.segments) +
                                ": CableState carries at most " + std::to_string(td::kMaxCableNodes - 1) + " segments");
  }
  td::ParticipantConfig cfg;
  cfg.name = td::participant_name(td::Role::kCable);
  cfg.domain = opts.domain;
  cfg.profile_file = opts.dds_profile;
  cfg.security_dir = opts.security_dir;
  cfg.security_role = td::security_role(td::Role::kCable);
  participant_ = std::make_unique<td::Participant>(cfg);
  log_.info("DDS participant '{}' on domain {}; QoS: {}", cfg.name, cfg.domain, participant_->qos_origin());
  session_ = std::make_unique<td::Session>(*participant_, td::Role::kCable, sync_.mu, sync_.cv, log_);
  session_->set_identity(hash_, opts.mode, "");
  cable_writer_ = std::make_unique<td::Writer<msg::CableStatePubSubType>>(*participant_, td::kCableStateTopic,
                                                                          td::step_writer_qos());
  // One topic per vehicle (security grants are per topic); a sample whose id disagrees with its topic is dropped.
  vehicle_reader_ = std::make_unique<td::Reader<msg::VehicleStatePubSubType>>(
      *participant_, td::kVehicleStateBaseTopic, td::step_reader_qos(false),
      [this](const msg::VehicleState& m) { on_vehicle(m, core::VehicleId::kBase); });
  tool_vehicle_reader_ = std::make_unique<td::Reader<msg::VehicleStatePubSubType>>(
      *participant_, td::kVehicleStateToolTopic, td::step_reader_qos(false),
      [this](const msg::VehicleState& m) { on_vehicle(m, core::VehicleId::kTool); });
}

CableNode::~CableNode() {
  tool_vehicle_reader_.reset();
  vehicle_reader_.reset();
  cable_writer_.reset();
  session_.reset();
  participant_.reset();
}

void CableNode::on_vehicle(const msg::VehicleState& m, core::VehicleId topic_vehicle) {
  const core::VehicleSample s = td::from_msg(m);
  bool wake = false;
  {
    std::unique_lock<std::mutex> lk(sync_.mu);
    // check() also drops a sample whose vehicle id is not its topic's (kBadId).
    const td::Verdict v = m.vehicle_id() != static_cast<std::uint8_t>(topic_vehicle) ? td::Verdict::kBadId
                                                                                   : td::check(s, topic_vehicle, limits_);
    if (v != td::Verdict::kOk) {
      drops_.count(v);
      return;
    }
    const bool is_base = s.vehicle == core::VehicleId::kBase;
    if (opts_.mode == td::Mode::kRealtime) {
      auto& latest = is_base ? latest_base_ : latest_tool_;
      if (!latest || s.step > latest->step) {
        latest = s;
        wake = true;
      } else if (s.step == latest->step) {
        ++drops_.duplicate;
      } else {
        ++drops_.out_of_order;
      }
    } else {
      switch ((is_base ? base_in_ : tool_in_).put(s)) {
        case td::PutResult::kNew: step_ready_locked(lk); break;  // this thread steps: no hand-off
        case td::PutResult::kDuplicate: ++drops_.duplicate; break;
        case td::PutResult::kStale: ++drops_.duplicate; break;  // a resend of a step already used
        case td::PutResult::kAhead: ++drops_.ahead; break;
      }
    }
  }
  if (wake) sync_.cv.notify_one();
}

void CableNode::step_ready_locked(std::unique_lock<std::mutex>& lk) {
  gate_.run_ready(lk, sync_.cv, [this] { return ready_locked(); }, [this](std::unique_lock<std::mutex>& l) { step_locked(l); });
}

void CableNode::step_locked(std::unique_lock<std::mutex>& lk) {
  const core::VehicleSample base = *base_in_.find(k_);
  const core::VehicleSample tool = *tool_in_.find(k_);
  const std::int64_t k = k_;
  const core::CableSample out = logic_.step(base, tool);
  out_.keep(out);
  k_ = k + 1;
  base_in_.set_floor(k_);
  tool_in_.set_floor(k_);
  stats_.steps = k_;
  if (out.status != core::CableStatus::kOk) {
    error_ = std::string("cable: ") + core::to_string(out.status) + " at step " + std::to_string(k);
  }
  if (!error_.empty() || k_ >= scenario_.steps()) gate_.close();
  lk.unlock();
  publish(out, out_msg_);
  lk.lock();
}

bool CableNode::endpoints_matched() const {
  return cable_writer_->matched() >= 3 && vehicle_reader_->matched() >= 1 && tool_vehicle_reader_->matched() >= 1;
}

void CableNode::publish(const core::CableSample& s, msg::CableState& m) {
  td::to_msg(s, m);
  if (!cable_writer_->write(m)) log_.warn("CableState {}: write timed out (recorder not keeping up?)", s.step);
}

void CableNode::resend_latest() {
  std::vector<core::CableSample> again;
  {
    std::lock_guard<std::mutex> lk(sync_.mu);
    for (std::int64_t st : {k_ - 2, k_ - 1})
      if (const auto* p = out_.find(st)) again.push_back(*p);
    stats_.resends += again.size();
  }
  for (const auto& s : again) publish(s, resend_msg_);
}

std::string CableNode::check_abort_locked(bool lost_peers_end_the_run) const {
  if (sync_.interrupted.load()) return "interrupted";
  if (session_->stop()) return "stopped by the ground station: " + session_->stop()->message().to_string();
  if (!lost_peers_end_the_run) return "";
  return session_->lost_peer({td::Role::kBase, td::Role::kTool, td::Role::kGroundStation});
}

int CableNode::run() { return opts_.mode == td::Mode::kLockstep ? run_lockstep() : run_realtime(); }

int CableNode::run_lockstep() {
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
  const auto st = td::drive_lockstep(
      lk, sync_.cv, timing, gate_, [this] { return k_; }, [this, n] { return k_ >= n || !error_.empty(); },
      [this] { return ready_locked(); }, [this](std::unique_lock<std::mutex>& l) { step_locked(l); },
      [this] { return !check_abort_locked(true).empty(); }, resend);
  if (st == td::WaitStatus::kStopped) {
    error = check_abort_locked(true);
  } else if (st == td::WaitStatus::kTimedOut) {
    // Name every input that is missing: a dead peer also starves the others, so the first name may not be it.
    const bool b = !base_in_.has(k_), t = !tool_in_.has(k_);
    error = "step " + std::to_string(k_) + ": no VehicleState from " +
            std::string(b && t ? "tandem-base-uav nor tandem-tool-uav" : b ? "tandem-base-uav" : "tandem-tool-uav") +
            " within " + std::to_string(opts_.peer_timeout_s) + " s";
  } else {
    error = error_;
  }
  stats_.wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  stats_.dropped = drops_.dropped();
  stats_.duplicates = drops_.duplicate;
  if (!error.empty() && session_->stop() && session_->stop()->ok()) {  // the operator's stop: not a failure
    log_.info("stopped by the ground station at step {}: {}", stats_.steps, session_->stop()->message().to_string());
    error.clear();
  }
  const bool ok = error.empty();
  if (ok) log_.info("done: {} steps in {:.3f} s ({:.0f} steps/s)", stats_.steps, stats_.wall_time_s,
                    static_cast<double>(stats_.steps) / stats_.wall_time_s);
  else log_.error("run failed: {}", error);
  td::finish_run(*session_, sync_, lk, ok, ok ? "done" : error, stats_, opts_.join_timeout_s, opts_.resend_interval_s,
                 resend, log_);
  return ok ? 0 : 1;
}

int CableNode::run_realtime() {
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
  // Half a period after the vehicles: their state k has normally arrived when the cable steps k.
  const auto t0 = join.t0 + period / 2;
  std::string error;
  const auto stale_steps = std::max<std::int64_t>(1, std::llround(opts_.stale_after_s / dt));
  bool base_stale = false, tool_stale = false;
  for (std::int64_t k = 0; k < n; ++k) {
    lk.unlock();
    timer.expires_at(t0 + k * period);
    timer.wait();
    lk.lock();
    if (k == 0) {
      sync_.cv.wait_for(lk, std::chrono::duration<double>(opts_.peer_timeout_s),
                        [this] { return (latest_base_ && latest_tool_) || !check_abort_locked(false).empty(); });
    }
    if (std::string why = check_abort_locked(false); !why.empty()) {
      error = why;
      break;
    }
    if (!latest_base_ || !latest_tool_) {
      error = std::string("no VehicleState from ") + (!latest_base_ ? "tandem-base-uav" : "tandem-tool-uav") +
              " within " + std::to_string(opts_.peer_timeout_s) + " s of the start";
      break;
    }
    // A stopped vehicle stream does not end a real-time run: the cable keeps its end where it was last seen.
    for (const bool is_base : {true, false}) {
      const auto& latest = is_base ? latest_base_ : latest_tool_;
      bool& stale = is_base ? base_stale : tool_stale;
      const bool fresh = k - latest->step <= stale_steps;
      if (fresh != stale) continue;
      stale = !fresh;
      const char* who = is_base ? "tandem-base-uav" : "tandem-tool-uav";
      if (stale) log_.warn("step {}: no VehicleState from {} since step {}: its end stays where it was", k, who, latest->step);
      else log_.info("step {}: VehicleState from {} back (step {})", k, who, latest->step);
    }
    const double base_age = td::sample_age_s(k, latest_base_->step, dt);
    const double tool_age = td::sample_age_s(k, latest_tool_->step, dt);
    stats_.max_sample_age_s = std::max({stats_.max_sample_age_s, base_age, tool_age});
    stats_.sum_sample_age_s += base_age + tool_age;
    stats_.age_samples += 2;
    const core::VehicleSample base = *latest_base_;
    const core::VehicleSample tool = *latest_tool_;
    lk.unlock();
    const core::CableSample out = logic_.step(base, tool);
    publish(out, out_msg_);
    lk.lock();
    ++stats_.ticks;
    stats_.steps = k + 1;
    const double late_s = std::chrono::duration<double>(Clock::now() - (t0 + (k + 1) * period)).count();
    if (late_s > 0.0) {
      ++stats_.deadline_misses;
      stats_.max_overrun_s = std::max(stats_.max_overrun_s, late_s);
    }
    if (out.status != core::CableStatus::kOk) {
      error = std::string("cable: ") + core::to_string(out.status) + " at step " + std::to_string(k);
      break;
    }
  }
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

}  // namespace tandem::cable_sim
