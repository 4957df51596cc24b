#pragma once
/// @file step_ports.hpp
/// What the three stepping nodes (tool, base and cable, each written once over the dimension D) share around their
/// step: the shell and the DDS link (StepNode), a step stream written and kept for lockstep resends (StepWriter),
/// and the readers that feed a SteppingShell input with the vehicles' and the cable's states of D, each sample
/// validated before the shell accepts it.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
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

/// A stepping node of one role: its log, the limits its readers check samples against, its stepping shell, its
/// DDS link, and what its endpoints need: the peers each must have matched before the node joins a run, and the
/// step streams it re-publishes while lockstep waits. The node derives from it and supplies its step
/// (StepProcess's open_step, step, close_step, log_end).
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
  /// Deletes the participant: the node's destructor, after its endpoints.
  void close_link() { link_.reset(); }

  /// The node joins a run only once writer `w` (a Writer, a StepWriter, CommandAcks) has `n` readers matched.
  /// w outlives the join.
  template <class W>
  void need_readers(const W& w, int n) {
    needs_.push_back({w.topic(), "readers", n, [&w] { return w.matched(); }});
  }
  /// Likewise for reader `r` and `n` writers.
  template <class R>
  void need_writers(const R& r, int n) {
    needs_.push_back({r.topic(), "writers", n, [&r] { return r.matched(); }});
  }
  /// Lockstep: while the shell waits, step stream `w` re-publishes its latest samples (StepWriter::resend).
  template <class W>
  void resend_while_waiting(W& w) {
    resends_.push_back([this, &w] { w.resend(log_); });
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
  std::string unmatched_endpoints() const final;
  void resend_latest() final {
    for (const auto& resend : resends_) resend();
  }

  Role role_;
  std::unique_ptr<DdsLink> link_;
  std::vector<Need> needs_;
  std::vector<std::function<void()>> resends_;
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
