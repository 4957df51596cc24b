// The ground station's decisions about its peers, without DDS: the wait (a peer missing, another scenario or
// mode, a second ground station, a lockstep run in progress, a real-time run to rejoin), the rejoin continuing
// the rows on disk, and the end of the recording (a peer aborted or lost, nobody left, no progress). The texts
// are the ones the multiprocess tests (tests/dds) look for in the ground station's output.
#include <gtest/gtest.h>

#include <string>

#include "station_samples.hpp"
#include "tandem/ground_station/peer_watch.hpp"
#include "tandem/ground_station/station_folder.hpp"
#include "tandem/ground_station/stream_alarms.hpp"

namespace tandem::ground_station {
namespace {

using test::step_samples;
using test::whole;
using Action = WaitDecision::Action;

const char* const kHash = "0123456789abcdef";
const char* const kRunId = "20260101-120000";
constexpr std::int64_t kStartNs = 1'700'000'000'000'000'000;

PeerView peer(const char* name, PeerRunState state, const std::string& mode = "lockstep") {
  PeerView p;
  p.name = name;
  p.discovered = true;
  p.last = PeerAnnouncement{state, kHash, mode, "", "", 0};
  return p;
}

/// Base, tool and cable, all in `state`.
Peers peers(PeerRunState state, const std::string& mode = "lockstep") {
  return {peer("tandem-base-uav", state, mode), peer("tandem-tool-uav", state, mode),
          peer("tandem-cable-sim", state, mode)};
}

/// A peer stepping real-time run `run_id`.
void running(PeerView& p, const std::string& run_id = kRunId) {
  p.last->state = PeerRunState::kRunning;
  p.last->run_id = run_id;
  p.last->start_time_ns = kStartNs;
}

PeerWait lockstep_wait() { return PeerWait({kHash, "deploy/scenarios/paper.yaml", "lockstep", 3.0}); }
PeerWait realtime_wait() { return PeerWait({kHash, "deploy/scenarios/paper.yaml", "realtime", 30.0}); }

WaitObservation seen(const Peers& p, double elapsed_s, bool endpoints = true) {
  WaitObservation o;
  o.peers = p;
  o.vehicle_streams_matched = o.cable_stream_matched = o.endpoints_matched = endpoints;
  o.elapsed_s = elapsed_s;
  return o;
}

// ---- the wait ----

TEST(PeerWait, APeerMissingIsNamedUntilTheJoinTimeout) {
  PeerWait w = lockstep_wait();
  Peers p = peers(PeerRunState::kReady);
  p[kToolPeer] = PeerView{"tandem-tool-uav", false, false, "", std::nullopt};
  WaitDecision d = w.look(seen(p, 0.0));
  EXPECT_EQ(d.action, Action::kWait);
  EXPECT_EQ(d.waiting_for, "tandem-tool-uav (not seen)");
  // The same list is not told twice; a change is.
  EXPECT_EQ(w.look(seen(p, 1.0)).waiting_for, "");
  p[kToolPeer].discovered = true;
  d = w.look(seen(p, 2.0));
  EXPECT_EQ(d.action, Action::kWait);
  EXPECT_EQ(d.waiting_for, "tandem-tool-uav (discovered, no announcement)");
  // The timeout names who is missing, and is not a run in progress (the peers are stopped, exit 1).
  d = w.look(seen(p, 3.0));
  EXPECT_EQ(d.action, Action::kGiveUp);
  EXPECT_FALSE(d.foreign);
  EXPECT_EQ(d.error, "timed out after 3 s waiting for: tandem-tool-uav (discovered, no announcement)");
  EXPECT_EQ(d.waiting_for, "");
}

TEST(PeerWait, PeersNotReadyAreTheConsequenceOfTheOneMissing) {
  PeerWait w = lockstep_wait();
  Peers p = peers(PeerRunState::kAnnounce);
  p[kToolPeer].last.reset();
  p[kToolPeer].discovered = false;
  const WaitDecision d = w.look(seen(p, 0.0));
  EXPECT_EQ(d.action, Action::kWait);
  EXPECT_EQ(d.waiting_for,
            "tandem-tool-uav (not seen); not ready yet: tandem-base-uav, tandem-cable-sim (waiting for their peers)");
}

TEST(PeerWait, StartsOnceEveryPeerIsReadyAndEveryEndpointMatched) {
  PeerWait w = lockstep_wait();
  const Peers p = peers(PeerRunState::kReady);
  WaitDecision d = w.look(seen(p, 0.5, false));
  EXPECT_EQ(d.action, Action::kWait);
  EXPECT_EQ(d.waiting_for, "nobody missing; not ready yet: the ground station's endpoints");
  d = w.look(seen(p, 0.6, true));
  EXPECT_EQ(d.action, Action::kStart);
  EXPECT_FALSE(d.rejoin);
  // Not before: a peer announced but not ready holds the start even with every endpoint matched.
  Peers q = p;
  q[kCablePeer].last->state = PeerRunState::kAnnounce;
  EXPECT_EQ(lockstep_wait().look(seen(q, 0.0)).waiting_for, "nobody missing; not ready yet: tandem-cable-sim");
}

TEST(PeerWait, AParticipantOfAnotherRunIsNamedWhileItsRoleIsMissing) {
  // The session never takes it for the peer (dds::Session): the wait names it with what it runs.
  Peers p = peers(PeerRunState::kReady);
  p[kToolPeer].last.reset();
  p[kToolPeer].other_run = "run hash fedcba9876543210, controller sf, mode lockstep; this one's 0123456789abcdef";
  WaitDecision d = lockstep_wait().look(seen(p, 3.0));
  EXPECT_EQ(d.action, Action::kGiveUp);
  EXPECT_EQ(d.error, "timed out after 3 s waiting for: tandem-tool-uav (only one of another run seen: run hash "
                     "fedcba9876543210, controller sf, mode lockstep; this one's 0123456789abcdef)");
}

TEST(PeerWait, APeerOfAnotherScenarioOrModeIsRefusedByName) {
  Peers p = peers(PeerRunState::kReady);
  p[kCablePeer].last->scenario_hash = "fedcba9876543210";
  WaitDecision d = lockstep_wait().look(seen(p, 0.0));
  EXPECT_EQ(d.action, Action::kGiveUp);
  EXPECT_FALSE(d.foreign);
  EXPECT_EQ(d.error,
            "tandem-cable-sim runs other run parameters (run hash fedcba9876543210, the ground station's "
            "0123456789abcdef for deploy/scenarios/paper.yaml): every participant must load the same scenario with "
            "the same --controller, --mode, --lease-s and --peer-timeout-s");
  // Another controller (in the hash too) is named as such.
  p = peers(PeerRunState::kReady);
  p[kToolPeer].last->controller = "sf";
  p[kToolPeer].last->scenario_hash = "fedcba9876543210";
  d = PeerWait({kHash, "deploy/scenarios/paper.yaml", "lockstep", 3.0, "ehgo"}).look(seen(p, 0.0));
  EXPECT_EQ(d.action, Action::kGiveUp);
  EXPECT_EQ(d.error, "tandem-tool-uav runs controller sf, the ground station ehgo: every participant must be given "
                     "the same --controller");
  p = peers(PeerRunState::kReady);
  p[kToolPeer].last->mode = "realtime";
  d = lockstep_wait().look(seen(p, 0.0));
  EXPECT_EQ(d.action, Action::kGiveUp);
  EXPECT_EQ(d.error, "tandem-tool-uav runs in realtime mode, the ground station in lockstep");
  p = peers(PeerRunState::kReady);
  p[kBasePeer].last->state = PeerRunState::kAbort;
  p[kBasePeer].last->message = "no RUN_START within 30 s";
  EXPECT_EQ(lockstep_wait().look(seen(p, 0.0)).error, "tandem-base-uav gave up: no RUN_START within 30 s");
}

TEST(PeerWait, ASecondGroundStationLeavesTheRunInProgressAlone) {
  // Another live ground station holds the role: nothing is published into its run (exit 2).
  WaitObservation o = seen(peers(PeerRunState::kReady), 0.0);
  o.role_holder = "tandem-ground-station 01.0f.aa already holds this role in run 20260101-120000 (in progress on "
                  "this domain)";
  WaitDecision d = lockstep_wait().look(o);
  EXPECT_EQ(d.action, Action::kGiveUp);
  EXPECT_TRUE(d.foreign);
  EXPECT_EQ(d.error, o.role_holder + "; this ground station leaves it alone");
  // A lockstep run stepping (its ground station gone or not): not rejoined, left alone too.
  Peers p = peers(PeerRunState::kReady);
  running(p[kCablePeer]);
  d = lockstep_wait().look(seen(p, 0.0));
  EXPECT_EQ(d.action, Action::kGiveUp);
  EXPECT_TRUE(d.foreign);
  EXPECT_EQ(d.error,
            "tandem-cable-sim is already stepping lockstep run 20260101-120000 (a lockstep run stops once it loses "
            "its ground station; start the participants again); this ground station leaves it alone");
  // An interruption stops the peers (not a run of someone else's).
  o = seen(peers(PeerRunState::kReady), 0.0);
  o.interrupted = true;
  d = lockstep_wait().look(o);
  EXPECT_FALSE(d.foreign);
  EXPECT_EQ(d.error, "interrupted while waiting for the participants");
}

TEST(PeerWait, RejoinsARealTimeRunOnceBothVehiclesStepItAndTheirStreamsMatch) {
  PeerWait w = realtime_wait();
  Peers p = peers(PeerRunState::kReady, "realtime");
  running(p[kBasePeer]);
  running(p[kCablePeer]);
  WaitObservation o = seen(p, 0.0);
  WaitDecision d = w.look(o);
  EXPECT_EQ(d.action, Action::kWait);  // the tool is not stepping yet
  EXPECT_EQ(d.waiting_for, "nobody missing; not ready yet: rejoining run 20260101-120000: the vehicles' streams");
  running(p[kToolPeer]);
  o = seen(p, 0.1);
  o.vehicle_streams_matched = false;
  EXPECT_EQ(w.look(o).action, Action::kWait);
  o.vehicle_streams_matched = true;
  d = w.look(o);
  ASSERT_EQ(d.action, Action::kRejoin);
  ASSERT_TRUE(d.rejoin);
  EXPECT_EQ(d.rejoin->run_id, kRunId);
  EXPECT_EQ(d.rejoin->start_time_ns, kStartNs);
}

TEST(PeerWait, ACableSimulatorThatIsGoneIsWaitedForTwoSecondsAtMost) {
  PeerWait w = realtime_wait();
  Peers p = peers(PeerRunState::kRunning, "realtime");
  for (PeerView& v : p) running(v);
  WaitObservation o = seen(p, 5.0);
  o.cable_stream_matched = false;  // its last RUN_RUNNING stays, its stream does not come
  EXPECT_EQ(w.look(o).action, Action::kWait);  // first seen at 5 s
  o.elapsed_s = 7.0;
  EXPECT_EQ(w.look(o).action, Action::kWait);
  o.elapsed_s = 7.001;
  const WaitDecision d = w.look(o);
  ASSERT_EQ(d.action, Action::kRejoin);
  EXPECT_EQ(d.rejoin->run_id, kRunId);
}

TEST(PeerWait, PeersSteppingDifferentRunsAreNotRejoined) {
  Peers p = peers(PeerRunState::kRunning, "realtime");
  running(p[kBasePeer], "20260101-120000");
  running(p[kToolPeer], "20260101-130000");
  running(p[kCablePeer], "20260101-120000");
  const WaitDecision d = realtime_wait().look(seen(p, 0.0));
  EXPECT_EQ(d.action, Action::kGiveUp);
  EXPECT_FALSE(d.foreign);
  EXPECT_EQ(d.error, "participants run different runs (20260101-120000, 20260101-130000)");
}

TEST(PeerWait, JoinedAtStepCountsWholePeriodsSinceTheStart) {
  EXPECT_EQ(joined_at_step(1.3, 0.125), 10);  // 10.4 periods
  EXPECT_EQ(joined_at_step(1.25, 0.125), 10);
  EXPECT_EQ(joined_at_step(0.1, 0.125), 0);
  EXPECT_EQ(joined_at_step(-0.5, 0.125), 0);  // the clocks a fraction apart: never before step 0
}

// A restarted ground station: the run it rejoins (from the peers) names the folder it continues; the rows
// its predecessor wrote stay, what was sent while no station listened is missing, the rest is recorded.
using PeerRejoin = test::TempDirTest;

TEST_F(PeerRejoin, TheRejoinedRunContinuesTheRowsOnDisk) {
  core::Scenario sc;
  sc.cable.segments = 2;
  const RunInfo first{kRunId, "paper", kHash, "realtime", kStartNs};
  {
    io::RunFolderLock lock;
    OpenedFolder f = open_station_folder(dir(), sc, first, false, false, &lock);
    ASSERT_TRUE(f.recorder);
    ASSERT_EQ(write_rows(*f.recorder, {whole(step_samples(0)), whole(step_samples(1))}), "");
    f.recorder->close();
  }
  Peers p = peers(PeerRunState::kRunning, "realtime");
  for (PeerView& v : p) running(v);
  const WaitDecision d = realtime_wait().look(seen(p, 0.0));
  ASSERT_EQ(d.action, Action::kRejoin);
  // Another run's folder is refused; the run the peers step continues its own.
  io::RunFolderLock lock;
  RunInfo other = first;
  other.run_id = "20260101-130000";
  EXPECT_TRUE(open_station_folder(dir(), sc, other, true, false, &lock).refused);
  RunInfo info = first;
  info.run_id = d.rejoin->run_id;
  info.start_time_ns = d.rejoin->start_time_ns;
  OpenedFolder f = open_station_folder(dir(), sc, info, true, false, &lock);
  ASSERT_EQ(f.error, "");
  EXPECT_EQ(f.rows_on_disk, 2);
  // Joined 5.5 periods after step 0: steps 2..4 went by unheard.
  const std::int64_t joined = joined_at_step(5.5 * sc.control_period_s, sc.control_period_s);
  EXPECT_EQ(joined, 5);
  StepAssembler a({12, true, 2});
  a.continue_from(f.rows_on_disk);
  for (std::int64_t k = joined; k < 12; ++k) {
    const core::StepRecord r = step_samples(k);
    a.file_base(r.base);
    a.file_tool(r.tool);
    a.file_cable(r.cable);
    a.file_telemetry(r.telemetry);
  }
  const auto rows = a.release(true);
  ASSERT_EQ(rows.size(), 7u);
  EXPECT_EQ(rows.front().tool->step, 5);
  EXPECT_EQ(a.steps_missing(), 3);
  EXPECT_EQ(write_rows(*f.recorder, rows), "");
  f.recorder->close();
  EXPECT_EQ(f.recorder->metrics().steps, 9);  // 2 on disk + 7 recorded
}

// ---- the recording ----

RecordingObservation recording(const Peers& p, bool realtime) {
  RecordingObservation o;
  o.realtime = realtime;
  o.peers = p;
  return o;
}

TEST(CheckRecording, ALostPeerEndsALockstepRunButOnlyRaisesAlarmsInRealTime) {
  StepAssembler lockstep({100, false, 1});
  Peers p = peers(PeerRunState::kStart);
  p[kToolPeer].lost = true;
  p[kToolPeer].lost_detail = "lease expired";
  RecordingVerdict v = check_recording(lockstep, 100, recording(p, false));
  EXPECT_TRUE(v.over);
  EXPECT_FALSE(v.operator_stop);
  EXPECT_EQ(v.error, "lost tandem-tool-uav: lease expired");

  StepAssembler realtime({100, true, 2});
  Peers q = peers(PeerRunState::kRunning, "realtime");
  q[kCablePeer].lost = true;
  q[kCablePeer].lost_detail = "lease expired";
  EXPECT_FALSE(check_recording(realtime, 100, recording(q, true)).over);
  EXPECT_FALSE(peers_finished(q));
}

TEST(CheckRecording, APeerThatLeftWaitsOneGraceBehindTheCauseOfItsEnd) {
  // The tool crashed; the cable, which lost it, reported and left before the station's own lease on the tool
  // expired, and its report is not in yet. The cable is not the cause: within the grace nothing is decided.
  StepAssembler a({100, false, 1});
  Peers p = peers(PeerRunState::kStart);
  p[kCablePeer].lost = true;
  p[kCablePeer].left = true;
  p[kCablePeer].lost_detail = "left the domain";
  p[kCablePeer].lost_for_s = 0.4;
  RecordingObservation o = recording(p, false);
  o.left_grace_s = 1.0;
  EXPECT_FALSE(check_recording(a, 100, o).over);
  // The cause's lease expires within the grace: it is named.
  o.peers[kToolPeer].lost = true;
  o.peers[kToolPeer].lost_detail = "lease expired (no announcement)";
  RecordingVerdict v = check_recording(a, 100, o);
  EXPECT_TRUE(v.over);
  EXPECT_EQ(v.error, "lost tandem-tool-uav: lease expired (no announcement)");
  // Or the cable's report arrives: its reason is the run's.
  o.peers[kToolPeer].lost = false;
  o.peers[kCablePeer].last->state = PeerRunState::kAbort;
  o.peers[kCablePeer].last->message = "tandem-tool-uav: lease expired (no announcement)";
  EXPECT_EQ(check_recording(a, 100, o).error, "tandem-cable-sim stopped: tandem-tool-uav: lease expired (no announcement)");
  // Neither within the grace: the peer that left is named.
  o.peers[kCablePeer].last->state = PeerRunState::kStart;
  o.peers[kCablePeer].lost_for_s = 1.0;
  v = check_recording(a, 100, o);
  EXPECT_TRUE(v.over);
  EXPECT_EQ(v.error, "lost tandem-cable-sim: left the domain");
  // A lease expiry is named before a peer that left, whatever their order and however long ago it left.
  Peers q = peers(PeerRunState::kStart);
  q[kBasePeer].lost = true;
  q[kBasePeer].left = true;
  q[kBasePeer].lost_detail = "left the domain";
  q[kBasePeer].lost_for_s = 5.0;
  q[kCablePeer].lost = true;
  q[kCablePeer].lost_detail = "lease expired (no announcement)";
  EXPECT_EQ(check_recording(a, 100, recording(q, false)).error, "lost tandem-cable-sim: lease expired (no announcement)");
  // Two leases expired at once (a stall of the station can expire a live peer's with a dead one's): both named.
  q[kToolPeer].lost = true;
  q[kToolPeer].lost_detail = "lease expired (no announcement)";
  EXPECT_EQ(check_recording(a, 100, recording(q, false)).error,
            "lost tandem-tool-uav: lease expired (no announcement); lost tandem-cable-sim: lease expired (no announcement)");
}

TEST(CheckRecording, AReportThatTheStationWasLostIsNotTheCause) {
  // The cable simulator was killed; sending to its port stalled this station's event thread for a lease, so the
  // base took the station for lost, stopped and left. Its report says the station went silent, not what ended the
  // run: the cause, whose lease expiry this station sees once its thread runs again, is named first.
  StepAssembler a({100, false, 1});
  Peers p = peers(PeerRunState::kStart);
  p[kBasePeer].last->state = PeerRunState::kAbort;
  p[kBasePeer].last->message = "tandem-ground-station: lease expired (no announcement)";
  RecordingObservation o = recording(p, false);
  o.left_grace_s = 1.0;
  EXPECT_FALSE(check_recording(a, 100, o).over);  // not yet: the base has not even left
  o.peers[kBasePeer].lost = o.peers[kBasePeer].left = true;
  o.peers[kBasePeer].lost_detail = "left the domain";
  o.peers[kBasePeer].lost_for_s = 0.3;
  EXPECT_FALSE(check_recording(a, 100, o).over);  // within the grace
  o.peers[kCablePeer].lost = true;
  o.peers[kCablePeer].lost_detail = "lease expired (no announcement)";
  EXPECT_EQ(check_recording(a, 100, o).error, "lost tandem-cable-sim: lease expired (no announcement)");
  // Without a cause within the grace, the base's report is the run's.
  o.peers[kCablePeer].lost = false;
  o.peers[kBasePeer].lost_for_s = 1.0;
  EXPECT_EQ(check_recording(a, 100, o).error,
            "tandem-base-uav stopped: tandem-ground-station: lease expired (no announcement)");
  // A report that names another peer is named at once, as before.
  o.peers[kBasePeer].lost_for_s = 0.0;
  o.peers[kBasePeer].last->message = "tandem-cable-sim: lease expired (no announcement)";
  EXPECT_EQ(check_recording(a, 100, o).error, "tandem-base-uav stopped: tandem-cable-sim: lease expired (no announcement)");
  // In real time every report is named at once (a lost peer alone does not end such a run).
  Peers r = peers(PeerRunState::kRunning, "realtime");
  r[kToolPeer].last->state = PeerRunState::kAbort;
  r[kToolPeer].last->message = "tandem-ground-station: lease expired (no announcement)";
  EXPECT_EQ(check_recording(a, 100, recording(r, true)).error,
            "tandem-tool-uav stopped: tandem-ground-station: lease expired (no announcement)");
}

TEST(CheckRecording, RealTimeEndsOnceNobodyIsLeftToStepIt) {
  StepAssembler a({100, true, 2});
  Peers p = peers(PeerRunState::kDone, "realtime");
  p[kCablePeer].last->state = PeerRunState::kRunning;
  p[kCablePeer].lost = true;
  EXPECT_TRUE(peers_finished(p));
  RecordingVerdict v = check_recording(a, 100, recording(p, true));
  EXPECT_TRUE(v.over);
  EXPECT_EQ(v.error, "every participant is gone or done at step 0 of 100");
  // While parts of steps are held, the release writes them first.
  const core::StepRecord r = step_samples(3);
  a.file_base(r.base);
  EXPECT_FALSE(check_recording(a, 100, recording(p, true)).over);
}

TEST(CheckRecording, AnAbortedPeerIsNamedBeforeALostOne) {
  StepAssembler a({100, false, 1});
  Peers p = peers(PeerRunState::kStart);
  p[kBasePeer].lost = true;
  p[kBasePeer].lost_detail = "lease expired";
  p[kCablePeer].last->state = PeerRunState::kAbort;
  p[kCablePeer].last->message = "cable: taut at step 812";
  EXPECT_EQ(check_recording(a, 100, recording(p, false)).error, "tandem-cable-sim stopped: cable: taut at step 812");
}

TEST(CheckRecording, OperatorStopInterruptionAndTheStallBackstop) {
  StepAssembler a({100, false, 1});
  a.file_base(step_samples(0).base);
  RecordingObservation o = recording(peers(PeerRunState::kStart), false);
  EXPECT_FALSE(check_recording(a, 100, o).over);
  o.peer_timeout_s = 2.0;
  o.since_progress_s = 3.0;  // peer timeout + 1 s: not yet past it
  EXPECT_FALSE(check_recording(a, 100, o).over);
  o.since_progress_s = 3.001;
  RecordingVerdict v = check_recording(a, 100, o);
  EXPECT_TRUE(v.over);
  EXPECT_EQ(v.error,
            "no progress for 3.000000 s at step 0: missing VehicleState from tandem-tool-uav, CableState from "
            "tandem-cable-sim, ToolTelemetry from tandem-tool-uav");
  o.interrupted = true;
  EXPECT_EQ(check_recording(a, 100, o).error, "interrupted at step 0");
  o.stop_requested = true;
  v = check_recording(a, 100, o);
  EXPECT_TRUE(v.over);
  EXPECT_TRUE(v.operator_stop);
  EXPECT_EQ(v.error, "");
}

// ---- after the run ----

TEST(ReportsIn, WaitsForEveryPeerThatMayStillReport) {
  Peers p = peers(PeerRunState::kDone);
  EXPECT_TRUE(reports_in(p));
  p[kBasePeer].last->state = PeerRunState::kRunning;
  EXPECT_FALSE(reports_in(p));
  p[kBasePeer].lost = true;  // gone: it will not report
  EXPECT_TRUE(reports_in(p));
  p[kToolPeer].last->state = PeerRunState::kAbort;
  p[kCablePeer].last.reset();  // never announced itself
  EXPECT_TRUE(reports_in(p));
}

}  // namespace
}  // namespace tandem::ground_station
