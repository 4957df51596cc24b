// StationNode<D>'s recording loop, on the run thread: release what D's step assembly holds, write it with the
// plan changes that came with it (the planar rows, or the 3-D records) and hand it to the live view, report
// progress for the vehicles' flow control, raise and clear the stream alarms, and decide when the recording is over.
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>

#include "station_node.hpp"
#include "tandem/ground_station/station_folder.hpp"

namespace tandem::ground_station {

namespace td = tandem::dds;
using Clock = std::chrono::steady_clock;
/// Lockstep: how long the recorder waits for a step before it reports its progress again.
constexpr std::chrono::milliseconds kProgressRepeat{250};

namespace {
static_assert(int{kBaseState3} == int{kBaseState} && int{kToolState3} == int{kToolState} &&
              int{kCableState3} == int{kCableState} && int{kToolTelemetry3} == int{kTelemetry});
const td::Role kStreamRole[kStreams] = {td::Role::kBase, td::Role::kTool, td::Role::kCable, td::Role::kTool};
}  // namespace

template <class D>
void StationNode<D>::update_alarms_locked(std::int64_t now_step) {
  std::array<StreamLoss, kStreams> loss;
  for (int st = 0; st < kStreams; ++st) {
    const auto& peer = session_->peer(kStreamRole[st]);
    loss[st] = {peer.lost, peer.lost_detail};
  }
  // The streams of the alarms, in their order (a 3-D run's base telemetry, the fifth, raises none of its own).
  std::array<std::int64_t, kStreams> last{};
  std::copy_n(assembly_.last_steps().begin(), kStreams, last.begin());
  for (const AlarmChange& c : alarms_.update(now_step, last, loss)) {
    note_event_locked({c.step, scenario_.clock().t_of(c.step), c.raised ? "alarm" : "alarm_cleared", c.text, 0});
    if (c.raised) {
      log_.error("{}", c.text);
      std::printf("%s\n", c.text.c_str());
      std::fflush(stdout);
    } else {
      log_.info("{}", c.text);
    }
  }
}

template <class D>
std::string StationNode<D>::record(std::unique_lock<std::mutex>& lk, bool* operator_stop) {
  Assembler& assembly = assembly_;
  const std::int64_t n = scenario_.steps();
  const bool realtime = opts_.mode == td::Mode::kRealtime;
  auto last_progress = Clock::now();
  auto last_report = Clock::now();
  while (assembly.next() < n) {
    const std::int64_t newest = assembly.newest();
    RecordingObservation obs;
    obs.realtime = realtime;
    obs.peer_timeout_s = opts_.peer_timeout_s;
    obs.left_grace_s = opts_.lease_s;
    obs.self_name = td::participant_name(td::Role::kGroundStation);
    if (realtime) obs.peers = peers_locked();
    // The peers that may still send: once none is left (each lost or done), what is held is all there will be.
    const bool finished = realtime && peers_finished(obs.peers);
    auto ready = assembly.release(finished);
    if (realtime && newest >= 0) update_alarms_locked(newest);
    if (!ready.empty()) {
      const std::int64_t next = assembly.next();
      const double latest_t_s = assembly.latest_t_s();
      std::vector<io::live::Event> events;
      events.swap(events_);
      std::vector<PlanChange> changes;
      changes.swap(plan_changes_);
      lk.unlock();
      std::string error = write_batch(std::move(ready), std::move(changes));
      if (const std::string e = write_events(std::move(events)); error.empty()) error = e;
      if (next / td::kRecorderProgressEvery != reported_ / td::kRecorderProgressEvery) {
        // Progress for the vehicles' flow control.
        reported_ = next;
        session_->set_progress(reported_, latest_t_s);
        session_->publish(msg::RUN_START, "recording", true);
        last_report = Clock::now();
      }
      lk.lock();
      last_progress = Clock::now();
      if (!error.empty()) return error;
      continue;
    }
    if (!realtime && Clock::now() - last_report > kProgressRepeat) {
      // Waiting for a step: the progress once more. The run-control writer keeps one sample, and one progress
      // report that did not arrive (seen under two concurrent sanitized runs) held every vehicle at the
      // flow-control window until its peer timeout; a newer sample supersedes the missing one.
      lk.unlock();
      session_->publish(msg::RUN_START, "recording", true);
      lk.lock();
      last_report = Clock::now();
    }
    if (!realtime) obs.peers = peers_locked();  // real time: read above, the lock held since
    obs.stop_requested = stop_requested_;
    obs.interrupted = sync_.interrupted.load();
    obs.since_progress_s = std::chrono::duration<double>(Clock::now() - last_progress).count();
    if (const RecordingVerdict v = check_recording(assembly, n, obs); v.over) {
      *operator_stop = v.operator_stop;
      return v.error;
    }
    sync_.cv.wait_for(lk, std::chrono::milliseconds(realtime ? 10 : 50));
  }
  return "";
}

template <>
std::string StationNode<core::Planar>::write_batch(std::vector<io::PartialRecord>&& rows,
                                                   std::vector<PlanChange>&& changes) {
  return write_rows_planned(std::move(rows), std::move(changes), [&](std::vector<io::PartialRecord>&& b) {
    std::string error = write_rows(*recorder_, b);
    if (live_)  // never blocks: a full hand-off drops the step (counted)
      for (const io::PartialRecord& r : b) live_->offer(r);
    return error;
  });
}

template <>
std::string StationNode<core::Spatial>::write_batch(std::vector<io::PartialRecord3>&& rows,
                                                    std::vector<PlanChange>&& changes) {
  // Each complete step the record tandem-sim makes of the same samples; real time also the incomplete ones
  // (their missing parts' columns empty). The figure's cable at five instants, as tandem-sim draws it.
  const std::int64_t every = std::max<std::int64_t>(1, scenario_.steps() / 4);
  for (const io::PartialRecord3& r : rows)
    if (r.cable && (r.cable->step % every == 0 || r.cable->step + 1 == scenario_.steps()))
      cable_snapshots_.push_back(r.cable->nodes_m);
  const bool dynamic_base = scenario_.base.mode == core::BaseMode::kDynamic;
  return write_rows_planned(std::move(rows), std::move(changes), [&](std::vector<io::PartialRecord3>&& b) {
    if (!live_) return write_rows(*recorder_, std::move(b), dynamic_base);
    // Each record once written, as the planar rows: never blocks (a full hand-off drops the step, counted).
    return write_rows(*recorder_, std::move(b), dynamic_base, [this](const core::StepRecord3& r) { live_->offer(r); });
  });
}

template void StationNode<core::Planar>::update_alarms_locked(std::int64_t);
template void StationNode<core::Spatial>::update_alarms_locked(std::int64_t);
template std::string StationNode<core::Planar>::record(std::unique_lock<std::mutex>&, bool*);
template std::string StationNode<core::Spatial>::record(std::unique_lock<std::mutex>&, bool*);

}  // namespace tandem::ground_station
