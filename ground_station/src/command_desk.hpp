#pragma once
/// @file command_desk.hpp
/// The ground station's command desk, once for both dimensions (D = core::Planar, core::Spatial): an operator line
/// (the terminal, the command port, --commands FILE, the live page) is parsed (commands.hpp, D's forms), given a
/// fresh command id, stamped with the station's step and published to its responder (D's TrajectoryCommand to the
/// tool, DisturbanceCommand to the base; dds::Wire<D>); the responder's CommandAck is matched to it and reported to
/// whoever sent it. Each command and acknowledgement goes to the station's events (alarms, commands, acks: the live
/// view and run.mcap) and to summary.json's "commands" (CommandLog). status, stop and help are answered from what
/// the station tells it. The desk works under the station's mutex (DeskHost::mu), which guards the station's
/// phase and step progress as well.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include <spdlog/logger.h>

#include "command_log.hpp"
#include "commands.hpp"
#include "tandem/dds/participant.hpp"
#include "tandem/dds/run_types.hpp"
#include "tandem/dds/validate.hpp"
#include "tandem/dds/wire.hpp"
#include "tandem/io/live_channels.hpp"

namespace tandem::ground_station {

/// Where a command's answers go (stdout, a TCP connection). Called from any thread.
using Reply = std::function<void(const std::string&)>;

/// What the desk asks of the station; every call but `mu` under that mutex.
struct DeskHost {
  std::mutex* mu{nullptr};
  /// "running: 12 of 5000 steps recorded" (the answer to status).
  std::function<std::string()> status;
  /// The run is over: commands are refused.
  std::function<bool()> over;
  /// The operator's stop: the run thread ends the recording.
  std::function<void()> stop;
  /// The step a command is stamped with (the last one recorded) and its time.
  std::function<std::int64_t()> step;
  std::function<double()> t_s;
  /// An event (command, acknowledgement, refusal) for the live view and run.mcap.
  std::function<void(io::live::Event)> event;
};

template <class D>
class CommandDesk {
 public:
  using Wire = dds::Wire<D>;

  /// The writers of the commands and the reader of the acknowledgements on `p`.
  CommandDesk(dds::Participant& p, const dds::SampleLimits& limits, spdlog::logger& log, DeskHost host);
  ~CommandDesk();
  CommandDesk(const CommandDesk&) = delete;
  CommandDesk& operator=(const CommandDesk&) = delete;

  /// One operator line (any thread): `reply` gets the immediate answer and, later, the acknowledgement.
  void submit(const std::string& line, const Reply& reply);
  /// Both vehicles' acknowledgement writers and the responders' command readers have matched.
  bool matched() const;
  /// summary.json's "commands" (under the host's mutex).
  const CommandLog& log() const { return command_log_; }

 private:
  struct SentCommand {
    std::string text;
    std::string responder;
    Reply reply;
  };
  void on_ack(const msg::CommandAck& m);
  /// Publishes `m` as command `id` (text `text`, to `responder`) with the lock `lk` held on entry, released on return.
  template <class Writer, class Msg>
  bool publish(std::unique_lock<std::mutex>& lk, Writer& writer, Msg& m, std::uint64_t id, std::int64_t step,
               double t_s, const char* responder, std::string text, const Reply& reply);

  const dds::SampleLimits& limits_;
  spdlog::logger& log_;
  DeskHost host_;
  // Guarded by *host_.mu:
  std::uint64_t next_command_id_{0};
  std::map<std::uint64_t, SentCommand> commands_;
  CommandLog command_log_;

  std::unique_ptr<dds::Writer<typename Wire::TrajectoryCommandMsg>> trajectory_writer_;
  std::unique_ptr<dds::Writer<msg::DisturbanceCommandPubSubType>> disturbance_writer_;
  std::unique_ptr<dds::Reader<msg::CommandAckPubSubType>> ack_reader_;
};

extern template class CommandDesk<core::Planar>;
extern template class CommandDesk<core::Spatial>;

}  // namespace tandem::ground_station
