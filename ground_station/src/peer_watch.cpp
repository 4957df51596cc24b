#include "tandem/ground_station/peer_watch.hpp"

#include <algorithm>
#include <vector>

namespace tandem::ground_station {

namespace {

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& x : v) out += (out.empty() ? "" : ", ") + x;
  return out;
}

WaitDecision give_up(std::string error, bool foreign = false) {
  WaitDecision d;
  d.action = WaitDecision::Action::kGiveUp;
  d.error = std::move(error);
  d.foreign = foreign;
  return d;
}

}  // namespace

WaitDecision PeerWait::look(const WaitObservation& obs) {
  if (obs.interrupted) return give_up("interrupted while waiting for the participants");
  // Another live ground station runs this domain's run: leave it alone.
  if (!obs.role_holder.empty()) return give_up(obs.role_holder + "; this ground station leaves it alone", true);
  std::optional<RunInProgress> running;  // a peer's RUN_RUNNING: a real-time run is in progress
  // Missing: not announced (the cause); not ready: announced, waiting for their own peers (a consequence).
  std::vector<std::string> missing, not_ready;
  for (const PeerView& p : obs.peers) {
    if (!p.announced()) {
      if (!p.other_run.empty()) missing.push_back(p.name + " (only one of another run seen: " + p.other_run + ")");
      else missing.push_back(p.name + (p.discovered ? " (discovered, no announcement)" : " (not seen)"));
      continue;
    }
    const PeerAnnouncement& a = *p.last;
    // The run hash covers every parameter of the run; the mode and the controller, which two launches most
    // often differ in, are named by themselves.
    if (a.mode != cfg_.mode) return give_up(p.name + " runs in " + a.mode + " mode, the ground station in " + cfg_.mode);
    if (!a.controller.empty() && !cfg_.controller.empty() && a.controller != cfg_.controller) {
      return give_up(p.name + " runs controller " + a.controller + ", the ground station " + cfg_.controller +
                     ": every participant must be given the same --controller");
    }
    if (a.scenario_hash != cfg_.scenario_hash) {
      return give_up(p.name + " runs other run parameters (run hash " + a.scenario_hash + ", the ground station's " +
                     cfg_.scenario_hash + " for " + cfg_.scenario_path +
                     "): every participant must load the same scenario with the same --controller, --mode, "
                     "--lease-s and --peer-timeout-s");
    }
    if (a.state == PeerRunState::kAbort) return give_up(p.name + " gave up: " + a.message);
    if (a.state == PeerRunState::kRunning) {
      if (cfg_.mode == "lockstep") {
        return give_up(p.name + " is already stepping lockstep run " + a.run_id +
                           " (a lockstep run stops once it loses its ground station; start the participants again); "
                           "this ground station leaves it alone",
                       true);
      }
      if (!running) running = RunInProgress{a.run_id, a.start_time_ns};
      else if (running->run_id != a.run_id)
        return give_up("participants run different runs (" + running->run_id + ", " + a.run_id + ")");
      continue;
    }
    if (a.state != PeerRunState::kReady) not_ready.push_back(p.name);
  }
  if (running) {
    const bool vehicles = obs.peers[kBasePeer].in_state(PeerRunState::kRunning) &&
                          obs.peers[kToolPeer].in_state(PeerRunState::kRunning) && obs.vehicle_streams_matched;
    if (!running_seen_s_) running_seen_s_ = obs.elapsed_s;
    const bool cable = obs.peers[kCablePeer].in_state(PeerRunState::kRunning) && obs.cable_stream_matched;
    if (vehicles && (cable || obs.elapsed_s - *running_seen_s_ > 2.0)) {
      WaitDecision d;
      d.action = WaitDecision::Action::kRejoin;
      d.rejoin = running;
      return d;
    }
    not_ready.push_back("rejoining run " + running->run_id + ": the vehicles' streams");
  }
  if (missing.empty() && not_ready.empty() && !obs.endpoints_matched) not_ready.push_back("the ground station's endpoints");
  if (missing.empty() && not_ready.empty()) {
    WaitDecision d;
    d.action = WaitDecision::Action::kStart;
    return d;
  }
  std::string list = missing.empty() ? "nobody missing" : join(missing);
  if (!not_ready.empty()) list += "; not ready yet: " + join(not_ready) + (missing.empty() ? "" : " (waiting for their peers)");
  WaitDecision d;
  if (list != last_list_) d.waiting_for = last_list_ = list;
  if (obs.elapsed_s >= cfg_.join_timeout_s) {
    d.action = WaitDecision::Action::kGiveUp;
    d.error = "timed out after " + std::to_string(static_cast<int>(cfg_.join_timeout_s)) + " s waiting for: " + list;
  }
  return d;
}

std::int64_t joined_at_step(double since_start_s, double control_period_s) {
  return std::max<std::int64_t>(0, static_cast<std::int64_t>(since_start_s / control_period_s));
}

bool peers_finished(const Peers& peers) {
  return std::all_of(peers.begin(), peers.end(), [](const PeerView& p) {
    return p.lost || p.in_state(PeerRunState::kDone) || p.in_state(PeerRunState::kAbort);
  });
}

RecordingVerdict check_recording(const StepProgress& assembly, std::int64_t steps, const RecordingObservation& obs) {
  if (obs.stop_requested) return {true, true, ""};
  const std::int64_t next = assembly.next();
  if (obs.interrupted) return {true, false, "interrupted at step " + std::to_string(next)};
  const auto stopped = [](const PeerView& p) {
    return RecordingVerdict{true, false, p.name + " stopped: " + p.last->message};
  };
  // Lockstep: a peer that stopped because it lost this station saw the station silent (a stall of its threads: the
  // report of another peer, or the lease expiry of a dead one, may still be on the way), not the cause.
  const auto lost_us = [&obs](const PeerView& p) { return p.last->message.rfind(obs.self_name + ":", 0) == 0; };
  for (const PeerView& p : obs.peers) {
    if (p.in_state(PeerRunState::kAbort) && (obs.realtime || !lost_us(p))) return stopped(p);
  }
  if (!obs.realtime) {
    // Every peer whose lease expired: after a stall of the station a live peer's may expire with a dead one's.
    std::string expired;
    for (const PeerView& p : obs.peers) {
      if (p.lost && !p.left) expired += (expired.empty() ? "lost " : "; lost ") + p.name + ": " + p.lost_detail;
    }
    if (!expired.empty()) return {true, false, expired};
    for (const PeerView& p : obs.peers) {
      if (p.lost && p.lost_for_s >= obs.left_grace_s) {
        if (p.in_state(PeerRunState::kAbort)) return stopped(p);
        return {true, false, "lost " + p.name + ": " + p.lost_detail};
      }
    }
  } else if (peers_finished(obs.peers) && next < steps && !assembly.holding()) {
    // Real time: a lost peer raises its streams' alarms and the run goes on, unless nobody is left to step it.
    return {true, false,
            "every participant is gone or done at step " + std::to_string(next) + " of " + std::to_string(steps)};
  }
  // A healthy peer reports a stall itself within its peer timeout; this is the backstop.
  if (obs.since_progress_s > obs.peer_timeout_s + 1.0) {
    return {true, false,
            "no progress for " + std::to_string(obs.peer_timeout_s + 1.0) + " s at step " + std::to_string(next) +
                ": missing " + assembly.missing_for(next)};
  }
  return {};
}

bool reports_in(const Peers& peers) {
  return std::all_of(peers.begin(), peers.end(), [](const PeerView& p) {
    return p.in_state(PeerRunState::kDone) || p.in_state(PeerRunState::kAbort) || p.lost || !p.announced();
  });
}

}  // namespace tandem::ground_station
