/// @file run_protocol.cpp
/// A stepping node's side of the run-control protocol (tandem/dds/node.hpp): join_run (announce, ready once its
/// endpoints are matched, the ground station's start) and finish_run (its report, then linger for the stop).
#include <chrono>
#include <string>

#include <spdlog/fmt/fmt.h>

#include "tandem/dds/lockstep.hpp"
#include "tandem/dds/node.hpp"

namespace tandem::dds {

JoinResult join_run(Session& session, NodeSync& sync, std::unique_lock<std::mutex>& lk,
                    const std::function<std::string()>& unmatched, const std::string& scenario_hash,
                    double join_timeout_s, spdlog::logger& log) {
  using clock = std::chrono::steady_clock;
  JoinResult r;
  lk.unlock();
  session.publish(msg::RUN_ANNOUNCE, "scenario loaded", true);
  lk.lock();
  const auto give_up = clock::now() + std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(join_timeout_s));
  bool ready_sent = false;
  std::string waiting_for;  // the endpoints not yet matched
  const auto& gs = session.peer(Role::kGroundStation);
  for (;;) {
    if (sync.interrupted.load()) {
      r.error = "interrupted before the run started";
      return r;
    }
    if (std::string holder = session.role_holder(); !holder.empty()) {
      r.error = holder + ": this one leaves that run alone";
      r.refused = true;
      return r;
    }
    if (session.stop()) {
      r.error = "the ground station stopped the run before it started: " + session.stop()->message().to_string();
      return r;
    }
    if (gs.lost) {
      r.error = std::string("lost the ground station (") + participant_name(Role::kGroundStation) + "): " + gs.lost_detail;
      return r;
    }
    if (!ready_sent && (waiting_for = unmatched()).empty()) {
      ready_sent = true;
      lk.unlock();
      session.publish(msg::RUN_READY, "endpoints matched", true);
      lk.lock();
      log.info("ready: every peer matched; waiting for the ground station's start");
      continue;
    }
    if (session.start()) {
      const auto& s = *session.start();
      if (s.step() > 0) {
        // The start of a run that has recorded steps already went out before this node was there: another
        // launch's run on this domain. Stepping into it would corrupt it.
        r.error = "run " + s.run_id().to_string() + " of " + participant_name(Role::kGroundStation) + " " + gs.guid +
                  " is in progress (" + std::to_string(s.step()) + " steps recorded) and was started without this " +
                  "participant: this one leaves that run alone";
        r.refused = true;
        return r;
      }
      if (s.scenario_hash().to_string() != scenario_hash) {
        r.error = "the ground station runs other run parameters (run hash " + s.scenario_hash().to_string() +
                  ", this participant's " + scenario_hash + "): every participant must load the same scenario with "
                  "the same --controller, --mode, --lease-s and --peer-timeout-s";
        return r;
      }
      if (!ready_sent) {
        // Started without our READY (cannot happen with a correct ground station): go on, resends recover.
        log.warn("start received before this node was ready");
      }
      r.ok = true;
      r.run_id = s.run_id().to_string();
      r.t0 = s.start_time_ns() > 0 ? steady_from_system_ns(s.start_time_ns()) : std::chrono::steady_clock::now();
      // RUN_RUNNING carries the run id and the start time, so that a restarted ground station can rejoin.
      session.set_run_id(r.run_id);
      session.set_start_time_ns(s.start_time_ns());
      lk.unlock();
      session.publish(msg::RUN_RUNNING, "running", true);
      lk.lock();
      return r;
    }
    if (clock::now() >= give_up) {
      r.error = ready_sent ? fmt::format("no start from {} within {} s", participant_name(Role::kGroundStation),
                                         join_timeout_s)
                           : fmt::format("peers not all matched within {} s (is every participant running on this "
                                         "domain?): {}", join_timeout_s, waiting_for);
      return r;
    }
    sync.cv.wait_for(lk, std::chrono::milliseconds(50));
  }
}

void finish_run(Session& session, NodeSync& sync, std::unique_lock<std::mutex>& lk, bool ok, const std::string& message,
                const NodeStats& stats, double linger_s, double resend_interval_s, const std::function<void()>& resend,
                spdlog::logger& log) {
  using clock = std::chrono::steady_clock;
  lk.unlock();
  session.set_progress(stats.steps, 0.0);
  session.publish(ok ? msg::RUN_DONE : msg::RUN_ABORT, message, ok, &stats);
  lk.lock();
  const auto give_up = clock::now() + std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(linger_s));
  const auto& gs = session.peer(Role::kGroundStation);
  const auto ceiling = resend_ceiling(std::chrono::duration<double>(linger_s));
  auto every = std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(resend_interval_s));
  auto next_resend = clock::now() + every;
  for (;;) {
    if (session.stop() || sync.interrupted.load()) break;
    if (gs.lost) {
      log.warn("the ground station is gone ({}); leaving", gs.lost_detail);
      break;
    }
    const auto now = clock::now();
    if (now >= give_up) {
      if (linger_s > 0) log.warn("no stop from the ground station within {} s; leaving", linger_s);
      break;
    }
    if (resend && now >= next_resend) {
      lk.unlock();
      resend();
      lk.lock();
      every = next_resend_interval(every, ceiling);  // bounded rate: see lockstep.hpp
      next_resend = clock::now() + every;
      continue;
    }
    sync.cv.wait_until(lk, std::min(give_up, resend ? next_resend : give_up));
  }
}

}  // namespace tandem::dds
