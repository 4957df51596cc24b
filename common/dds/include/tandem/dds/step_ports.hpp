#pragma once
/// @file step_ports.hpp
/// What the three stepping nodes (tool, base and cable, each written once over the dimension D) share around their
/// step: the shell and the DDS link (StepNode), a step stream written and kept for lockstep resends (StepWriter),
/// the readers that feed a SteppingShell input with the vehicles' and the cable's states of D, each sample
/// validated before the shell accepts it, and a vehicle's commands from the ground station (CommandPort).
#include <cstddef>
#include <concepts>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <spdlog/logger.h>

#include "tandem/dds/convert.hpp"
#include "tandem/dds/dds_link.hpp"
#include "tandem/dds/reader_checks.hpp"
#include "tandem/dds/participant.hpp"
#include "tandem/dds/qos.hpp"
#include "tandem/dds/stepping_shell.hpp"
#include "tandem/dds/wire.hpp"

namespace tandem::dds {

template <class PubSubT, class Cmd>
class CommandPort;

/// A stepping node of one role: its log, the limits its readers check samples against, its stepping shell, its
/// DDS link and its endpoints, each with the peers it must have matched before the node joins a run, and the step
/// streams it re-publishes while lockstep waits. The node derives from it, supplies its step (StepProcess's
/// open_step, step, close_step, log_end) and calls close_link() in its destructor.
class StepNode : private StepProcess {
 public:
  StepNode(const StepNode&) = delete;
  StepNode& operator=(const StepNode&) = delete;
  /// Runs until the end of the run; returns the exit status (0 ok, 1 failed, 2 refused).
  int run() { return shell_.run(*link_, *this); }

 protected:
  StepNode(Role role, const NodeConfig& opts, const core::Scenario& scenario, NodeSync& sync, spdlog::logger& log)
      : log_(log), limits_(sample_limits(scenario)),
        shell_(shell_config(role, opts, scenario.steps(), scenario.control_period_s), sync, log), role_(role) {}
  /// Creates the participant (once the node's logic has accepted the scenario); returns it for the endpoints.
  Participant& open_link(const NodeConfig& opts, NodeSync& sync, const std::string& controller = "") {
    link_ = std::make_unique<DdsLink>(role_, opts, sync, log_, controller);
    return link_->participant();
  }
  /// The node's destructor, first: deletes the readers (their callbacks use the node: in lockstep the one that
  /// completes a step runs it), then the step streams' and the other writers, then the participant.
  void close_link();

  /// Keeps reader `r` until close_link(); the node joins a run only once it has `writers` writers matched.
  template <class R>
  void keep_reader(std::unique_ptr<R> r, int writers) {
    need(*r, "writers", writers);
    readers_.push_back(std::move(r));
  }
  /// Keeps writer `w` (a Writer, CommandAcks) until close_link(), once it has `readers` readers matched.
  template <class W>
  W& keep_writer(std::unique_ptr<W> w, int readers) {
    W& kept = *w;
    need(kept, "readers", readers);
    writers_.push_back(std::move(w));
    return kept;
  }
  /// Opens step stream `w` on `topic` (StepWriter::open), closed by close_link(); the node joins once it has
  /// `readers` readers matched, and in lockstep it re-publishes its latest samples while the shell waits.
  template <class W>
  void open_step_stream(W& w, Participant& p, const char* topic, int readers) {
    w.open(p, topic);
    need(w, "readers", readers);
    resends_.push_back([this, &w] { w.resend(log_); });
    step_streams_.push_back([&w] { w.close(); });
  }
  /// Opens command port `port` on `topic`: its reader (each command checked against limits_) and its
  /// acknowledgements from this node's role, both needing the ground station before the node joins.
  template <class PubSubT, class Cmd>
  void open_commands(CommandPort<PubSubT, Cmd>& port, Participant& p, const char* topic) {
    CommandAcks& acks = keep_writer(std::make_unique<CommandAcks>(p, role_), 1);
    keep_reader(port.open(acks, p, topic, limits_), 1);
  }

  spdlog::logger& log_;
  SampleLimits limits_;
  SteppingShell shell_;

 private:
  struct Need {
    std::string topic;
    const char* peers;  ///< "readers" or "writers"
    int n;
    std::function<int()> matched;
  };
  /// Endpoint e (outliving the join) has n `peers` matched before the node joins a run.
  template <class E>
  void need(const E& e, const char* peers, int n) {
    needs_.push_back({e.topic(), peers, n, [&e] { return e.matched(); }});
  }
  std::string unmatched_endpoints() const final;
  void resend_latest() final {
    for (const auto& resend : resends_) resend();
  }

  Role role_;
  std::unique_ptr<DdsLink> link_;
  std::vector<Need> needs_;
  std::vector<std::function<void()>> resends_;
  std::vector<std::shared_ptr<void>> readers_;
  std::vector<std::function<void()>> step_streams_;  ///< closes each
  std::vector<std::shared_ptr<void>> writers_;
};

/// Converts s into m (a message object of the calling thread) and writes it; a write that timed out is logged as
/// "WHAT STEP: write timed out" and `hint`.
template <class PubSubT, class Sample>
void write_step(Writer<PubSubT>& w, const Sample& s, typename PubSubT::type& m, spdlog::logger& log,
                const char* what, const char* hint = "") {
  to_msg(s, m);
  if (!w.write(m)) log.warn("{} {}: write timed out{}", what, s.step, hint);
}

/// Which of a step stream's kept samples a lockstep resend re-publishes, as offsets from k, the step being waited
/// for (tandem/dds/lockstep.hpp): a vehicle its states k - 1 and k (the kinematic base can be one step ahead of a
/// peer that lost its previous state), the cable its CableState k - 2 and k - 1 (k - 1 is its newest).
struct ResendOffsets {
  std::int64_t first;
  std::int64_t second;
};
inline constexpr ResendOffsets kVehicleResends{-1, 0};
inline constexpr ResendOffsets kCableResends{-2, -1};

/// A step stream the node writes (its VehicleState or CableState, planar or 3-D): the writer, the samples of the
/// last N steps for lockstep resends, and one message object for each thread that writes (the stepping thread,
/// the shell's own thread for resends).
template <class PubSubT, class Sample, std::size_t N = 16>
class StepWriter {
 public:
  /// `what` names the stream in the log (the IDL type: "VehicleState3").
  StepWriter(SteppingShell& shell, const char* what, ResendOffsets resends)
      : shell_(shell), out_(shell.mutex()), what_(what), resends_(resends) {}
  /// Creates the writer on `topic` (the step QoS).
  void open(Participant& p, const char* topic) {
    writer_ = std::make_unique<Writer<PubSubT>>(p, topic, step_writer_qos());
  }
  /// Deletes the writer (before the participant).
  void close() { writer_.reset(); }
  int matched() const { return writer_->matched(); }
  const std::string& topic() const { return writer_->topic(); }

  /// Keeps s for resends (before it is written, so that a resend finds it).
  void keep(const Sample& s) { out_.keep(s); }
  /// Writes s (the stepping thread).
  void publish(const Sample& s, spdlog::logger& log) { write(s, msg_, log); }
  /// Keeps s, then writes it: a vehicle's state that opens its step.
  void keep_and_publish(const Sample& s, spdlog::logger& log) {
    keep(s);
    publish(s, log);
  }
  /// Re-publishes the kept samples of the resend offsets (the shell's thread).
  void resend(spdlog::logger& log) {
    for (const auto& s : shell_.resends(out_, {resends_.first, resends_.second})) write(s, resend_msg_, log);
  }

 private:
  void write(const Sample& s, typename PubSubT::type& m, spdlog::logger& log) {
    write_step(*writer_, s, m, log, what_, " (recorder not keeping up?)");
  }

  SteppingShell& shell_;
  Output<Sample, N> out_;
  const char* what_;
  ResendOffsets resends_;
  std::unique_ptr<Writer<PubSubT>> writer_;
  typename PubSubT::type msg_;         // the stepping thread's (one at a time)
  typename PubSubT::type resend_msg_;  // the shell's own thread's (resends)
};

/// A vehicle's commands from the ground station (DisturbanceCommand for the base, D's TrajectoryCommand for the
/// tool): the reader, whose callback converts each command (from_msg) and checks it against the node's limits
/// (check(cmd, limits)), queueing it, or its refusal with the reason, for the stepping thread; and the
/// acknowledgements (CommandAck) of each at the step the node applies it.
template <class PubSubT, class Cmd>
class CommandPort {
 public:
  explicit CommandPort(SteppingShell& shell) : shell_(shell), queue_(shell.mutex()) {}
  /// Acknowledges on `acks` from now on; returns the reader on `topic` (every sample taken, the command reader
  /// QoS), which the caller keeps until the port and lim are gone (StepNode::open_commands).
  std::unique_ptr<Reader<PubSubT>> open(CommandAcks& acks, Participant& p, const char* topic, const SampleLimits& lim) {
    acks_ = &acks;
    return std::make_unique<Reader<PubSubT>>(
        p, topic, command_reader_qos(), [this, &lim](const typename PubSubT::type& m) { queue_.push(convert(m, lim)); },
        Samples::kAll);
  }

  /// At step k (the stepping thread): applies the queued commands in arrival order, logs and acknowledges each
  /// (CommandQueue::apply) at k's simulation time, then calls on_ack(id, result) (after the acknowledgement).
  template <class Apply, class Describe, class OnAck>
  void apply(std::int64_t k, spdlog::logger& log, Apply&& apply, Describe&& describe, OnAck&& on_ack) {
    queue_.apply(k, log, apply, describe, [&](std::uint64_t id, const core::CommandResult& r) {
      acks_->send(id, k, shell_.t_of(k), r, log);
      on_ack(id, r);
    });
  }
  template <class Apply, class Describe>
  void apply(std::int64_t k, spdlog::logger& log, Apply&& apply, Describe&& describe) {
    this->apply(k, log, apply, describe, [](std::uint64_t, const core::CommandResult&) {});
  }

 private:
  /// The command of m, or its refusal: a message from_msg refuses (with its reason), or one check() refuses.
  static PendingCommand<Cmd> convert(const typename PubSubT::type& m, const SampleLimits& lim) {
    PendingCommand<Cmd> c{m.command_id(), std::nullopt, ""};
    if constexpr (requires { { from_msg(m) } -> std::same_as<Cmd>; }) {
      c.cmd = from_msg(m);
    } else if (Cmd cmd{}; from_msg(m, cmd, &c.reason)) {
      c.cmd = cmd;
    }
    if (c.cmd) {
      if (std::string why = check(*c.cmd, lim); !why.empty()) {
        c.reason = why;
        c.cmd.reset();
      }
    }
    return c;
  }

  SteppingShell& shell_;
  CommandQueue<Cmd> queue_;
  CommandAcks* acks_{nullptr};
};

/// The readers of a node written once over the dimension D: D's VehicleState of `vehicle` on its topic
/// (Wire<D>::vehicle_topic; a sample whose wire id disagrees with its stream is a wrong id, check_received), and D's
/// CableState, each sample checked against `lim` before `in` takes it; the first refusal of each stream is logged
/// through `refusal` (all are counted by the shell).
template <class D>
std::unique_ptr<Reader<typename Wire<D>::VehicleMsg>> vehicle_reader(Participant& p, core::VehicleId vehicle,
                                                                     const SampleLimits& lim, SteppingShell& shell,
                                                                     Input<typename D::VehicleSample>& in,
                                                                     FirstRefusal& refusal, spdlog::logger& log) {
  using Msg = typename Wire<D>::VehicleMsg;
  return std::make_unique<Reader<Msg>>(
      p, Wire<D>::vehicle_topic(vehicle), step_reader_qos(false),
      [vehicle, &lim, &shell, &in, &refusal, &log](const typename Msg::type& m) {
        const typename D::VehicleSample s = from_msg(m);
        std::string why;
        const Verdict v = check_received(m, s, vehicle, lim, &why);
        refusal.note(v, why, log);
        shell.accept(in, v, s, why);
      });
}
template <class D>
std::unique_ptr<Reader<typename Wire<D>::CableMsg>> cable_reader(Participant& p, const SampleLimits& lim,
                                                                 SteppingShell& shell,
                                                                 Input<typename D::CableSample>& in,
                                                                 FirstRefusal& refusal, spdlog::logger& log) {
  using Msg = typename Wire<D>::CableMsg;
  return std::make_unique<Reader<Msg>>(
      p, Wire<D>::kCableTopic, step_reader_qos(false), [&lim, &shell, &in, &refusal, &log](const typename Msg::type& m) {
        typename D::CableSample s;
        from_msg(m, s);
        std::string why;
        const Verdict v = check(s, lim, &why);
        refusal.note(v, why, log);
        shell.accept(in, v, std::move(s), why);
      });
}

}  // namespace tandem::dds
