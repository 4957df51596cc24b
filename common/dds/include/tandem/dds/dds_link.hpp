#pragma once
/// @file dds_link.hpp
/// A stepping participant's DDS side around its SteppingShell (tandem/dds/stepping_shell.hpp): the participant,
/// its run-control session (tandem/dds/node.hpp) as the shell's RunLink, and the acknowledgements of the ground
/// station's commands. A node declares its DdsLink before its endpoints (so that they go first) and after its
/// shell and logic (which their callbacks use).
#include <cstdint>
#include <memory>
#include <string>

#include <spdlog/logger.h>

#include "tandem/core/samples.hpp"
#include "tandem/dds/node.hpp"
#include "tandem/dds/stepping_shell.hpp"

namespace tandem::dds {

class DdsLink final : public RunLink {
 public:
  /// Creates the participant of `role` and its session. controller: in the RunControl identity (the tool's,
  /// else ""). Throws std::runtime_error.
  DdsLink(Role role, const NodeConfig& opts, NodeSync& sync, spdlog::logger& log, const std::string& controller = "");
  ~DdsLink() override;
  DdsLink(const DdsLink&) = delete;
  DdsLink& operator=(const DdsLink&) = delete;

  Participant& participant() { return *participant_; }

  /// join_run; once joined, the process's threads take their real-time priority (raise_process_priority).
  JoinResult join(std::unique_lock<std::mutex>& lk, const std::function<std::string()>& unmatched) override;
  std::optional<RunStop> stop() const override;
  std::string lost_peer(const std::vector<Role>& roles) const override { return session_->lost_peer(roles); }
  std::int64_t recorded_steps() const override { return session_->recorded_steps(); }
  void finish(std::unique_lock<std::mutex>& lk, bool ok, const std::string& message, const NodeStats& stats,
              double linger_s, const std::function<void()>& resend) override;

 private:
  NodeConfig opts_;
  NodeSync& sync_;
  spdlog::logger& log_;
  std::unique_ptr<Participant> participant_;
  std::unique_ptr<Session> session_;
};

/// A vehicle's acknowledgements of the ground station's commands (CommandAck). Not thread-safe: the stepping
/// thread's (one at a time).
class CommandAcks {
 public:
  CommandAcks(Participant& p, Role responder);
  /// Acknowledges command `id` as applied (or refused, r.reason) at `step`, simulation time t_s.
  void send(std::uint64_t id, std::int64_t step, double t_s, const core::CommandResult& r, spdlog::logger& log);
  int matched() const { return writer_.matched(); }
  const std::string& topic() const { return writer_.topic(); }

 private:
  Writer<msg::CommandAckPubSubType> writer_;
  msg::CommandAck msg_;
};

}  // namespace tandem::dds
