#include "ground_station.hpp"

#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>

#include "tandem/dds/convert.hpp"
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

GroundStation::GroundStation(const td::NodeOptions& opts, const core::Scenario& scenario, td::NodeSync& sync,
                             spdlog::logger& log)
    : opts_(opts), scenario_(scenario), hash_(io::scenario_hash(scenario)), sync_(sync), log_(log) {
  limits_.period_s = scenario.control_period_s;
  td::ParticipantConfig cfg;
  cfg.name = td::participant_name(td::Role::kGroundStation);
  cfg.domain = opts.domain;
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
bool GroundStation::store_locked(std::int64_t step, std::optional<T> Partial::*field, const T& value) {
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
    wake = store_locked(s.step, id == core::VehicleId::kBase ? &Partial::base : &Partial::tool, s);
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
    wake = store_locked(s.step, &Partial::cable, s);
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
    wake = store_locked(t.step, &Partial::telemetry, t);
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
    it->second.log["ack"] = {{"accepted", m.accepted()}, {"reason", m.reason().to_string()}, {"by", who},
                             {"step", m.step()}, {"t_s", m.t_s()}};
    reply = it->second.reply;
  }
  log_.info("{}", text);
  if (reply) reply(text);
}

// ---- operator commands ----

void GroundStation::submit(const std::string& line, const Reply& reply) {
  const ParseResult p = parse_command(line);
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
    lk.unlock();
    ok = disturbance_writer_->matched() > 0 && disturbance_writer_->write(m);
  }
  lk.lock();
  auto& entry = commands_[id];
  entry.log = {{"id", id}, {"command", entry.text}, {"sent_at_step", step}, {"published", ok}};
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
  return vehicle_reader_->matched() >= 1 && tool_vehicle_reader_->matched() >= 1 && cable_reader_->matched() >= 1 && telemetry_reader_->matched() >= 1 &&
         ack_reader_->matched() >= 2 && trajectory_writer_->matched() >= 1 && disturbance_writer_->matched() >= 1;
}

std::string GroundStation::wait_for_peers(std::unique_lock<std::mutex>& lk) {
  const auto give_up = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                          std::chrono::duration<double>(opts_.join_timeout_s));
  log_.info("waiting for tandem-base-uav, tandem-tool-uav, tandem-cable-sim on domain {} (scenario {} {})",
            opts_.domain, scenario_.name, hash_);
  std::string last_missing;
  for (;;) {
    if (sync_.interrupted.load()) return "interrupted while waiting for the participants";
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
      if (p.last->state() != msg::RUN_READY) not_ready.push_back(name);
    }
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

std::string GroundStation::record(std::unique_lock<std::mutex>& lk, bool* operator_stop) {
  const std::int64_t n = scenario_.steps();
  // A healthy peer reports a stall itself within its peer timeout; this is the backstop.
  const auto stall = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(opts_.peer_timeout_s + 1.0));
  auto last_progress = Clock::now();
  std::vector<core::StepRecord> ready;
  while (next_ < n) {
    while (next_ < n) {
      auto it = partial_.find(next_);
      if (it == partial_.end() || !it->second.complete()) break;
      ready.push_back({*it->second.tool, *it->second.base, *it->second.cable, *it->second.telemetry});
      partial_.erase(it);
      latest_t_s_ = ready.back().tool.t_s;
      ++next_;
    }
    if (!ready.empty()) {
      lk.unlock();
      std::string error;
      for (const auto& r : ready) {
        recorder_->record(r);
        if (r.cable.status != core::CableStatus::kOk && error.empty())  // as the in-process run: stop there
          error = std::string("cable: ") + core::to_string(r.cable.status) + " at step " + std::to_string(r.cable.step);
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
    if (std::string lost = session_->lost_peer({td::Role::kBase, td::Role::kTool, td::Role::kCable}); !lost.empty())
      return "lost " + lost;
    if (Clock::now() - last_progress > stall) {
      return "no progress for " + std::to_string(opts_.peer_timeout_s + 1.0) + " s at step " + std::to_string(next_) +
             ": missing " + missing_for_locked(next_);
    }
    sync_.cv.wait_for(lk, std::chrono::milliseconds(50));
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
  nlohmann::json cmds = nlohmann::json::array();
  for (const auto& [id, c] : commands_) cmds.push_back(c.log);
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
          {"commands", cmds}};
}

int GroundStation::run() {
  std::unique_lock<std::mutex> lk(sync_.mu);
  lk.unlock();
  session_->publish(msg::RUN_ANNOUNCE, "waiting for the participants", true);
  lk.lock();
  if (std::string why = wait_for_peers(lk); !why.empty()) {
    phase_ = Phase::kOver;
    lk.unlock();
    log_.error("{}", why);
    std::fprintf(stderr, "tandem-ground-station: %s\n", why.c_str());
    session_->publish(msg::RUN_STOP, why, false);
    return 1;
  }
  controller_ = session_->peer(td::Role::kTool).last->controller().to_string();
  run_id_ = timestamp_run_id();
  dir_ = opts_.out_dir.empty() ? std::filesystem::path("runs") / run_id_ : std::filesystem::path(opts_.out_dir);
  lk.unlock();
  try {
    recorder_ = std::make_unique<io::RunRecorder>(dir_, scenario_);
  } catch (const std::exception& e) {
    log_.error("{}", e.what());
    session_->publish(msg::RUN_STOP, e.what(), false);
    return 1;
  }
  if (!opts_.commands_file.empty()) {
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
  lk.unlock();
  log_.info("all participants ready (tool controller {}); starting run {} in {} mode into {}", controller_, run_id_,
            td::to_string(opts_.mode), dir_.string());
  std::printf("running %s: %lld steps, %s, recording into %s\n", scenario_.name.c_str(), scenario_.steps(),
              td::to_string(opts_.mode), dir_.string().c_str());
  std::fflush(stdout);
  // Real time: step 0 runs at the same instant everywhere, a little after the start reaches everyone.
  const std::int64_t start_ns = td::system_now_ns() + (opts_.mode == td::Mode::kRealtime ? 100'000'000 : 0);
  session_->set_start_time_ns(start_ns);
  const auto t0 = td::steady_from_system_ns(start_ns);
  session_->publish(msg::RUN_START, "start", true);
  lk.lock();
  bool operator_stop = false;
  const std::string error = record(lk, &operator_stop);
  wall_time_s_ = std::chrono::duration<double>(Clock::now() - t0).count();
  phase_ = Phase::kOver;
  const bool ok = error.empty();
  lk.unlock();
  recorder_->flush();
  session_->set_progress(next_, latest_t_s_);
  session_->publish(msg::RUN_STOP, ok ? (operator_stop ? "stopped by the operator" : "run complete") : error, ok);
  if (!ok) log_.error("run failed: {}", error);
  lk.lock();
  gather_reports(lk);
  const nlohmann::json extra = extras_locked(ok, error, operator_stop);
  lk.unlock();

  const io::TrackingMetrics m = recorder_->metrics();
  const std::string name = controller_.empty() ? "unknown" : controller_;
  try {
    io::write_summary(dir_, scenario_, {{name, m}}, extra);
  } catch (const std::exception& e) {
    log_.error("summary.json: {}", e.what());
  }
  std::string why;
  if (!io::write_tracking_plot(dir_ / "tracking.png", {{name, dir_}}, &why)) log_.warn("no tracking.png: {}", why);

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
  if (ok) std::printf("%s; results in %s\n", operator_stop ? "stopped by the operator" : "run complete",
                      std::filesystem::absolute(dir_).string().c_str());
  else std::printf("RUN FAILED: %s (partial results in %s)\n", error.c_str(), std::filesystem::absolute(dir_).string().c_str());
  std::fflush(stdout);
  return ok ? 0 : 1;
}

}  // namespace tandem::ground_station
