#pragma once
/// @file peer_watch.hpp
/// What the ground station decides from what it sees of its three peers (tandem-base-uav, tandem-tool-uav,
/// tandem-cable-sim): before the run, whether to wait, start, rejoin a real-time run in progress (a restarted
/// ground station) or give up (a peer missing past --join-timeout-s, another scenario or mode, a run that is
/// not its own); during the run, whether it ends (a peer aborted or, in lockstep, lost; real time: nobody left
/// to step it; no progress); after it, whether every report is in. The node feeds it what it observes (the
/// peers' run control, its readers' matches, the time since it began) and acts on the answer: logs, publishes,
/// exit status. Pure: no DDS, no threads, no clock; the texts are the ones the operator reads.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include "tandem/ground_station/step_assembly.hpp"

namespace tandem::ground_station {

/// A peer's announced state: tandem.idl's RunState, mirrored (the station logic links no generated type).
enum class PeerRunState { kAnnounce, kReady, kStart, kStop, kDone, kAbort, kRunning };

/// A peer's latest run-control sample, as far as these decisions read it.
struct PeerAnnouncement {
  PeerRunState state{PeerRunState::kAnnounce};
  std::string scenario_hash;  ///< app::run_hash of the run it was given (scenario, --controller, mode, timing)
  std::string mode;           ///< "lockstep" or "realtime"
  std::string run_id;         ///< the run it steps ("" before a start)
  std::string message;        ///< why it aborted, ...
  std::int64_t start_time_ns{0};  ///< RUN_RUNNING, real time: when step 0 ran, system clock [ns]
  std::string controller;         ///< the run's controller it was given ("sf", "ehgo"; "" not said)
};

/// What the ground station knows of one peer (dds::PeerState, in plain types).
struct PeerView {
  std::string name;          ///< "tandem-base-uav"
  bool discovered{false};    ///< its participant was discovered
  bool lost{false};          ///< the participant accepted under its role is gone
  std::string lost_detail;   ///< how ("lease expired")
  std::optional<PeerAnnouncement> last;  ///< absent: it has not announced itself
  bool left{false};          ///< lost by leaving (it ended, after its final report), not by its lease expiring
  double lost_for_s{0.0};    ///< since the loss was seen
  /// A participant of this role given other run parameters, never taken for this peer (dds::PeerState::other_run:
  /// "run hash H, controller sf, mode lockstep; this one's H2"), "" none: named while this peer is missing.
  std::string other_run;
  bool announced() const { return last.has_value(); }
  bool in_state(PeerRunState s) const { return last && last->state == s; }
};

/// The three peers, in this order (the order of every list and of the first error found).
enum PeerSlot { kBasePeer = 0, kToolPeer, kCablePeer, kPeerCount };
using Peers = std::array<PeerView, kPeerCount>;

// ---- before the run ----

struct WaitConfig {
  std::string scenario_hash;   ///< the ground station's run hash (app::run_hash)
  std::string scenario_path;   ///< named when a peer runs another scenario
  std::string mode;            ///< the ground station's: "lockstep" or "realtime"
  double join_timeout_s{30.0}; ///< give up when not every peer is ready after this long
  std::string controller;      ///< the ground station's run controller ("" not compared)
};

/// One look at the peers while waiting.
struct WaitObservation {
  bool interrupted{false};   ///< SIGINT / SIGTERM
  /// Another live ground station holding this domain's run (Session::role_holder(), "" none).
  std::string role_holder;
  Peers peers;
  /// Its readers of both VehicleStates and of the ToolTelemetry are matched (a rejoin records the vehicles).
  bool vehicle_streams_matched{false};
  bool cable_stream_matched{false};  ///< its CableState reader is matched
  bool endpoints_matched{false};     ///< every endpoint of a new run is matched (its run-control writer too)
  double elapsed_s{0.0};             ///< since the wait began
};

/// A real-time run in progress that a restarted ground station rejoins: a vehicle's RUN_RUNNING.
struct RunInProgress {
  std::string run_id;
  std::int64_t start_time_ns{0};  ///< when step 0 ran, system clock [ns]
};

struct WaitDecision {
  enum class Action {
    kWait,    ///< look again
    kStart,   ///< every peer ready and every endpoint matched: start a new run
    kRejoin,  ///< real time: rejoin `rejoin`
    kGiveUp,  ///< `error` says why
  };
  Action action{Action::kWait};
  std::string error;  ///< kGiveUp: "timed out after 3 s waiting for: tandem-tool-uav (not seen)", ...
  /// kGiveUp: the run in progress is not this station's (another ground station's, a lockstep run stepping):
  /// the station publishes nothing into it (no RUN_STOP) and exits 2; otherwise it stops the peers and exits 1.
  bool foreign{false};
  std::optional<RunInProgress> rejoin;  ///< kRejoin
  /// Who is still awaited ("tandem-tool-uav (not seen); not ready yet: ..."), set when it changed since the
  /// previous look (for the log line "waiting for: ..."), else "". Also on the look that times out.
  std::string waiting_for;
};

/// The wait for the peers, one look at a time (it remembers the list last logged and when it first saw a run
/// in progress). A run in progress is rejoined once both vehicles are seen stepping it and their streams are
/// matched; the cable simulator is waited for 2 s more at most (it may be the one that is gone: its stream then
/// raises the alarm).
class PeerWait {
 public:
  explicit PeerWait(WaitConfig cfg) : cfg_(std::move(cfg)) {}
  WaitDecision look(const WaitObservation& obs);

 private:
  WaitConfig cfg_;
  std::string last_list_;
  std::optional<double> running_seen_s_;
};

/// Rejoining: the first step this ground station can see, `since_start_s` after the run's step 0 (whole control
/// periods, at least 0).
std::int64_t joined_at_step(double since_start_s, double control_period_s);

// ---- during the run ----

/// Every peer is lost, done or aborted: none will send again (real time: what is held is all there will be).
bool peers_finished(const Peers& peers);

/// One look at the run while no record is ready.
struct RecordingObservation {
  bool stop_requested{false};  ///< the operator's stop
  bool interrupted{false};
  bool realtime{false};
  Peers peers;
  double since_progress_s{0.0};  ///< since the last record was written (or the recording began)
  double peer_timeout_s{2.0};    ///< the peers' stall timeout: the station's own backstop is 1 s more
  /// How long a peer that left without a report waits behind a possible cause (the participants' lease).
  double left_grace_s{1.0};
  /// This station's participant name: a peer's report that it lost this station ("tandem-ground-station: lease
  /// expired") says this station was silent (stalled), not what ended the run.
  std::string self_name{"tandem-ground-station"};
};

struct RecordingVerdict {
  bool over{false};           ///< stop recording
  bool operator_stop{false};  ///< over because the operator said stop (error "")
  std::string error;          ///< over on a failure: why
};

/// Whether the recording ends, in this order: the operator's stop; an interruption; a peer that aborted
/// ("tandem-cable-sim stopped: ...") for another reason than losing this station (real time: for any reason);
/// lockstep, a lost peer ("lost tandem-tool-uav: lease expired"), every one whose lease expired first (joined by
/// "; "), one that left (it ended: its report, or the lease expiry of the peer it lost, may still be on the way)
/// only left_grace_s after it left, named by its report if it has one; real time, nobody left to step the run (a
/// lost peer alone only raises its streams' alarms); no record for peer_timeout_s + 1 s ("no progress for ... s at
/// step K: missing ...").
RecordingVerdict check_recording(const StepProgress& assembly, std::int64_t steps, const RecordingObservation& obs);

// ---- after the run ----

/// Every peer has reported (RUN_DONE or RUN_ABORT), is lost, or never announced itself: the reports are in.
bool reports_in(const Peers& peers);

}  // namespace tandem::ground_station
