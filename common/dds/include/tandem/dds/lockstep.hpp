#pragma once
/// @file lockstep.hpp
/// The lockstep step barrier, transport-agnostic: step-keyed sample rings and the wait loop.
///
/// Protocol (docs/ARCHITECTURE.md, "Time model"): base and tool publish VehicleState k; the cable sim
/// answers CableState k once it holds both; each vehicle advances once it holds CableState k and the other
/// vehicle's state k, then publishes k+1. The peers read BEST_EFFORT, so a sample may be lost; recovery is
/// keyed by step number and idempotent: a participant that waits longer than the resend interval
/// re-publishes its latest two outputs (bit for bit, from a ring), and keeps doing so after its last step
/// until the run is stopped. That suffices: no participant is more than one step ahead of a consumer of its
/// output, so whatever a stuck participant misses is its producer's latest or previous output. (Answering
/// stale samples with re-publications instead recovers one hop faster but sets off echo cascades that
/// follow the run.) Receivers drop what they already hold. No progress for the peer timeout ends the wait
/// with kTimedOut.
#include <algorithm>
#include <array>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>

namespace tandem::dds {

enum class PutResult { kNew, kDuplicate, kStale, kAhead };

/// The samples of one stream for steps [floor, floor + N). Not thread-safe (guard with the node's mutex).
template <class T, std::size_t N = 16>
class StepRing {
 public:
  /// Stores s (s.step) unless it is older than the floor, beyond the window, or already held.
  PutResult put(const T& s) {
    if (s.step < floor_) return PutResult::kStale;
    if (s.step >= floor_ + static_cast<std::int64_t>(N)) return PutResult::kAhead;
    auto& slot = slots_[index(s.step)];
    if (slot && slot->step == s.step) return PutResult::kDuplicate;
    slot = s;
    return PutResult::kNew;
  }
  /// Keeps an output whatever the floor (for re-publishing); the floor follows the newest step - N + 1.
  void keep(const T& s) {
    if (s.step >= floor_ + static_cast<std::int64_t>(N)) floor_ = s.step - static_cast<std::int64_t>(N) + 1;
    slots_[index(s.step)] = s;
  }
  const T* find(std::int64_t step) const {
    if (step < floor_) return nullptr;
    const auto& slot = slots_[index(step)];
    return slot && slot->step == step ? &*slot : nullptr;
  }
  bool has(std::int64_t step) const { return find(step) != nullptr; }
  /// Forgets everything before `step`.
  void set_floor(std::int64_t step) { floor_ = step; }
  std::int64_t floor() const { return floor_; }

 private:
  static std::size_t index(std::int64_t step) { return static_cast<std::size_t>(step) % N; }
  std::int64_t floor_{0};
  std::array<std::optional<T>, N> slots_{};
};

/// Resends back off: each one waits twice as long as the one before, up to a ceiling. A resend is a new sample in
/// the writer's KEEP_LAST history (kStepHistorySamples per writer), which the recorder's RELIABLE reader repairs
/// from: an unbounded resend rate during a long wait (a lagging recorder, a dead peer) would evict the very samples
/// the recorder still has to repair, and that step would be lost for good. The ceiling is kMaxResendInterval, or a
/// hundredth of the wait's limit (the peer timeout) when that is longer, so that a whole wait adds at most about
/// 120 resends (the cable resends two samples each time), whatever --peer-timeout-s says.
inline constexpr std::chrono::duration<double> kMaxResendInterval{0.02};
inline constexpr double kResendsPerWait = 100.0;

/// The back-off's ceiling of a wait that gives up after `limit`.
inline std::chrono::duration<double> resend_ceiling(std::chrono::duration<double> limit) {
  return std::max(kMaxResendInterval, limit / kResendsPerWait);
}

struct BarrierTiming {
  std::chrono::duration<double> resend_interval{0.002};  ///< first resend after this wait (a lost sample costs about this long)
  std::chrono::duration<double> peer_timeout{2.0};      ///< give up after this long without progress
};

/// The interval after `current`: doubled, at most `ceiling` (never shorter than `current`).
template <class D>
D next_resend_interval(D current, std::chrono::duration<double> ceiling) {
  const auto cap = std::chrono::duration_cast<D>(ceiling);
  return current >= cap ? current : std::min(cap, current * 2);
}

enum class WaitStatus { kReady, kStopped, kTimedOut };

/// Waits, with `lk` (the node's mutex) held on entry and on return, until ready(). While waiting, resend()
/// runs (unlocked) after the resend interval, then with back-off (next_resend_interval); stop() ends the wait; the peer timeout too. Writes happen
/// unlocked because Fast DDS delivers to this participant's own readers synchronously, and their callbacks
/// take the same mutex.
template <class Ready, class Stop, class Resend>
WaitStatus wait_step(std::unique_lock<std::mutex>& lk, std::condition_variable& cv, const BarrierTiming& t,
                     Ready&& ready, Stop&& stop, Resend&& resend) {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  const auto give_up = start + std::chrono::duration_cast<clock::duration>(t.peer_timeout);
  const auto ceiling = resend_ceiling(t.peer_timeout);
  auto every = std::chrono::duration_cast<clock::duration>(t.resend_interval);
  auto next_resend = start + every;
  for (;;) {
    if (ready()) return WaitStatus::kReady;
    if (stop()) return WaitStatus::kStopped;
    const auto now = clock::now();
    if (now >= give_up) return WaitStatus::kTimedOut;
    if (now >= next_resend) {
      lk.unlock();
      resend();
      lk.lock();
      every = next_resend_interval(every, ceiling);
      next_resend = clock::now() + every;
      continue;
    }
    cv.wait_until(lk, std::min(next_resend, give_up));
  }
}

/// Lockstep stepping on whichever thread finds the next step ready first: the reader callback that delivered
/// its last input (no hand-off to the node's own thread, so one wake-up fewer per hop), or the node's own
/// thread (the start, and flow control that opens later). One step at a time, in step order, whatever the
/// thread: the results do not depend on it. Guarded by the node's mutex.
class StepGate {
 public:
  /// With lk held: runs step(lk) while the gate is open and ready() holds, unless another thread is already
  /// stepping (it will see what arrived meanwhile). step may unlock and relock lk. Returns when nothing is
  /// ready; notifies cv when it leaves a closed gate (the node's thread may be waiting for that).
  template <class Ready, class Step>
  void run_ready(std::unique_lock<std::mutex>& lk, std::condition_variable& cv, Ready&& ready, Step&& step) {
    if (busy_ || !open_) return;
    busy_ = true;
    while (open_ && ready()) step(lk);
    busy_ = false;
    if (!open_) cv.notify_all();
  }
  void open() { open_ = true; }
  /// No more steps: the run is over (done, failed or stopped).
  void close() { open_ = false; }
  bool is_open() const { return open_; }
  bool busy() const { return busy_; }

 private:
  bool open_{false}, busy_{false};
};

/// The node's own thread during a lockstep run: steps what is ready through the gate, then waits for the
/// callbacks' progress. After the resend interval without progress it re-publishes (resend, unlocked, with
/// back-off); after the peer timeout without progress it gives up (kTimedOut); stop() ends it (kStopped).
/// Returns kReady once finished() (the last step done, or a step's error). On return the gate is closed and
/// no other thread is stepping.
template <class Progress, class Finished, class Ready, class Step, class Stop, class Resend>
WaitStatus drive_lockstep(std::unique_lock<std::mutex>& lk, std::condition_variable& cv, const BarrierTiming& t,
                          StepGate& gate, Progress&& progress, Finished&& finished, Ready&& ready, Step&& step,
                          Stop&& stop, Resend&& resend) {
  gate.open();
  WaitStatus st = WaitStatus::kReady;
  for (;;) {
    gate.run_ready(lk, cv, ready, step);
    if (finished()) break;
    const auto seen = progress();
    st = wait_step(
        lk, cv, t, [&] { return finished() || progress() != seen || (!gate.busy() && ready()); }, stop, resend);
    if (st != WaitStatus::kReady) break;
  }
  gate.close();
  while (gate.busy()) cv.wait(lk);  // a callback finishing its step; it notifies on leaving the closed gate
  return st;
}

}  // namespace tandem::dds
