#pragma once
/// @file stepping_node.hpp
/// What the three stepping participants (tandem-base-uav, tandem-tool-uav, tandem-cable-sim) share around
/// their physics: the participant and its run-control session, joining and ending a run, filing input samples
/// (lockstep rings, the real-time latest), the lockstep drive through the StepGate, the real-time pace and
/// stale-stream bookkeeping. (Their --help text and main: tandem/app.) Each node keeps its endpoints, its messages and its step.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <initializer_list>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <spdlog/logger.h>

#include "tandem/core/samples.hpp"
#include "tandem/core/scenario.hpp"
#include "tandem/dds/lockstep.hpp"
#include "tandem/dds/node.hpp"
#include "tandem/dds/validate.hpp"

namespace tandem::dds {

/// Real time: a control period as the steady clock counts it.
std::chrono::steady_clock::duration to_period(double period_s);

/// Real time: the pace of a run, tick k at t0 + k period.
class Pacer {
 public:
  Pacer(std::chrono::steady_clock::time_point t0, std::chrono::steady_clock::duration period);
  ~Pacer();
  Pacer(const Pacer&) = delete;
  Pacer& operator=(const Pacer&) = delete;
  /// Sleeps until tick k (call it without the node's mutex).
  void wait(std::int64_t k);
  /// After tick k's work: counts the tick and k + 1 steps done, and a deadline miss when tick k + 1's time has
  /// passed (with how late).
  void count(std::int64_t k, NodeStats& stats) const;
  std::chrono::steady_clock::time_point t0() const { return t0_; }

 private:
  struct Timer;
  std::chrono::steady_clock::time_point t0_;
  std::chrono::steady_clock::duration period_;
  std::unique_ptr<Timer> timer_;
};

/// Real time: whether an input stream has stopped — its newest sample more than stale_steps steps old —
/// logging the stop (warning) and the return (info) once each: "step K: no <what> since step N<stop_note>",
/// "step K: <what> back (step N)<back_note>".
class StaleWatch {
 public:
  StaleWatch(std::int64_t stale_steps, std::string what, std::string stop_note = "", std::string back_note = "")
      : stale_steps_(stale_steps), what_(std::move(what)), stop_note_(std::move(stop_note)),
        back_note_(std::move(back_note)) {}

  /// At step k, the stream's newest sample being of step sample_step: true while the stream is stopped.
  bool update(std::int64_t k, std::int64_t sample_step, spdlog::logger& log) {
    return update(k, sample_step, log, [] { return std::string(); });
  }
  /// The same, saying why the stream stopped: cause() (called on a stop only; "" = say nothing) goes in
  /// parentheses after "since step N".
  template <class Cause>
  bool update(std::int64_t k, std::int64_t sample_step, spdlog::logger& log, Cause&& cause) {
    const bool fresh = k - sample_step <= stale_steps_;
    if (fresh != stale_) return stale_;
    stale_ = !fresh;
    if (stale_) {
      const std::string c = cause();
      log.warn("step {}: no {} since step {}{}{}", k, what_, sample_step, c.empty() ? c : " (" + c + ")", stop_note_);
    } else {
      log.info("step {}: {} back (step {}){}", k, what_, sample_step, back_note_);
    }
    return stale_;
  }
  bool stale() const { return stale_; }

 private:
  std::int64_t stale_steps_;
  std::string what_, stop_note_, back_note_;
  bool stale_{false};
};

/// A command from the ground station as the command reader's callback queues it for the stepping thread.
template <class Cmd>
struct PendingCommand {
  std::uint64_t id;
  std::optional<Cmd> cmd;  ///< empty: refused on arrival (reason)
  std::string reason;
};

/// A vehicle's acknowledgements of the ground station's commands (CommandAck). Not thread-safe: the stepping
/// thread's (one at a time: the node's StepGate, or its real-time loop).
class CommandAcks {
 public:
  CommandAcks(Participant& p, Role responder);
  /// Acknowledges command `id` as applied (or refused, r.reason) at `step`, simulation time t_s.
  void send(std::uint64_t id, std::int64_t step, double t_s, const core::CommandResult& r, spdlog::logger& log);
  int matched() const { return writer_.matched(); }

 private:
  Writer<msg::CommandAckPubSubType> writer_;
  msg::CommandAck msg_;
};

/// The run-control shell of a stepping participant, from which its node derives: it creates the participant
/// and the session, joins and ends the run, files the samples its reader callbacks hand it, and drives the
/// lockstep steps through its StepGate (the node's step_locked). The node creates its own endpoints in its
/// constructor and destroys its readers first in its destructor (their callbacks use the node).
class SteppingNode {
 public:
  SteppingNode(const SteppingNode&) = delete;
  SteppingNode& operator=(const SteppingNode&) = delete;
  virtual ~SteppingNode();

 protected:
  /// Creates the participant and the run-control session. role: kBase, kTool or kCable; controller: in the
  /// RunControl identity (the tool's, else ""). Throws std::runtime_error.
  SteppingNode(Role role, const NodeConfig& opts, const core::Scenario& scenario, NodeSync& sync, spdlog::logger& log,
               const std::string& controller = "");

  // ---- the node's part (lock held unless said otherwise) ----
  /// All the node's endpoints are matched (join_run waits for it).
  virtual bool endpoints_matched() const = 0;
  /// Lockstep: step k_'s inputs are in.
  virtual bool ready_locked() const = 0;
  /// Lockstep: the inputs step k_ lacks as a timeout names them ("CableState from tandem-cable-sim").
  virtual std::string missing_inputs_locked() const = 0;
  /// Lockstep: runs step k_ (on whichever thread holds gate_; may unlock and relock lk): advances k_, sets
  /// error_ when the step fails, closes gate_ after the last step or a failure.
  virtual void step_locked(std::unique_lock<std::mutex>& lk) = 0;
  /// Lockstep: re-publishes the latest outputs (called without the lock).
  virtual void resend_latest() = 0;

  // ---- lockstep ----
  /// Drives the run's steps on this thread (drive_lockstep) until the last one, a failed step, a stop or the
  /// peer timeout; returns why the run failed ("" = done).
  std::string drive_locked(std::unique_lock<std::mutex>& lk);
  /// Copies of the outputs of steps k_ + d (d in offsets) that `out` still holds, counted as resends. Takes the
  /// lock itself.
  template <class T, std::size_t N>
  std::vector<T> resends(const StepRing<T, N>& out, std::initializer_list<std::int64_t> offsets) {
    std::vector<T> again;
    std::lock_guard<std::mutex> lk(sync_.mu);
    for (const std::int64_t d : offsets)
      if (const T* p = out.find(k_ + d)) again.push_back(*p);
    stats_.resends += again.size();
    return again;
  }

  // ---- both modes ----
  /// A reader callback's sample s with its validation verdict v (takes the lock): a bad one is counted and
  /// dropped; in real time the newest is kept in `latest` and, wake_on_new, wakes the node's thread; in lockstep
  /// s is filed in `ring`, and a new one steps what it made ready, on this thread (no hand-off).
  template <class T, std::size_t N>
  void accept(Verdict v, T s, std::optional<T>& latest, StepRing<T, N>& ring, bool wake_on_new = true) {
    bool wake = false;
    {
      std::unique_lock<std::mutex> lk(sync_.mu);
      if (v != Verdict::kOk) {
        drops_.count(v);
      } else if (opts_.mode == Mode::kRealtime) {
        if (!latest || s.step > latest->step) {
          latest = std::move(s);
          wake = wake_on_new;
        } else if (s.step == latest->step) {
          ++drops_.duplicate;
        } else {
          ++drops_.out_of_order;
        }
      } else {
        switch (ring.put(s)) {
          case PutResult::kNew: step_ready_locked(lk); break;
          case PutResult::kDuplicate: ++drops_.duplicate; break;
          case PutResult::kStale: ++drops_.duplicate; break;  // a resend of a step already used
          case PutResult::kAhead: ++drops_.ahead; break;
        }
      }
    }
    if (wake) sync_.cv.notify_one();
  }
  /// Why the run must end now ("" = go on): an interruption, the ground station's stop, and (lockstep) a lost peer.
  std::string check_abort_locked(bool lost_peers_end_the_run) const;
  /// Joins the run (join_run) and logs its start; on failure logs why and reports RUN_ABORT (the node then
  /// returns 1).
  JoinResult join_locked(std::unique_lock<std::mutex>& lk);
  /// End of the run: wall time since t0 and the drop counters into stats_; the operator's stop is not a failure;
  /// logs "done: ..." (a lockstep one ending with done_note) or "run failed: ..."; finish_run, a lockstep run
  /// resending its latest outputs meanwhile. Returns the exit status (0 ok, 1 failed).
  int end_run_locked(std::unique_lock<std::mutex>& lk, std::chrono::steady_clock::time_point t0, std::string error,
                     const std::string& done_note = "");

  /// Vehicles: applies the queued commands at `step` and acknowledges each on `acks` (lock held on entry and
  /// return; released while they are applied and acknowledged). apply(cmd) returns its core::CommandResult;
  /// describe(cmd) says what an accepted one does, for the log.
  template <class Cmd, class Apply, class Describe>
  void apply_queued_locked(std::unique_lock<std::mutex>& lk, std::deque<PendingCommand<Cmd>>& queue, std::int64_t step,
                           CommandAcks& acks, Apply&& apply, Describe&& describe) {
    if (queue.empty()) return;
    std::deque<PendingCommand<Cmd>> todo;
    todo.swap(queue);
    lk.unlock();
    for (auto& p : todo) {
      core::CommandResult r{false, p.reason};
      if (p.cmd) r = apply(*p.cmd);
      if (r.accepted) log_.info("command {} accepted at step {}: {}", p.id, step, describe(*p.cmd));
      else log_.warn("command {} refused at step {}: {}", p.id, step, r.reason);
      acks.send(p.id, step, static_cast<double>(step) * scenario_.control_period_s, r, log_);
    }
    lk.lock();
  }

  // ---- real time ----
  /// Each tick: why the run must end now ("" = go on). Tick 0 first waits, up to the peer timeout, until
  /// have_inputs() (the first samples need our first output).
  template <class HaveInputs>
  std::string tick_abort_locked(std::unique_lock<std::mutex>& lk, std::int64_t k, HaveInputs&& have_inputs) {
    if (k == 0) {
      sync_.cv.wait_for(lk, std::chrono::duration<double>(opts_.peer_timeout_s),
                        [&] { return have_inputs() || !check_abort_locked(false).empty(); });
    }
    return check_abort_locked(false);
  }
  /// "no <what> within <peer timeout> s of the start".
  std::string no_first_input_error(const std::string& what) const;
  /// Steps after which an input stream counts as stopped (--stale-after-s; at least one).
  std::int64_t stale_steps() const;
  /// Counts the ages at step k of the input samples of sample_steps that the step used.
  void count_sample_ages(std::int64_t k, std::initializer_list<std::int64_t> sample_steps);

  NodeConfig opts_;
  core::Scenario scenario_;
  NodeSync& sync_;
  spdlog::logger& log_;
  SampleLimits limits_;
  std::unique_ptr<Participant> participant_;
  std::unique_ptr<Session> session_;

  // Guarded by sync_.mu:
  std::int64_t k_{0};   // step being waited for
  StepGate gate_;       // lockstep: open while the run steps
  std::string error_;   // lockstep: why a step ended the run
  DropCounts drops_;
  NodeStats stats_;

 private:
  /// gate_ may run step k_: its inputs are in and, for a vehicle, the recorder's flow-control window is open
  /// (advancing to k_ + 1 needs the recording within kRecorderWindowSteps).
  bool may_step_locked() const;
  /// Steps while may_step_locked(), through gate_: the calling thread (a reader callback) steps, no hand-off.
  void step_ready_locked(std::unique_lock<std::mutex>& lk) {
    gate_.run_ready(lk, sync_.cv, [this] { return may_step_locked(); },
                    [this](std::unique_lock<std::mutex>& l) { step_locked(l); });
  }

  std::string hash_;         // the scenario's, in RunControl
  std::vector<Role> peers_;  // whose loss ends a lockstep run, in the order the error names them
  bool flow_controlled_;     // the vehicles; the cable follows them
};

}  // namespace tandem::dds
