#pragma once
/// @file stepping_shell.hpp
/// The stepping shell of the three stepping participants (tandem-base-uav, tandem-tool-uav, tandem-cable-sim),
/// transport-agnostic. A process composes one SteppingShell and supplies its ports (the shell's Input and
/// Output rings, filled by its reader callbacks and its writers) and one step function (StepProcess). The shell
/// owns everything around the step, the same for every process and in both modes:
///  - the input rings (lockstep) and latest samples (real time), and the drop counters of what they refuse;
///  - the step gate and the lockstep drive (tandem/dds/lockstep.hpp), the flow control against the recorder;
///  - the real-time loop: the pace, stale streams (StaleWatch), the catenary-estimate policy, sample ages;
///  - the checks of every input a step uses (validators at arrival; a CableState whose status is not kOk ends the
///    run) and the statistics reported at the end;
///  - joining and ending the run, through a RunLink (over DDS: tandem/dds/dds_link.hpp; in memory in the tests).
/// Thread model: reader callbacks (any thread) call accept(); in lockstep the callback that completes a step runs
/// it, one step at a time in step order through the gate; run() drives the rest on the process's thread.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <initializer_list>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <spdlog/logger.h>

#include "tandem/core/samples.hpp"
#include "tandem/core/samples3d.hpp"
#include "tandem/core/sim_clock.hpp"
#include "tandem/dds/lockstep.hpp"
#include "tandem/dds/run_types.hpp"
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
/// logging the stop (warning) and the return (info) once each: "step K: no <what> since step N (<cause>)<stop_note>",
/// "step K: <what> back (step N)<back_note>".
class StaleWatch {
 public:
  StaleWatch(std::int64_t stale_steps, std::string what, std::string stop_note = "", std::string back_note = "")
      : stale_steps_(stale_steps), what_(std::move(what)), stop_note_(std::move(stop_note)),
        back_note_(std::move(back_note)) {}
  /// At step k, the stream's newest sample being of step sample_step: true while the stream is stopped.
  /// cause() (called on a stop only; "" = say nothing) goes in parentheses after "since step N".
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
  bool update(std::int64_t k, std::int64_t sample_step, spdlog::logger& log) {
    return update(k, sample_step, log, [] { return std::string(); });
  }
  bool stale() const { return stale_; }

 private:
  std::int64_t stale_steps_;
  std::string what_, stop_note_, back_note_;
  bool stale_{false};
};

/// What a real-time step uses when an input stream has stopped.
enum class OnStale {
  kKeepLast,  ///< its last sample (the vehicles' states: a vehicle keeps flying, its end stays where it was seen)
  kEstimate,  ///< the process's own estimate (CableState: the quasi-static catenary); the sample's age is not counted
};

/// An input stream's description.
struct InputSpec {
  std::string name;                ///< "CableState from tandem-cable-sim": in timeouts and stale-stream logs
  Role from{Role::kCable};         ///< its producer, named when the stream stops because the producer was lost
  OnStale on_stale{OnStale::kKeepLast};
  std::string stop_note{}, back_note{};  ///< real time: appended to the stop / return log lines
  bool wakes{true};                ///< real time: a new sample wakes the shell's thread (at the start)
};

/// What a step may not use of a sample that passed the validators: "" = usable (Input<T> needs one for its T).
/// A CableState reports a failed
/// cable ("cable: taut"); the run ends at the step that used it, in both modes.
inline std::string use_error(const core::VehicleSample&) { return ""; }
inline std::string use_error(const core::CableSample& s) {
  return s.status == core::CableStatus::kOk ? std::string() : std::string("cable: ") + core::to_string(s.status);
}
/// The same for the 3-D samples.
inline std::string use_error(const core::VehicleSample3&) { return ""; }
inline std::string use_error(const core::CableSample3& s) {
  return s.status == core::CableStatus::kOk ? std::string() : std::string("cable: ") + core::to_string(s.status);
}

/// Real time: a live stream's sample of an earlier step s, used by step k > s, carried over dt_s = (k - s) T: a
/// vehicle's position goes on at its velocity (a first-order hold; its step, velocity and attitude stay the
/// sample's), so that a writer late by a few periods does not leave its end of a stiff cable standing still and
/// then jumping. A cable's sample is used as it came (its forces are not extrapolated). A stopped stream (past
/// the stale margin) is not carried on: its end stays where it was last seen.
inline void carry_over(core::VehicleSample& s, double dt_s) { s.p_m += s.v_mps * dt_s; }
inline void carry_over(core::VehicleSample3& s, double dt_s) { s.p_m += s.v_mps * dt_s; }
inline void carry_over(core::CableSample&, double) {}
inline void carry_over(core::CableSample3&, double) {}

/// Real time: the sample step k uses of `recent` (a stream's latest samples, in increasing step order, not
/// empty): the newest of a step <= k (a reader catching up after a stall steps with its peers' samples of its
/// own steps, not with later ones), else the oldest; one of an earlier step is carried over to step k
/// (carry_over, period_s a step) when the stream is `live` (not stopped).
template <class T>
T realtime_sample(const std::deque<T>& recent, std::int64_t k, bool live, double period_s) {
  auto it = recent.rbegin();
  while (it != recent.rend() && it->step > k) ++it;
  T s = it != recent.rend() ? *it : recent.front();
  if (live && s.step < k) carry_over(s, static_cast<double>(k - s.step) * period_s);
  return s;
}

class SteppingShell;

/// The shell's view of an input, whatever its sample type (guarded by the shell's mutex).
class InputPort {
 public:
  explicit InputPort(InputSpec spec) : spec_(std::move(spec)) {}
  virtual ~InputPort() = default;
  InputPort(const InputPort&) = delete;
  InputPort& operator=(const InputPort&) = delete;
  const InputSpec& spec() const { return spec_; }
  /// Real time: the stream has stopped and the step uses the process's estimate instead (on_stale kEstimate).
  bool on_estimate() const { return on_estimate_; }

 protected:
  friend class SteppingShell;
  virtual bool has(std::int64_t k) const = 0;
  virtual void set_floor(std::int64_t k) = 0;
  virtual bool has_latest() const = 0;
  virtual std::int64_t latest_step() const = 0;
  /// The sample step k uses into the step's copy: lockstep the ring's of step k; real time realtime_sample()'s.
  virtual void take(std::int64_t k, bool lockstep, bool live, double period_s) = 0;
  /// use_error() of the step's copy.
  virtual std::string taken_error() const = 0;

  InputSpec spec_;
  bool on_estimate_{false};
};

/// An input stream of samples of type T (a `step` field): a ring of N steps in lockstep; in real time its last
/// kRecent samples.
template <class T, std::size_t N = 16>
class Input final : public InputPort {
 public:
  using InputPort::InputPort;
  /// The sample the running step uses (read it in StepProcess::step, on the stepping thread). Real time,
  /// on_estimate(): the last sample received (the process substitutes its estimate for what it must not trust).
  const T& sample() const { return taken_; }

 private:
  friend class SteppingShell;
  bool has(std::int64_t k) const override { return ring_.has(k); }
  void set_floor(std::int64_t k) override { ring_.set_floor(k); }
  bool has_latest() const override { return !recent_.empty(); }
  std::int64_t latest_step() const override { return recent_.empty() ? -1 : recent_.back().step; }
  void take(std::int64_t k, bool lockstep, bool live, double period_s) override {
    if (lockstep) {
      taken_ = *ring_.find(k);
      return;
    }
    taken_ = realtime_sample(recent_, k, live, period_s);
  }
  std::string taken_error() const override { return use_error(taken_); }

  /// Real time: the samples a reader that fell behind may still step with (a quarter of a second at 1 kHz).
  static constexpr std::size_t kRecent = 256;

  StepRing<T, N> ring_;
  std::deque<T> recent_;  // real time: the latest samples, in increasing step order (the latest last), at most kRecent
  T taken_{};
};

/// An output stream's recent samples, kept for lockstep re-publication. Thread-safe (the shell's mutex).
template <class T, std::size_t N = 16>
class Output {
 public:
  explicit Output(std::mutex& mu) : mu_(mu) {}
  /// Keeps s (before it is written, so that a resend finds it).
  void keep(const T& s) {
    std::lock_guard<std::mutex> lk(mu_);
    ring_.keep(s);
  }

 private:
  friend class SteppingShell;
  std::mutex& mu_;
  StepRing<T, N> ring_;
};

/// A command from the ground station as a reader callback queues it for the stepping thread.
template <class Cmd>
struct PendingCommand {
  std::uint64_t id;
  std::optional<Cmd> cmd;  ///< empty: refused on arrival (reason)
  std::string reason;
};

/// The commands a vehicle has received and not yet applied. Thread-safe (the shell's mutex).
template <class Cmd>
class CommandQueue {
 public:
  explicit CommandQueue(std::mutex& mu) : mu_(mu) {}
  void push(PendingCommand<Cmd> p) {
    std::lock_guard<std::mutex> lk(mu_);
    queue_.push_back(std::move(p));
  }
  /// At `step` (unlocked, on the stepping thread): applies each queued command in arrival order — a command takes
  /// effect at the next step the process runs — logs it and acknowledges it: apply(cmd) -> core::CommandResult,
  /// describe(cmd) says what an accepted one does, ack(id, result) sends the acknowledgement.
  template <class Apply, class Describe, class Ack>
  void apply(std::int64_t step, spdlog::logger& log, Apply&& apply, Describe&& describe, Ack&& ack) {
    std::deque<PendingCommand<Cmd>> todo;
    {
      std::lock_guard<std::mutex> lk(mu_);
      if (queue_.empty()) return;
      todo.swap(queue_);
    }
    for (auto& p : todo) {
      core::CommandResult r{false, p.reason};
      if (p.cmd) r = apply(*p.cmd);
      if (r.accepted) log.info("command {} accepted at step {}: {}", p.id, step, describe(*p.cmd));
      else log.warn("command {} refused at step {}: {}", p.id, step, r.reason);
      ack(p.id, r);
    }
  }

 private:
  std::mutex& mu_;
  std::deque<PendingCommand<Cmd>> queue_;
};

/// The ground station's stop as the run-control layer saw it.
struct RunStop {
  bool ok{false};        ///< the operator's stop (not a failure)
  std::string message;
};

/// What the shell needs of the run-control layer. Every call with the shell's mutex held (lk).
class RunLink {
 public:
  virtual ~RunLink() = default;
  /// Announces the participant, reports it ready once unmatched() is "" (every endpoint matched), waits for the
  /// ground station's start (see join_run in tandem/dds/node.hpp).
  virtual JoinResult join(std::unique_lock<std::mutex>& lk, const std::function<std::string()>& unmatched) = 0;
  /// The ground station's stop once seen.
  virtual std::optional<RunStop> stop() const = 0;
  /// "tandem-base-uav: lease expired" for the first of roles that was lost, else "".
  virtual std::string lost_peer(const std::vector<Role>& roles) const = 0;
  /// Steps the ground station reports as recorded (the vehicles' flow control).
  virtual std::int64_t recorded_steps() const = 0;
  /// Reports the end of the run and lingers (calling resend, unlocked, if any) until the ground station's stop
  /// (see finish_run in tandem/dds/node.hpp).
  virtual void finish(std::unique_lock<std::mutex>& lk, bool ok, const std::string& message, const NodeStats& stats,
                      double linger_s, const std::function<void()>& resend) = 0;
};

/// A process's part: its endpoints and its step. Every call but unmatched_endpoints() without the shell's mutex, on
/// one thread at a time (lockstep: whichever holds the gate; real time: the shell's loop).
class StepProcess {
 public:
  virtual ~StepProcess() = default;
  /// With the shell's mutex held: "" once all of the process's endpoints are matched (the shell joins then), else
  /// the endpoints that are not, each with its count ("tandem/cable_state: 0 of 1 writers").
  virtual std::string unmatched_endpoints() const = 0;
  /// Publishes what opens step k: a vehicle's state k (lockstep: at the start for k = 0, then right after step
  /// k - 1 while the run goes on; real time: at tick k). The cable publishes nothing here.
  virtual void open_step(std::int64_t k) { (void)k; }
  /// Runs step k on its inputs' sample()s; returns "" or why the run must end.
  virtual std::string step(std::int64_t k) = 0;
  /// What step k publishes after the exchange's critical path (the tool's telemetry, the cable's CableState).
  virtual void close_step(std::int64_t k) { (void)k; }
  /// Lockstep: re-publishes the latest outputs (SteppingShell::resends).
  virtual void resend_latest() = 0;
  /// At the end of a run, before it is reported: what the process has to say of it (a log line).
  virtual void log_end(spdlog::logger& log, const NodeStats& stats) {
    (void)log;
    (void)stats;
  }
};

/// What the shell needs of the run and of its participant.
struct ShellConfig {
  Role role{Role::kCable};
  Mode mode{Mode::kLockstep};
  std::int64_t steps{0};        ///< steps of the run
  double period_s{0.001};       ///< control period T
  double peer_timeout_s{2.0};
  double join_timeout_s{30.0};  ///< also how long a finished participant lingers for the ground station's stop
  double resend_interval_s{0.002};
  double stale_after_s{0.05};
  /// Real time: this participant's ticks lag the vehicles' by this fraction of a period (the cable: ½, so that the
  /// vehicles' state k has normally arrived when it steps k).
  double tick_phase{0.0};
  /// Lockstep: advancing to step k + 1 needs the recorder within kRecorderWindowSteps (the vehicles; the cable
  /// follows them).
  bool flow_controlled{false};
  std::int64_t recorder_window_steps{128};  ///< kRecorderWindowSteps (tandem/dds/qos.hpp)
};

/// ShellConfig of a participant of `role` from its NodeConfig and its run's steps and period.
ShellConfig shell_config(Role role, const NodeConfig& opts, std::int64_t steps, double period_s);

class SteppingShell {
 public:
  SteppingShell(const ShellConfig& cfg, NodeSync& sync, spdlog::logger& log);
  SteppingShell(const SteppingShell&) = delete;
  SteppingShell& operator=(const SteppingShell&) = delete;

  /// Declares an input (before run(); in the order timeouts name missing ones). The shell owns it.
  template <class T, std::size_t N = 16>
  Input<T, N>& add_input(InputSpec spec) {
    auto in = std::make_unique<Input<T, N>>(std::move(spec));
    Input<T, N>& ref = *in;
    inputs_.push_back(std::move(in));
    return ref;
  }

  /// A reader callback's sample s with its validation verdict v (and why, the validator's reason): a bad one is
  /// counted and dropped; real time, the newest is kept; lockstep, s is filed in its ring, and a new one steps what it
  /// made ready, on this thread. Lockstep, a refused sample of a step not yet run (not finite, out of range, or a bad
  /// time stamp: not one of another vehicle's) ends the run when the shell reaches that step: the peer sends step k
  /// once and resends it bit for bit, so no other sample of it will come. The run fails with "refused <input> at
  /// step k: <why>", as the in-process run stops at the same step (core::check_state), not with a time-out.
  template <class T, std::size_t N>
  void accept(Input<T, N>& in, Verdict v, T s, const std::string& why = "") {
    bool wake = false;
    {
      std::unique_lock<std::mutex> lk(sync_.mu);
      if (v != Verdict::kOk) {
        drops_.count(v);
        if (cfg_.mode == Mode::kLockstep && v != Verdict::kBadId && s.step >= k_ &&
            (!refusal_step_ || s.step < *refusal_step_)) {
          refusal_step_ = s.step;
          refusal_ = "refused " + in.spec().name + " at step " + std::to_string(s.step) + ": " +
                     (why.empty() ? std::string(to_string(v)) : why);
          wake = true;
        }
      } else if (cfg_.mode == Mode::kRealtime) {
        if (in.recent_.empty() || s.step > in.recent_.back().step) {
          if (in.recent_.size() == in.kRecent) in.recent_.pop_front();
          in.recent_.push_back(std::move(s));
          wake = in.spec().wakes;
        } else if (s.step == in.recent_.back().step) {
          ++drops_.duplicate;
        } else {
          ++drops_.out_of_order;
        }
      } else {
        switch (in.ring_.put(s)) {
          case PutResult::kNew: step_ready_locked(lk); break;
          case PutResult::kDuplicate: ++drops_.duplicate; break;
          case PutResult::kStale: ++drops_.stale; break;  // a resend of a step already used
          case PutResult::kAhead: ++drops_.ahead; break;
        }
      }
    }
    if (wake) sync_.cv.notify_one();
  }

  /// Copies of the outputs of steps k + d (d in offsets, k the step being waited for) that `out` still holds,
  /// counted as resends (for StepProcess::resend_latest).
  template <class T, std::size_t N>
  std::vector<T> resends(const Output<T, N>& out, std::initializer_list<std::int64_t> offsets) {
    std::vector<T> again;
    std::lock_guard<std::mutex> lk(sync_.mu);
    for (const std::int64_t d : offsets)
      if (const T* p = out.ring_.find(k_ + d)) again.push_back(*p);
    stats_.resends += again.size();
    return again;
  }

  /// Joins the run through `link`, runs it in the configured mode with `process`, reports its end; returns the
  /// exit status (0 done or stopped by the operator, 1 failed, 2 refused: the run is another's).
  int run(RunLink& link, StepProcess& process);

  /// Simulation time of step k [s] (core::SimClock, as every component computes it).
  double t_of(std::int64_t k) const { return core::SimClock{cfg_.period_s}.t_of(k); }
  const ShellConfig& config() const { return cfg_; }
  std::mutex& mutex() { return sync_.mu; }
  /// After run(): what the run measured.
  const NodeStats& stats() const { return stats_; }
  const DropCounts& drops() const { return drops_; }

 private:
  std::string run_lockstep(std::unique_lock<std::mutex>& lk);
  std::string run_realtime(std::unique_lock<std::mutex>& lk, std::chrono::steady_clock::time_point t0);
  int end_run(std::unique_lock<std::mutex>& lk, std::chrono::steady_clock::time_point t0, std::string error);
  /// Why the run must end now ("" = go on): an interruption, the ground station's stop, and (lockstep) a lost peer.
  std::string abort_reason_locked(bool lost_peers_end_the_run) const;
  bool ready_locked() const;
  bool may_step_locked() const;
  /// Lockstep: the step being waited for is one whose input was refused.
  bool refused_locked() const { return refusal_step_ && k_ >= *refusal_step_; }
  std::string missing_inputs_locked() const;
  void step_ready_locked(std::unique_lock<std::mutex>& lk) {
    gate_.run_ready(lk, sync_.cv, [this] { return may_step_locked(); },
                    [this](std::unique_lock<std::mutex>& l) { step_locked(l); });
  }
  /// Lockstep step k_ (the gate's): takes its inputs, runs the process's step unlocked, advances k_, closes the gate
  /// after the last step or a failure, publishes.
  void step_locked(std::unique_lock<std::mutex>& lk);
  /// The process's step k on the taken inputs, unlocked, and the checks of what it used: "" or the error.
  std::string run_step(std::int64_t k);
  void count_age(std::int64_t k, std::int64_t sample_step);
  std::int64_t stale_steps() const;

  ShellConfig cfg_;
  NodeSync& sync_;
  spdlog::logger& log_;
  std::vector<std::unique_ptr<InputPort>> inputs_;
  RunLink* link_{nullptr};        // during run()
  StepProcess* process_{nullptr};  // during run()
  std::vector<Role> peers_;       // whose loss ends a lockstep run, in the order the error names them

  // Guarded by sync_.mu:
  std::int64_t k_{0};   // step being waited for
  StepGate gate_;       // lockstep: open while the run steps
  std::string error_;   // lockstep: why a step ended the run
  std::optional<std::int64_t> refusal_step_;  // lockstep: the earliest step whose input was refused
  std::string refusal_;                       // and why ("refused <input> at step k: <why>")
  DropCounts drops_;
  NodeStats stats_;
  std::chrono::steady_clock::time_point last_step_end_{};  // lockstep stall detector
  double longest_wait_s_{0.0};
  std::int64_t longest_wait_step_{0};
};

}  // namespace tandem::dds
