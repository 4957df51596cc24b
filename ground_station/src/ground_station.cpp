#include "ground_station.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>

#include "tandem/dds/convert.hpp"
#include "tandem/io/out_file.hpp"
#include "tandem/io/scenario_yaml.hpp"

namespace tandem::ground_station {

namespace td = tandem::dds;
using Clock = std::chrono::steady_clock;

namespace {

const td::Role kPeers[] = {td::Role::kBase, td::Role::kTool, td::Role::kCable};

std::string timestamp_run_id() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", &tm);
  return buf;
}

}  // namespace

GroundStation::GroundStation(const app::NodeOptions& opts, const core::Scenario& scenario, td::NodeSync& sync,
                             spdlog::logger& log, bool overwrite)
    : opts_(opts), scenario_(scenario), hash_(io::scenario_hash(scenario)), sync_(sync), log_(log), overwrite_(overwrite) {
  limits_ = td::sample_limits(scenario);
  td::ParticipantConfig cfg;
  cfg.name = td::participant_name(td::Role::kGroundStation);
  cfg.domain = opts.domain;
  cfg.role_slot = static_cast<int>(td::Role::kGroundStation);
  cfg.profile_file = opts.dds_profile;
  cfg.security_dir = opts.security_dir;
  cfg.security_role = td::security_role(td::Role::kGroundStation);
  participant_ = std::make_unique<td::Participant>(cfg);
  log_.info("DDS participant '{}' on domain {}; QoS: {}", cfg.name, cfg.domain, participant_->qos_origin());
  session_ = std::make_unique<td::Session>(*participant_, td::Role::kGroundStation, sync_.mu, sync_.cv, log_);
  session_->set_identity(hash_, opts.mode, "");
  trajectory_writer_ = std::make_unique<td::Writer<msg::TrajectoryCommandPubSubType>>(
      *participant_, td::kTrajectoryCommandTopic, td::command_writer_qos());
  disturbance_writer_ = std::make_unique<td::Writer<msg::DisturbanceCommandPubSubType>>(
      *participant_, td::kDisturbanceCommandTopic, td::command_writer_qos());
  // The recorder reads the step topics RELIABLE: every step reaches the CSV files.
  // One topic per vehicle (security grants are per topic); a sample whose id disagrees with its topic is dropped.
  vehicle_reader_ = std::make_unique<td::Reader<msg::VehicleStatePubSubType>>(
      *participant_, td::kVehicleStateBaseTopic, td::step_reader_qos(true),
      [this](const msg::VehicleState& m) { on_vehicle(m, core::VehicleId::kBase); });
  tool_vehicle_reader_ = std::make_unique<td::Reader<msg::VehicleStatePubSubType>>(
      *participant_, td::kVehicleStateToolTopic, td::step_reader_qos(true),
      [this](const msg::VehicleState& m) { on_vehicle(m, core::VehicleId::kTool); });
  cable_reader_ = std::make_unique<td::Reader<msg::CableStatePubSubType>>(
      *participant_, td::kCableStateTopic, td::step_reader_qos(true), [this](const msg::CableState& m) { on_cable(m); });
  telemetry_reader_ = std::make_unique<td::Reader<msg::ToolTelemetryPubSubType>>(
      *participant_, td::kToolTelemetryTopic, td::step_reader_qos(true),
      [this](const msg::ToolTelemetry& m) { on_telemetry(m); });
  ack_reader_ = std::make_unique<td::Reader<msg::CommandAckPubSubType>>(
      *participant_, td::kCommandAckTopic, td::command_reader_qos(), [this](const msg::CommandAck& m) { on_ack(m); });
}

GroundStation::~GroundStation() {
  ack_reader_.reset();
  telemetry_reader_.reset();
  cable_reader_.reset();
  tool_vehicle_reader_.reset();
  vehicle_reader_.reset();
  disturbance_writer_.reset();
  trajectory_writer_.reset();
  session_.reset();
  participant_.reset();
}

// ---- DDS callbacks: validate, store, notify ----

template <class T>
bool GroundStation::store_locked(Stream stream, std::int64_t step, std::optional<T> Partial::*field, const T& value) {
  if (step > last_step_[stream]) last_step_[stream] = step;
  if (step < next_) {
    ++drops_.duplicate;  // already recorded (a lockstep resend)
    return false;
  }
  if (step >= scenario_.steps()) {
    ++drops_.ahead;
    return false;
  }
  auto& slot = partial_[step].*field;
  if (slot) {
    ++drops_.duplicate;
    return false;
  }
  slot = value;
  return step == next_ && partial_[step].complete();
}

void GroundStation::on_vehicle(const msg::VehicleState& m, core::VehicleId topic_vehicle) {
  const core::VehicleSample s = td::from_msg(m);
  bool wake = false;
  {
    std::lock_guard<std::mutex> lk(sync_.mu);
    const auto id = topic_vehicle;  // check() drops a sample whose vehicle id is not its topic's (kBadId)
    const td::Verdict v = m.vehicle_id() != static_cast<std::uint8_t>(id) ? td::Verdict::kBadId : td::check(s, id, limits_);
    if (v != td::Verdict::kOk) {
      drops_.count(v);
      return;
    }
    wake = id == core::VehicleId::kBase ? store_locked(kBaseState, s.step, &Partial::base, s)
                                        : store_locked(kToolState, s.step, &Partial::tool, s);
  }
  if (wake) sync_.cv.notify_all();
}

void GroundStation::on_cable(const msg::CableState& m) {
  core::CableSample s;
  td::from_msg(m, s);
  bool wake = false;
  {
    std::lock_guard<std::mutex> lk(sync_.mu);
    const td::Verdict v = td::check(s, limits_);
    if (v != td::Verdict::kOk) {
      drops_.count(v);
      return;
    }
    wake = store_locked(kCableState, s.step, &Partial::cable, s);
  }
  if (wake) sync_.cv.notify_all();
}

void GroundStation::on_telemetry(const msg::ToolTelemetry& m) {
  const core::ToolTelemetry t = td::from_msg(m);
  bool wake = false;
  {
    std::lock_guard<std::mutex> lk(sync_.mu);
    const td::Verdict v = td::check(t, limits_);
    if (v != td::Verdict::kOk) {
      drops_.count(v);
      return;
    }
    wake = store_locked(kTelemetry, t.step, &Partial::telemetry, t);
  }
  if (wake) sync_.cv.notify_all();
}

void GroundStation::on_ack(const msg::CommandAck& m) {
  const auto role = static_cast<td::Role>(m.responder_role());
  const std::string who = m.responder_role() <= 3 ? td::participant_name(role) : "unknown participant";
  std::string text = "ack " + std::to_string(m.command_id()) + ": " + (m.accepted() ? "accepted" : "refused") +
                     " by " + who + " at step " + std::to_string(m.step());
  if (!m.accepted()) text += ": " + m.reason().to_string();
  Reply reply;
  {
    std::lock_guard<std::mutex> lk(sync_.mu);
    auto it = commands_.find(m.command_id());
    if (it == commands_.end()) {
      log_.warn("acknowledgement for unknown command {} from {}", m.command_id(), who);
      return;
    }
    command_log_.acked(m.command_id(), {{"accepted", m.accepted()}, {"reason", m.reason().to_string()}, {"by", who},
                                        {"step", m.step()}, {"t_s", m.t_s()}});
    reply = it->second.reply;
  }
  log_.info("{}", text);
  if (reply) reply(text);
}

// ---- operator commands ----

void GroundStation::submit(const std::string& line, const Reply& reply) {
  const ParseResult p = parse_command(line, limits_.commands);
  if (!p.error.empty()) {
    reply("error: " + p.error);
    return;
  }
  if (!p.command) return;
  const Command& c = *p.command;
  if (std::holds_alternative<HelpCommand>(c)) {
    reply(kCommandHelp);
    return;
  }
  std::unique_lock<std::mutex> lk(sync_.mu);
  if (std::holds_alternative<StatusCommand>(c)) {
    const std::int64_t next = next_;
    const Phase ph = phase_;
    lk.unlock();
    reply(std::string(ph == Phase::kWaiting ? "waiting for the participants" : ph == Phase::kRunning ? "running" : "over") +
          ": " + std::to_string(next) + " of " + std::to_string(scenario_.steps()) + " steps recorded");
    return;
  }
  if (phase_ == Phase::kOver) {
    lk.unlock();
    reply("error: the run is over");
    return;
  }
  if (std::holds_alternative<StopCommand>(c)) {
    stop_requested_ = true;
    lk.unlock();
    sync_.cv.notify_all();
    reply("stopping the run");
    return;
  }
  const std::uint64_t id = ++next_command_id_;
  const std::int64_t step = next_ > 0 ? next_ - 1 : 0;
  const double t_s = latest_t_s_;
  SentCommand sent;
  sent.reply = reply;
  bool ok = false;
  if (const auto* t = std::get_if<core::TrajectoryCommand>(&c)) {
    core::TrajectoryCommand cmd = *t;
    cmd.command_id = id;
    if (cmd.waypoints.size() > td::kMaxWaypoints) {
      lk.unlock();
      reply("error: at most " + std::to_string(td::kMaxWaypoints) + " waypoints per command");
      return;
    }
    sent.text = describe(c);
    sent.responder = td::participant_name(td::Role::kTool);
    msg::TrajectoryCommand m;
    td::to_msg(cmd, m);
    m.step(step);
    m.t_s(t_s);
    commands_[id] = sent;
    command_log_.open(id);
    lk.unlock();
    ok = trajectory_writer_->matched() > 0 && trajectory_writer_->write(m);
  } else if (const auto* d = std::get_if<DisturbanceRequest>(&c)) {
    DisturbanceRequest req = *d;
    req.cmd.command_id = id;
    if (!req.start_given) req.cmd.disturbance.start_s = t_s;
    sent.text = describe(Command{req});
    sent.responder = td::participant_name(td::Role::kBase);
    msg::DisturbanceCommand m;
    td::to_msg(req.cmd, m);
    m.step(step);
    m.t_s(t_s);
    commands_[id] = sent;
    command_log_.open(id);
    lk.unlock();
    ok = disturbance_writer_->matched() > 0 && disturbance_writer_->write(m);
  }
  lk.lock();
  auto& entry = commands_[id];
  // The acknowledgement may already be in (the responder was faster than this thread): kept, not overwritten.
  command_log_.sent(id, entry.text, step, ok);
  lk.unlock();
  if (ok) {
    log_.info("command {} sent to {}: {}", id, entry.responder, entry.text);
    reply("command " + std::to_string(id) + " sent to " + entry.responder + ": " + entry.text);
  } else {
    reply("error: command " + std::to_string(id) + " not delivered: " + entry.responder + " is not connected");
  }
}

// ---- the run ----

bool GroundStation::endpoints_matched() const {
  // The run-control writer too: RUN_START must not go out before every peer's reader has matched it (under
  // loss, discovery of one endpoint can lag the others by a builtin heartbeat period, seconds).
  return session_->control_readers() >= 3 && vehicle_reader_->matched() >= 1 && tool_vehicle_reader_->matched() >= 1 && cable_reader_->matched() >= 1 && telemetry_reader_->matched() >= 1 &&
         ack_reader_->matched() >= 2 && trajectory_writer_->matched() >= 1 && disturbance_writer_->matched() >= 1;
}

std::string GroundStation::wait_for_peers(std::unique_lock<std::mutex>& lk) {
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

std::string GroundStation::missing_for_locked(std::int64_t step) const {
  auto it = partial_.find(step);
  const Partial empty;
  const Partial& p = it == partial_.end() ? empty : it->second;
  std::string s;
  auto add = [&](bool have, const char* what) {
    if (!have) s += (s.empty() ? "" : ", ") + std::string(what);
  };
  add(p.base.has_value(), "VehicleState from tandem-base-uav");
  add(p.tool.has_value(), "VehicleState from tandem-tool-uav");
  add(p.cable.has_value(), "CableState from tandem-cable-sim");
  add(p.telemetry.has_value(), "ToolTelemetry from tandem-tool-uav");
  return s;
}

namespace {
const char* stream_name(int s) {
  static const char* const names[] = {"VehicleState from tandem-base-uav", "VehicleState from tandem-tool-uav",
                                      "CableState from tandem-cable-sim", "ToolTelemetry from tandem-tool-uav"};
  return names[s];
}
td::Role stream_role(int s) {
  static const td::Role roles[] = {td::Role::kBase, td::Role::kTool, td::Role::kCable, td::Role::kTool};
  return roles[s];
}
}  // namespace

void GroundStation::update_alarms_locked(std::int64_t now_step) {  // now_step: the newest step of any stream
  const auto stale_steps = std::max<std::int64_t>(1, std::llround(opts_.stale_after_s / scenario_.control_period_s));
  for (int st = 0; st < kStreams; ++st) {
    Alarm* open = nullptr;
    for (auto& a : alarms_)
      if (a.stream == st && !a.cleared_at_step) open = &a;
    const auto& peer = session_->peer(stream_role(st));
    // Fresh: its newest step is within stale_after of the newest step of any stream. Relative, not against the
    // clock: when this process or the transport is late, every stream is late together and none has stopped.
    // (All streams stopping at once is the recorder's stall backstop.) A stream that never arrived since this
    // ground station rejoined counts from the join.
    const std::int64_t newest = std::max(last_step_[st], joined_at_step_);
    const bool stale = now_step - newest > stale_steps || peer.lost;
    if (stale && !open) {
      std::string detail = std::string("no ") + stream_name(st) + " since step " + std::to_string(last_step_[st]);
      if (peer.lost) detail += " (" + std::string(td::participant_name(stream_role(st))) + " lost: " + peer.lost_detail + ")";
      if (st == kCableState) detail += "; the tool flies on its catenary estimate";
      alarms_.push_back({static_cast<Stream>(st), now_step, detail, std::nullopt});
      log_.error("ALARM at step {}: {}", now_step, detail);
      std::printf("ALARM at step %lld: %s\n", static_cast<long long>(now_step), detail.c_str());
      std::fflush(stdout);
    } else if (!stale && open) {
      open->cleared_at_step = now_step;
      log_.info("alarm cleared at step {}: {} again", now_step, stream_name(st));
    }
  }
}

std::string GroundStation::record(std::unique_lock<std::mutex>& lk, bool* operator_stop) {
  const std::int64_t n = scenario_.steps();
  const bool realtime = opts_.mode == td::Mode::kRealtime;
  const double dt = scenario_.control_period_s;
  // A healthy peer reports a stall itself within its peer timeout; this is the backstop.
  const auto stall = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(opts_.peer_timeout_s + 1.0));
  // Real time: a step is recorded once complete, or with what arrived once the clock is this far past it.
  const auto lag_steps = std::max<std::int64_t>(1, std::llround(2.0 * opts_.stale_after_s / dt));
  // The peers that may still send: once none is left (each lost or done), what is held is all there will be.
  auto all_finished = [this] {
    for (td::Role r : kPeers) {
      const auto& p = session_->peer(r);
      if (!(p.lost || p.in_state(msg::RUN_DONE) || p.in_state(msg::RUN_ABORT))) return false;
    }
    return true;
  };
  auto last_progress = Clock::now();
  std::vector<io::PartialRecord> ready;
  while (next_ < n) {
    const std::int64_t newest = *std::max_element(std::begin(last_step_), std::end(last_step_));
    const bool finished = realtime && all_finished();
    // Real time: a step may be recorded incomplete once every stream has moved this far past it.
    const std::int64_t settled = finished ? n : newest - lag_steps;
    while (next_ < n) {
      auto it = partial_.find(next_);
      const bool complete = it != partial_.end() && it->second.complete();
      if (!complete && !(realtime && next_ < settled)) break;
      if (it == partial_.end()) {
        // Nothing at all of this step (this ground station was not there): skip to the next step held.
        const auto held = partial_.lower_bound(next_);
        const std::int64_t to = std::min({held == partial_.end() ? settled : held->first, settled, n});
        if (to <= next_) break;
        missing_steps_ += to - next_;
        next_ = to;
        continue;
      }
      const Partial& p = it->second;
      ready.push_back({p.tool, p.base, p.cable, p.telemetry});
      if (p.telemetry && p.telemetry->cable_estimated) ++estimated_steps_;
      partial_.erase(it);
      if (ready.back().tool) latest_t_s_ = ready.back().tool->t_s;
      ++next_;
    }
    if (realtime && newest >= 0) update_alarms_locked(newest);
    if (!ready.empty()) {
      lk.unlock();
      std::string error;
      try {
        for (const auto& r : ready) {
          if (r.tool && r.base && r.cable && r.telemetry) recorder_->record(core::StepRecord{*r.tool, *r.base, *r.cable, *r.telemetry});
          else recorder_->record(r);
          if (r.cable && r.cable->status != core::CableStatus::kOk && error.empty())  // as the in-process run: stop there
            error = std::string("cable: ") + core::to_string(r.cable->status) + " at step " + std::to_string(r.cable->step);
        }
      } catch (const std::runtime_error& e) {
        error = e.what();  // a failed write (a full disk): the run stops, the rows written so far stay
      }
      ready.clear();
      if (next_ / td::kRecorderProgressEvery != reported_ / td::kRecorderProgressEvery) {
        // Progress for the vehicles' flow control (read without the lock: only this thread writes next_).
        reported_ = next_;
        session_->set_progress(reported_, latest_t_s_);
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
    if (sync_.interrupted.load()) return "interrupted at step " + std::to_string(next_);
    for (td::Role r : kPeers) {
      const auto& p = session_->peer(r);
      if (p.in_state(msg::RUN_ABORT)) return std::string(td::participant_name(r)) + " stopped: " + p.last->message().to_string();
    }
    if (!realtime) {
      if (std::string lost = session_->lost_peer({td::Role::kBase, td::Role::kTool, td::Role::kCable}); !lost.empty())
        return "lost " + lost;
    } else {
      // Real time: a lost peer raises its streams' alarms and the run goes on, unless nobody is left to step it.
      if (finished && next_ < n && partial_.empty()) {
        return "every participant is gone or done at step " + std::to_string(next_) + " of " + std::to_string(n);
      }
    }
    if (Clock::now() - last_progress > stall) {
      return "no progress for " + std::to_string(opts_.peer_timeout_s + 1.0) + " s at step " + std::to_string(next_) +
             ": missing " + missing_for_locked(next_);
    }
    sync_.cv.wait_for(lk, std::chrono::milliseconds(realtime ? 10 : 50));
  }
  return "";
}

void GroundStation::gather_reports(std::unique_lock<std::mutex>& lk) {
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

nlohmann::json GroundStation::extras_locked(bool ok, const std::string& error, bool operator_stop) const {
  nlohmann::json parts = nlohmann::json::object();
  for (td::Role r : kPeers) {
    const auto& p = session_->peer(r);
    nlohmann::json j = {{"reported", p.in_state(msg::RUN_DONE) || p.in_state(msg::RUN_ABORT)}};
    if (p.last) {
      const auto& m = *p.last;
      j.update({{"ok", m.ok()},
                {"message", m.message().to_string()},
                {"steps", m.step()},
                {"dropped_samples", m.dropped_samples()},
                {"duplicate_samples", m.duplicate_samples()},
                {"resends", m.resends()},
                {"deadline_misses", m.deadline_misses()},
                {"ticks", m.ticks()},
                {"deadline_miss_ratio", m.ticks() ? static_cast<double>(m.deadline_misses()) / static_cast<double>(m.ticks()) : 0.0},
                {"max_overrun_s", m.max_overrun_s()},
                {"max_sample_age_s", m.max_sample_age_s()},
                {"mean_sample_age_s", m.mean_sample_age_s()},
                {"wall_time_s", m.wall_time_s()}});
    }
    if (p.lost) j["lost"] = p.lost_detail;
    parts[td::participant_name(r)] = j;
  }
  nlohmann::json alarms = nlohmann::json::array();
  for (const auto& a : alarms_) {
    alarms.push_back({{"stream", stream_name(a.stream)},
                      {"participant", td::participant_name(stream_role(a.stream))},
                      {"raised_at_step", a.raised_at_step},
                      {"raised_at_s", static_cast<double>(a.raised_at_step) * scenario_.control_period_s},
                      {"detail", a.detail},
                      {"cleared_at_step", a.cleared_at_step ? nlohmann::json(*a.cleared_at_step) : nlohmann::json(nullptr)}});
  }
  const io::RowGaps gaps = recorder_ ? recorder_->gaps() : io::RowGaps{};
  const nlohmann::json cmds = command_log_.to_json();
  const double sps = wall_time_s_ > 0 ? static_cast<double>(next_) / wall_time_s_ : 0.0;
  return {{"runner", "tandem-ground-station"},
          {"mode", td::to_string(opts_.mode)},
          {"run_id", run_id_},
          {"domain", opts_.domain},
          {"controller", controller_},
          {"ok", ok},
          {"error", error},
          {"completed", next_ == scenario_.steps()},
          {"stopped_by_operator", operator_stop},
          {"steps_recorded", next_},
          {"wall_time_s", wall_time_s_},
          {"steps_per_s", sps},
          {"real_time_factor", sps * scenario_.control_period_s},
          {"ground_station",
           {{"dropped_samples", drops_.dropped()},
            {"duplicate_samples", drops_.duplicate},
            {"non_finite", drops_.non_finite},
            {"out_of_range", drops_.out_of_range},
            {"bad_time", drops_.bad_time},
            {"bad_id", drops_.bad_id}}},
          {"participants", parts},
          {"commands", cmds},
          {"alarms", alarms},
          {"steps_missing", missing_steps_},
          {"row_gaps", {{"tool", gaps.tool}, {"base", gaps.base}, {"cable", gaps.cable}}},
          {"tool_on_catenary_estimate_steps", estimated_steps_},
          {"rejoined", rejoin_ ? nlohmann::json{{"at_step", joined_at_step_}, {"rows_on_disk_before", resumed_rows_}}
                               : nlohmann::json(nullptr)}};
}

std::string GroundStation::claim_out_folder() {
  if (opts_.out_dir.empty()) return "";  // the default folder is named by the run id, claimed once it is known
  try {
    folder_lock_ = io::lock_run_folder(opts_.out_dir);
  } catch (const io::RunFolderRefused& e) {
    folder_refused_ = true;
    return e.what();
  } catch (const std::exception& e) {
    return e.what();
  }
  const std::string found = io::run_output_in(opts_.out_dir);
  // A real-time folder with its run.json may be this ground station's own run to rejoin: open_recorder()
  // decides once the run id is known. Anything else is refused now, before the participants start.
  const bool may_rejoin = opts_.mode == td::Mode::kRealtime && std::filesystem::exists(std::filesystem::path(opts_.out_dir) / "run.json");
  if (!found.empty() && !overwrite_ && !may_rejoin) {
    folder_refused_ = true;
    return "run folder '" + opts_.out_dir + "' already holds a run (" + found + "); use --overwrite or another --out";
  }
  return "";
}

std::string GroundStation::open_recorder() {
  namespace fs = std::filesystem;
  const fs::path info = dir_ / "run.json";
  try {
    if (!folder_lock_.held()) folder_lock_ = io::lock_run_folder(dir_);
    if (rejoin_ && fs::exists(info)) {
      nlohmann::json j;
      std::ifstream(info) >> j;
      const std::string folder_run = j.value("run_id", std::string());
      if (folder_run != run_id_) {
        folder_refused_ = true;
        return dir_.string() + " holds run " + folder_run + ", not run " + run_id_ + ": pass another --out";
      }
      std::int64_t last = -1;
      recorder_ = io::RunRecorder::resume(dir_, scenario_, &last);
      resumed_rows_ = last + 1;
      return "";
    }
    if (const std::string found = io::run_output_in(dir_); !found.empty() && !overwrite_) {
      folder_refused_ = true;
      return "run folder '" + dir_.string() + "' already holds a run (" + found + "); use --overwrite or another --out";
    }
    recorder_ = std::make_unique<io::RunRecorder>(dir_, scenario_);
    const nlohmann::json j = {{"run_id", run_id_}, {"scenario", scenario_.name}, {"scenario_hash", hash_},
                              {"mode", td::to_string(opts_.mode)}, {"start_time_ns", start_ns_}};
    io::write_file_atomically(info, j.dump(2) + "\n");
  } catch (const io::RunFolderRefused& e) {
    folder_refused_ = true;
    return e.what();
  } catch (const std::exception& e) {
    return std::string("run folder ") + dir_.string() + ": " + e.what();
  }
  return "";
}

int GroundStation::run() {
  if (std::string why = claim_out_folder(); !why.empty()) {
    log_.error("{}", why);
    std::fprintf(stderr, "tandem-ground-station: %s\n", why.c_str());
    // No RUN_STOP: the folder may be another run's, whose participants on this domain must not be stopped.
    return folder_refused_ ? 2 : 1;
  }
  std::unique_lock<std::mutex> lk(sync_.mu);
  lk.unlock();
  session_->publish(msg::RUN_ANNOUNCE, "waiting for the participants", true);
  lk.lock();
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
  dir_ = opts_.out_dir.empty() ? std::filesystem::path("runs") / run_id_ : std::filesystem::path(opts_.out_dir);
  // Real time: step 0 runs at the same instant everywhere, a little after the start reaches everyone.
  const std::int64_t start_ns = rejoin_ ? rejoin_->start_time_ns()
                                        : td::system_now_ns() + (opts_.mode == td::Mode::kRealtime ? 100'000'000 : 0);
  t0_ = td::steady_from_system_ns(start_ns);
  start_ns_ = start_ns;
  if (rejoin_) {
    joined_at_step_ = std::max<std::int64_t>(
        0, static_cast<std::int64_t>(std::chrono::duration<double>(Clock::now() - t0_).count() / scenario_.control_period_s));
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
  } else if (!opts_.commands_file.empty()) {
    std::ifstream f(opts_.commands_file);
    if (!f) {
      const std::string why = "cannot read commands file '" + opts_.commands_file + "'";
      log_.error("{}", why);
      session_->publish(msg::RUN_STOP, why, false);
      return 1;
    }
    int lineno = 0;
    for (std::string line; std::getline(f, line);) {
      ++lineno;
      const std::string where = opts_.commands_file + ":" + std::to_string(lineno) + ": ";
      submit(line, [this, where](const std::string& s) {
        std::printf("%s%s\n", where.c_str(), s.c_str());
        std::fflush(stdout);
      });
    }
  }
  session_->set_run_id(run_id_);
  lk.lock();
  phase_ = Phase::kRunning;
  next_ = std::max(next_, resumed_rows_);  // continue after the rows on disk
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
  const auto t0 = t0_;
  session_->set_start_time_ns(start_ns);
  session_->publish(msg::RUN_START, rejoin_ ? "rejoined" : "start", true);
  lk.lock();
  bool operator_stop = false;
  std::string error = record(lk, &operator_stop);
  if (error.empty() && !alarms_.empty()) {
    error = "completed with " + std::to_string(alarms_.size()) + " alarm(s): ";
    for (std::size_t i = 0; i < alarms_.size(); ++i)
      error += (i ? "; " : "") + std::string("step ") + std::to_string(alarms_[i].raised_at_step) + ": " + alarms_[i].detail;
  }
  wall_time_s_ = std::chrono::duration<double>(Clock::now() - t0).count();
  phase_ = Phase::kOver;
  lk.unlock();
  try {
    recorder_->close();  // checked: rows that did not reach the disk fail the run
  } catch (const std::exception& e) {
    if (error.empty()) error = e.what();
  }
  const bool ok = error.empty();
  session_->set_progress(next_, latest_t_s_);
  session_->publish(msg::RUN_STOP, ok ? (operator_stop ? "stopped by the operator" : "run complete") : error, ok);
  if (!ok) log_.error("run failed: {}", error);
  lk.lock();
  gather_reports(lk);
  const nlohmann::json extra = extras_locked(ok, error, operator_stop);
  lk.unlock();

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

  std::printf("scenario %s (%s), %s, %lld of %lld steps in %.3f s (%.0f steps/s, %.1fx real time)\n",
              scenario_.name.c_str(), hash_.c_str(), td::to_string(opts_.mode), static_cast<long long>(next_),
              scenario_.steps(), wall_time_s_, extra["steps_per_s"].get<double>(), extra["real_time_factor"].get<double>());
  std::printf("  %-4s rms %.5f m  max %.5f m  rms(5-10 s) %.5f m  final %.5f m\n", name.c_str(), m.rms_error_m,
              m.max_error_m, m.rms_error_5_10_m, m.final_error_m);
  for (const auto& [pname, p] : extra["participants"].items()) {
    std::printf("  %-22s dropped %llu  duplicates %llu  resends %llu  deadline misses %llu/%llu (worst %.4f s late)  "
                "max age %.4f s\n",
                pname.c_str(), p.value("dropped_samples", 0ULL), p.value("duplicate_samples", 0ULL),
                p.value("resends", 0ULL), p.value("deadline_misses", 0ULL), p.value("ticks", 0ULL),
                p.value("max_overrun_s", 0.0), p.value("max_sample_age_s", 0.0));
  }
  std::printf("  ground station: dropped %llu, duplicates %llu\n",
              static_cast<unsigned long long>(extra["ground_station"]["dropped_samples"].get<std::uint64_t>()),
              static_cast<unsigned long long>(extra["ground_station"]["duplicate_samples"].get<std::uint64_t>()));
  const std::string failure = ok ? output_error : error;
  if (failure.empty()) std::printf("%s; results in %s\n", operator_stop ? "stopped by the operator" : "run complete",
                                   std::filesystem::absolute(dir_).string().c_str());
  else std::printf("RUN FAILED: %s (partial results in %s)\n", failure.c_str(), std::filesystem::absolute(dir_).string().c_str());
  std::fflush(stdout);
  if (!failure.empty()) std::fprintf(stderr, "tandem-ground-station: %s\n", failure.c_str());
  return failure.empty() ? 0 : 1;
}

}  // namespace tandem::ground_station
