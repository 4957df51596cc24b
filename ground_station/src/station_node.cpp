#include "station_node.hpp"

#include "tandem/core/controller_kind.hpp"
#include "tandem/dds/convert.hpp"
#include "tandem/dds/reader_checks.hpp"
#include "tandem/io/scenario_yaml.hpp"

namespace tandem::ground_station {

namespace td = tandem::dds;

StationNode::StationNode(const app::NodeOptions& opts, const core::Scenario& scenario, td::NodeSync& sync,
                         spdlog::logger& log, bool overwrite)
    : opts_(opts),
      scenario_(scenario),
      hash_(io::scenario_hash(scenario)),
      sync_(sync),
      log_(log),
      overwrite_(overwrite),
      space_(scenario.dimension == 3),
      // Real time: a step is recorded once complete, or with what arrived once every stream is 2 x stale-after past it.
      assembly_({scenario.steps(), opts.mode == td::Mode::kRealtime, margin_steps(2.0 * opts.stale_after_s, scenario.control_period_s)}),
      assembly3_({scenario.steps(), opts.mode == td::Mode::kRealtime, margin_steps(2.0 * opts.stale_after_s, scenario.control_period_s)}),
      alarms_(margin_steps(opts.stale_after_s, scenario.control_period_s), space_) {
  progress_ = space_ ? static_cast<StepProgress*>(&assembly3_) : &assembly_;
  limits_ = td::sample_limits(scenario);
  td::ParticipantConfig cfg;
  cfg.name = td::participant_name(td::Role::kGroundStation);
  cfg.domain = opts.domain;
  cfg.role_slot = static_cast<int>(td::Role::kGroundStation);
  cfg.profile_file = opts.dds_profile;
  cfg.lease_duration_s = opts.lease_s;
  cfg.announcement_period_s = opts.lease_s / 4.0;
  cfg.security_dir = opts.security_dir;
  cfg.security_role = td::security_role(td::Role::kGroundStation);
  participant_ = std::make_unique<td::Participant>(cfg);
  log_.info("DDS participant '{}' on domain {}; QoS: {}", cfg.name, cfg.domain, participant_->qos_origin());
  session_ = std::make_unique<td::Session>(*participant_, td::Role::kGroundStation, sync_.mu, sync_.cv, log_,
                                           opts.lease_s);
  // The run hash every peer compares (app::run_hash), and the run's controller, named when a peer's differs.
  session_->set_identity(opts.scenario_hash, opts.mode, core::to_string(scenario.tool.controller));
  trajectory_writer_ = std::make_unique<td::Writer<msg::TrajectoryCommandPubSubType>>(
      *participant_, td::kTrajectoryCommandTopic, td::command_writer_qos());
  disturbance_writer_ = std::make_unique<td::Writer<msg::DisturbanceCommandPubSubType>>(
      *participant_, td::kDisturbanceCommandTopic, td::command_writer_qos());
  if (space_)
    trajectory3_writer_ = std::make_unique<td::Writer<msg::TrajectoryCommand3PubSubType>>(
        *participant_, td::kTrajectoryCommand3Topic, td::command_writer_qos());
  // The step streams of the run's dimension and the tool's plan (station_streams.hpp).
  auto take = [this](td::Verdict v, const std::function<Filed()>& file) { this->take(v, file); };
  if (space_)
    space_streams_ = std::make_unique<StationStreams<core::Spatial>>(
        *participant_, limits_, scenario.steps(), assembly3_, take,
        [this](core::ToolPlan3&& p, const std::string& why) { on_plan(std::move(p), why); });
  else
    planar_streams_ = std::make_unique<StationStreams<core::Planar>>(
        *participant_, limits_, scenario.steps(), assembly_, take,
        [this](core::ToolPlan&& p, const std::string& why) { on_plan(std::move(p), why); });
  ack_reader_ = std::make_unique<td::Reader<msg::CommandAckPubSubType>>(
      *participant_, td::kCommandAckTopic, td::command_reader_qos(), [this](const msg::CommandAck& m) { on_ack(m); },
      td::Samples::kAll);
}

StationNode::~StationNode() {
  ack_reader_.reset();
  space_streams_.reset();
  planar_streams_.reset();
  disturbance_writer_.reset();
  trajectory3_writer_.reset();
  trajectory_writer_.reset();
  session_.reset();
  participant_.reset();
}

// ---- DDS callbacks: validate, store, notify ----

void StationNode::take(td::Verdict v, const std::function<Filed()>& file) {
  bool wake = false;
  {
    std::lock_guard<std::mutex> lk(sync_.mu);
    if (v != td::Verdict::kOk) {
      drops_.count(v);
      return;
    }
    const Filed f = file();
    if (f == Filed::kDuplicate) ++drops_.duplicate;  // already recorded (a lockstep resend), or held
    if (f == Filed::kAhead) ++drops_.ahead;
    wake = f == Filed::kCompletesNext;
  }
  if (wake) sync_.cv.notify_all();  // the recorder's next step is complete
}

template <class V>
void StationNode::on_plan(core::ToolPlanT<V>&& plan, const std::string& why) {
  std::lock_guard<std::mutex> lk(sync_.mu);
  if (!why.empty()) {
    // A plan the station cannot draw: counted, the first one logged; the scene keeps the plan before it.
    if (plans_refused_++ == 0) log_.warn("plan from {} not drawn: {}", td::participant_name(td::Role::kTool), why);
    return;
  }
  log_.info("plan from {}: from step {} (command {}), {} segment(s)", td::participant_name(td::Role::kTool), plan.step,
            plan.command_id, plan.segments.size());
  note_plan_locked(plan);
}

void StationNode::on_ack(const msg::CommandAck& m) {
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
    note_event_locked({m.step(), m.t_s(), m.accepted() ? "ack" : "refused", text, m.command_id()});
    reply = it->second.reply;
  }
  log_.info("{}", text);
  if (reply) reply(text);
}

// ---- operator commands ----

void StationNode::submit(const std::string& line, const Reply& reply) {
  const ParseResult p = parse_command(line, limits_.commands, scenario_.dimension);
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
    const std::int64_t next = progress_->next();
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
  const std::int64_t step = progress_->next() > 0 ? progress_->next() - 1 : 0;
  const double t_s = progress_->latest_t_s();
  // Stamped with the station's step, noted (so that its acknowledgement is taken), published without the lock.
  auto publish = [&](auto& writer, auto& m, const char* responder, std::string text) {
    m.step(step);
    m.t_s(t_s);
    note_event_locked({step, t_s, "command", text, id});  // before its acknowledgement can come in
    commands_[id] = SentCommand{std::move(text), responder, reply};
    command_log_.open(id);
    lk.unlock();
    return writer.matched() > 0 && writer.write(m);
  };
  bool ok = false;
  if (const auto* t = std::get_if<core::TrajectoryCommand>(&c)) {
    core::TrajectoryCommand cmd = *t;
    cmd.command_id = id;
    if (cmd.waypoints.size() > td::kMaxWaypoints) {
      lk.unlock();
      reply("error: at most " + std::to_string(td::kMaxWaypoints) + " waypoints per command");
      return;
    }
    msg::TrajectoryCommand m;
    td::to_msg(cmd, m);
    ok = publish(*trajectory_writer_, m, td::participant_name(td::Role::kTool), describe(c));
  } else if (const auto* t3 = std::get_if<core::TrajectoryCommand3>(&c)) {
    core::TrajectoryCommand3 cmd = *t3;
    cmd.command_id = id;
    msg::TrajectoryCommand3 m;
    td::to_msg(cmd, m);
    ok = publish(*trajectory3_writer_, m, td::participant_name(td::Role::kTool), describe(c));
  } else if (const auto* d = std::get_if<DisturbanceRequest>(&c)) {
    DisturbanceRequest req = *d;
    req.cmd.command_id = id;
    if (!req.start_given) req.cmd.disturbance.start_s = t_s;
    msg::DisturbanceCommand m;
    td::to_msg(req.cmd, m);
    ok = publish(*disturbance_writer_, m, td::participant_name(td::Role::kBase), describe(Command{req}));
  }
  lk.lock();
  auto& entry = commands_[id];
  // The acknowledgement may already be in (the responder was faster than this thread): kept, not overwritten.
  command_log_.sent(id, entry.text, step, ok);
  if (!ok) note_event_locked({step, t_s, "refused", "not delivered: " + entry.responder + " is not connected", id});
  lk.unlock();
  if (ok) {
    log_.info("command {} sent to {}: {}", id, entry.responder, entry.text);
    reply("command " + std::to_string(id) + " sent to " + entry.responder + ": " + entry.text);
  } else {
    reply("error: command " + std::to_string(id) + " not delivered: " + entry.responder + " is not connected");
  }
}

void StationNode::set_live(live::LiveServer* server) {
  std::lock_guard<std::mutex> lk(sync_.mu);
  live_ = server;
}

template <class V>
void StationNode::note_plan_locked(const core::ToolPlanT<V>& plan) {
  std::vector<V> path = plan.path_m();
  nlohmann::json points = nlohmann::json::array();
  for (const V& p : path) points.push_back(std::vector<double>(p.data(), p.data() + p.size()));
  plans_.push_back({{"step", plan.step}, {"t_s", plan.t_s}, {"command_id", plan.command_id}, {"path_m", points}});
  if (live_) live_->set_desired_path(path, plan.step);
  // run.mcap's planar scene draws it from that step on (the 3-D scene draws the scenario's planned path).
  if constexpr (std::is_same_v<V, core::Vec2>) plan_changes_.push_back({plan.step, std::move(path)});
}

void StationNode::note_event_locked(io::live::Event e) {
  if (live_) live_->event(e);
  events_.push_back(std::move(e));
}

bool StationNode::endpoints_matched() const {
  // The run-control writer too: RUN_START must not go out before every peer's reader has matched it (under
  // loss, discovery of one endpoint can lag the others by a builtin heartbeat period, seconds).
  // Both vehicles take commands and write CommandAck; the tool's trajectory commands go on the run's dimension's
  // topic (TrajectoryCommand3 in 3-D).
  const int trajectory_readers = space_ ? trajectory3_writer_->matched() : trajectory_writer_->matched();
  const bool commands =
      ack_reader_->matched() >= 2 && trajectory_readers >= 1 && disturbance_writer_->matched() >= 1;
  const bool plan = space_ ? space_streams_->plan_matched() : planar_streams_->plan_matched();
  return session_->control_readers() >= 3 && vehicle_streams_matched() && cable_stream_matched() && commands && plan;
}

bool StationNode::vehicle_streams_matched() const {
  return space_ ? space_streams_->vehicle_streams_matched() : planar_streams_->vehicle_streams_matched();
}

bool StationNode::cable_stream_matched() const {
  return space_ ? space_streams_->cable_stream_matched() : planar_streams_->cable_stream_matched();
}

}  // namespace tandem::ground_station
