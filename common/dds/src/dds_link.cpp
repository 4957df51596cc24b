#include "tandem/dds/dds_link.hpp"

#include "tandem/core/wire_bounds.hpp"
#include "tandem/dds/qos.hpp"

namespace tandem::dds {

DdsLink::DdsLink(Role role, const NodeConfig& opts, NodeSync& sync, spdlog::logger& log, const std::string& controller)
    : opts_(opts), sync_(sync), log_(log) {
  ParticipantConfig cfg;
  cfg.name = participant_name(role);
  cfg.domain = opts.domain;
  cfg.role_slot = static_cast<int>(role);
  cfg.profile_file = opts.dds_profile;
  cfg.lease_duration_s = opts.lease_s;
  cfg.announcement_period_s = opts.lease_s / 4.0;
  cfg.security_dir = opts.security_dir;
  cfg.security_role = security_role(role);
  participant_ = std::make_unique<Participant>(cfg);
  log_.info("DDS participant '{}' on domain {}; QoS: {}", cfg.name, cfg.domain, participant_->qos_origin());
  session_ = std::make_unique<Session>(*participant_, role, sync_.mu, sync_.cv, log_, opts.lease_s);
  session_->set_identity(opts.scenario_hash, opts.mode, controller);
}

DdsLink::~DdsLink() {
  // The node has destroyed its endpoints already.
  session_.reset();
  participant_.reset();
}

JoinResult DdsLink::join(std::unique_lock<std::mutex>& lk, const std::function<std::string()>& unmatched) {
  JoinResult join = join_run(*session_, sync_, lk, unmatched, opts_.scenario_hash, opts_.join_timeout_s, log_);
  if (join.ok) raise_process_priority(opts_.rt_priority, log_);  // our run: from here on at real-time priority
  return join;
}

std::optional<RunStop> DdsLink::stop() const {
  const auto& s = session_->stop();
  if (!s) return std::nullopt;
  return RunStop{s->ok(), s->message().to_string()};
}

void DdsLink::finish(std::unique_lock<std::mutex>& lk, bool ok, const std::string& message, const NodeStats& stats,
                     double linger_s, const std::function<void()>& resend) {
  finish_run(*session_, sync_, lk, ok, message, stats, linger_s, opts_.resend_interval_s, resend, log_);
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
  msg_.reason(r.reason.substr(0, core::wire::kMaxReasonChars));  // the IDL bound
  if (!writer_.write(msg_)) log.warn("command {}: ack not sent", id);
}

}  // namespace tandem::dds
