#include "command_desk.hpp"

#include "tandem/dds/convert.hpp"
#include "tandem/dds/qos.hpp"

namespace tandem::ground_station {

namespace td = tandem::dds;

template <class D>
CommandDesk<D>::CommandDesk(td::Participant& p, const td::SampleLimits& limits, spdlog::logger& log, DeskHost host)
    : limits_(limits), log_(log), host_(std::move(host)) {
  trajectory_writer_ = std::make_unique<td::Writer<typename Wire::TrajectoryCommandMsg>>(p, Wire::kTrajectoryCommand,
                                                                                         td::command_writer_qos());
  disturbance_writer_ = std::make_unique<td::Writer<msg::DisturbanceCommandPubSubType>>(
      p, td::kDisturbanceCommandTopic, td::command_writer_qos());
  ack_reader_ = std::make_unique<td::Reader<msg::CommandAckPubSubType>>(
      p, td::kCommandAckTopic, td::command_reader_qos(), [this](const msg::CommandAck& m) { on_ack(m); },
      td::Samples::kAll);
}

template <class D>
CommandDesk<D>::~CommandDesk() {
  ack_reader_.reset();  // first: its callback uses this object
  disturbance_writer_.reset();
  trajectory_writer_.reset();
}

template <class D>
bool CommandDesk<D>::matched() const {
  // Both vehicles take commands and write CommandAck; the tool's trajectory commands go on D's topic.
  return ack_reader_->matched() >= 2 && trajectory_writer_->matched() >= 1 && disturbance_writer_->matched() >= 1;
}

template <class D>
void CommandDesk<D>::on_ack(const msg::CommandAck& m) {
  const auto role = static_cast<td::Role>(m.responder_role());
  const std::string who = m.responder_role() <= 3 ? td::participant_name(role) : "unknown participant";
  std::string text = "ack " + std::to_string(m.command_id()) + ": " + (m.accepted() ? "accepted" : "refused") +
                     " by " + who + " at step " + std::to_string(m.step());
  if (!m.accepted()) text += ": " + m.reason().to_string();
  Reply reply;
  {
    std::lock_guard<std::mutex> lk(*host_.mu);
    auto it = commands_.find(m.command_id());
    if (it == commands_.end()) {
      log_.warn("acknowledgement for unknown command {} from {}", m.command_id(), who);
      return;
    }
    command_log_.acked(m.command_id(), {{"accepted", m.accepted()}, {"reason", m.reason().to_string()}, {"by", who},
                                        {"step", m.step()}, {"t_s", m.t_s()}});
    host_.event({m.step(), m.t_s(), m.accepted() ? "ack" : "refused", text, m.command_id()});
    reply = it->second.reply;
  }
  log_.info("{}", text);
  if (reply) reply(text);
}

template <class D>
template <class Writer, class Msg>
bool CommandDesk<D>::publish(std::unique_lock<std::mutex>& lk, Writer& writer, Msg& m, std::uint64_t id,
                             std::int64_t step, double t_s, const char* responder, std::string text,
                             const Reply& reply) {
  // Stamped with the station's step, noted (so that its acknowledgement is taken), published without the lock.
  m.step(step);
  m.t_s(t_s);
  host_.event({step, t_s, "command", text, id});  // before its acknowledgement can come in
  commands_[id] = SentCommand{std::move(text), responder, reply};
  command_log_.open(id);
  lk.unlock();
  return writer.matched() > 0 && writer.write(m);
}

template <class D>
void CommandDesk<D>::submit(const std::string& line, const Reply& reply) {
  const ParseResult p = parse_command(line, limits_.commands, D::kDimension);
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
  std::unique_lock<std::mutex> lk(*host_.mu);
  if (std::holds_alternative<StatusCommand>(c)) {
    const std::string status = host_.status();
    lk.unlock();
    reply(status);
    return;
  }
  if (host_.over()) {
    lk.unlock();
    reply("error: the run is over");
    return;
  }
  if (std::holds_alternative<StopCommand>(c)) {
    host_.stop();
    lk.unlock();
    reply("stopping the run");
    return;
  }
  const std::uint64_t id = ++next_command_id_;
  const std::int64_t step = host_.step();
  const double t_s = host_.t_s();
  bool ok = false;
  if (const auto* t = std::get_if<typename D::TrajectoryCommand>(&c)) {  // the parser gives D's form only
    typename D::TrajectoryCommand cmd = *t;
    cmd.command_id = id;
    if (cmd.waypoints.size() > td::kMaxWaypoints) {
      lk.unlock();
      reply("error: at most " + std::to_string(td::kMaxWaypoints) + " waypoints per command");
      return;
    }
    typename Wire::TrajectoryCommandMsg::type m;
    td::to_msg(cmd, m);
    ok = publish(lk, *trajectory_writer_, m, id, step, t_s, td::participant_name(td::Role::kTool), describe(c), reply);
  } else if (const auto* d = std::get_if<DisturbanceRequest>(&c)) {
    DisturbanceRequest req = *d;
    req.cmd.command_id = id;
    if (!req.start_given) req.cmd.disturbance.start_s = t_s;
    msg::DisturbanceCommand m;
    td::to_msg(req.cmd, m);
    ok = publish(lk, *disturbance_writer_, m, id, step, t_s, td::participant_name(td::Role::kBase),
                 describe(Command{req}), reply);
  } else {
    lk.unlock();
    reply("error: not a command of a " + std::string(D::kName) + " run");
    return;
  }
  lk.lock();
  auto& entry = commands_[id];
  // The acknowledgement may already be in (the responder was faster than this thread): kept, not overwritten.
  command_log_.sent(id, entry.text, step, ok);
  if (!ok) host_.event({step, t_s, "refused", "not delivered: " + entry.responder + " is not connected", id});
  const std::string text = entry.text, responder = entry.responder;
  lk.unlock();
  if (ok) {
    log_.info("command {} sent to {}: {}", id, responder, text);
    reply("command " + std::to_string(id) + " sent to " + responder + ": " + text);
  } else {
    reply("error: command " + std::to_string(id) + " not delivered: " + responder + " is not connected");
  }
}

template class CommandDesk<core::Planar>;
template class CommandDesk<core::Spatial>;

}  // namespace tandem::ground_station
