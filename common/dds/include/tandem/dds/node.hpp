#pragma once
/// @file node.hpp
/// What the four participants share on the wire: roles, the transport configuration, and the run-control
/// session (announce / ready / start / stop / done over the RunControl topic, peer discovery and loss).
/// The process shell around it (command line, logging, signals, priority) is tandem/app.
#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <spdlog/logger.h>

#include "tandem/core/scenario.hpp"
#include "tandem/dds/participant.hpp"
#include "tandem/dds/run_types.hpp"
#include "tandemPubSubTypes.h"

namespace tandem::dds {

/// Puts every thread of this process — and so every thread they create afterwards — under SCHED_FIFO
/// `priority` (1..99); logs and goes on without it when not permitted; 0 leaves them alone. Lockstep: the
/// participants' threads run until they block, so a write to several readers is not preempted half-way by
/// each woken reader (fewer context switches per step); real time: a period is not delayed by ordinary load.
/// Nothing in the nodes busy-waits, and the kernel's real-time throttling still leaves time to others.
/// Called once the node has joined its run, not at start-up: a participant that starts on a domain (and a CPU)
/// where another run goes on, and leaves because its role is held, then never competes at real-time priority
/// with that run's participants while it creates its DDS participant (which took them past their lease).
void raise_process_priority(int priority, spdlog::logger& log);

/// Every thread of this process back under normal scheduling (SCHED_OTHER): once the run is over, before the DDS
/// entities go, so that nothing of the teardown holds a CPU at real-time priority.
void normal_process_priority(spdlog::logger& log);

/// State of one peer as this participant knows it. Guarded by the session's mutex.
/// A peer is identified by the GUID of the participant that writes its run-control topic (with DDS-Security only
/// the role's own identity may: the permissions prove the role), or, before that and without security, by its
/// participant name. With security a name alone never counts (Fast DDS reports discovery before
/// authentication, intruders included). Only the loss of that very participant (its GUID) counts as lost.
struct PeerState {
  bool discovered{false};
  std::string guid;  ///< GUID prefix of the participant accepted under this role
  bool proven{false};  ///< guid comes from the run-control topic (not only from a name)
  bool lost{false};
  std::string lost_detail;
  /// Lost by leaving (it deleted its participant, after its final report) rather than by its lease expiring.
  bool left{false};
  std::chrono::steady_clock::time_point lost_at{};  ///< when the loss was seen
  std::optional<msg::RunControl> last;  ///< latest RunControl sample from it
  /// The latest run control of this role from a participant given other run parameters, which is never taken
  /// for this peer ("run hash H, controller sf, mode lockstep; this one's H2"), "" none.
  std::string other_run;
  bool announced() const { return last.has_value(); }
  bool in_state(msg::RunState s) const { return last && last->state() == s; }
  /// Records the loss of this peer (e: kLost or kLeft) seen at `now`. A peer that left stays one that left: it
  /// deleted its participant, so it was alive then, and a lease expiry reported for it afterwards is a late report
  /// of this side (seen after a stall of this participant's event thread), not a crash.
  void gone(PeerEvent e, const std::string& detail, std::chrono::steady_clock::time_point now) {
    if (lost && left) return;
    lost = true;
    lost_detail = detail;
    left = e == PeerEvent::kLeft;
    lost_at = now;
  }
};

/// RunControl endpoints and peer tracking (it installs itself as the participant's peer callback; destroy it
/// before the participant). The node passes its own mutex and condition variable, so a
/// single wait sees samples, run control and peer loss. Callbacks run on DDS threads and only record.
class Session {
 public:
  /// left_grace_s: how long a peer that left without a report waits behind a possible cause (lost_peer(); the
  /// participants' lease).
  Session(Participant& p, Role self, std::mutex& mu, std::condition_variable& cv, spdlog::logger& log,
          double left_grace_s = 1.0);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  /// Publishes this participant's state (call without holding the mutex).
  void publish(msg::RunState state, const std::string& message, bool ok, const NodeStats* stats = nullptr);
  /// Fields copied into every RunControl sample this participant writes. scenario_hash is the run hash
  /// (app::run_hash): run control of a participant announcing another is never taken for a peer's.
  void set_identity(const std::string& scenario_hash, Mode mode, const std::string& controller);
  void set_run_id(const std::string& run_id);
  void set_progress(std::int64_t step, double t_s);
  /// Real time: the start time the ground station announces with RUN_START.
  void set_start_time_ns(std::int64_t ns);

  // Guarded by the node's mutex:
  const PeerState& peer(Role r) const { return peers_[static_cast<int>(r)]; }
  /// Why the run has lost one of `roles`, "" while none is lost, in the order of cause: every peer whose lease
  /// expired ("tandem-base-uav: lease expired (no announcement)", joined by "; "); a peer that left after its RUN_ABORT
  /// ("tandem-cable-sim stopped: <its reason>"); a peer that left without one, once left_grace_s have passed
  /// since (a peer ends when it loses another: that one's lease expiry, or the report, may still be on the way).
  std::string lost_peer(const std::vector<Role>& roles) const;
  /// The ground station's RUN_START or RUN_STOP once seen (first one wins).
  const std::optional<msg::RunControl>& start() const { return start_; }
  /// Steps the ground station reports as recorded (RUN_START samples carry its progress).
  std::int64_t recorded_steps() const {
    const auto& gs = peers_[static_cast<int>(Role::kGroundStation)].last;
    return gs && gs->state() == msg::RUN_START ? gs->step() : 0;
  }
  const std::optional<msg::RunControl>& stop() const { return stop_; }
  /// Readers of this participant's run-control topic matched so far (one per peer role once all are up). Its own
  /// reader of that topic (which watches for other participants claiming the role; not with DDS-Security) matches
  /// locally, on creation, and is not counted.
  int control_readers() const { return std::max(0, writer_->matched() - (own_role_reader_ ? 1 : 0)); }
  /// Guarded by the node's mutex. Another live participant of this participant's own role that holds it in a
  /// run (stepping, started, done: its latest state on this role's topic), named with its GUID and run id;
  /// "" when there is none. A participant that finds one leaves that run alone.
  std::string role_holder() const;
  /// Guarded by the node's mutex. From now on the peers accepted so far are the run's: run control from any other
  /// participant of their roles is dropped (logged once per GUID). A node locks itself when it takes the ground
  /// station's RUN_START; the ground station calls this when it starts (or rejoins) the run. The one exception:
  /// a ground station that replaces a lost one with a RUN_START of this very run (real-time rejoin).
  void lock_peers();

 private:
  void on_sample(const msg::RunControl& m, Role topic_role, const std::string& writer_guid);
  void on_peer(const std::string& name, const std::string& guid, PeerEvent e, const std::string& detail);
  void accept_locked(Role r, const std::string& guid);
  /// The participant's run members (Participant::set_run_members): itself and the peer accepted under each role.
  /// Called with mu_ held whenever a peer's GUID is set.
  void update_members();

  Participant& p_;
  Role self_;
  std::mutex& mu_;
  std::condition_variable& cv_;
  spdlog::logger& log_;
  double left_grace_s_;
  PeerState peers_[4];
  std::optional<msg::RunControl> start_, stop_;
  std::atomic<bool> ending_{false};  // stop sent or received: peers leaving is expected
  std::mutex out_mu_;  // guards out_ (publish may be called from several threads)
  msg::RunControl out_;
  std::unique_ptr<Writer<msg::RunControlPubSubType>> writer_;
  std::vector<std::unique_ptr<Reader<msg::RunControlPubSubType>>> readers_;  // one per other role
  std::map<std::string, Role> pending_;  // discovered under a role name, not yet authenticated (guarded by mu_)
  std::map<std::string, bool> auth_;     // authentication outcome by GUID prefix (guarded by mu_)
  std::uint64_t wrong_topic_{0};         // RunControl samples whose role disagreed with their topic
  std::string own_guid_;                 // this participant's GUID prefix
  std::unique_ptr<Reader<msg::RunControlPubSubType>> own_role_reader_;  // others claiming this role
  std::map<std::string, msg::RunControl> same_role_;  // their latest state by GUID (guarded by mu_)
  bool locked_{false};                   // see lock_peers() (guarded by mu_)
  std::string locked_run_id_;            // the run the peers were locked for (guarded by mu_)
  std::set<std::string> ignored_;        // GUIDs whose run control was dropped, logged once (guarded by mu_)
  std::string run_hash_;                 // this participant's run hash (set_identity; guarded by mu_)
  std::set<std::string> other_run_;      // GUIDs of participants of another run, logged once (guarded by mu_)
};

/// Maps a system-clock time [ns since the epoch] onto the steady clock.
std::chrono::steady_clock::time_point steady_from_system_ns(std::int64_t system_ns);
/// Now on the system clock [ns since the epoch].
std::int64_t system_now_ns();

/// Start-up of a vehicle or cable node: publishes RUN_ANNOUNCE, then RUN_READY once unmatched() is "" (called
/// with lk held; else it names the endpoints not yet matched), then waits for the ground station's RUN_START with
/// this scenario hash. Fails after join_timeout_s (naming the ground station, or the endpoints still unmatched), on
/// RUN_STOP, on a lost ground station, or on interruption.
JoinResult join_run(Session& session, NodeSync& sync, std::unique_lock<std::mutex>& lk,
                    const std::function<std::string()>& unmatched, const std::string& scenario_hash,
                    double join_timeout_s, spdlog::logger& log);

/// End of a node's run: publishes RUN_DONE (ok) or RUN_ABORT with the statistics, then keeps calling
/// resend() (unlocked; may be empty) every resend_interval_s — a lockstep peer may still miss our last
/// output — until the ground station's RUN_STOP, its loss, an interruption, or linger_s.
void finish_run(Session& session, NodeSync& sync, std::unique_lock<std::mutex>& lk, bool ok, const std::string& message,
                const NodeStats& stats, double linger_s, double resend_interval_s, const std::function<void()>& resend,
                spdlog::logger& log);

}  // namespace tandem::dds
