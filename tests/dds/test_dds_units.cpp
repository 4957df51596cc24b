// Pure parts of the DDS layer: IDL <-> core conversions (bit-exact), validators, the lockstep step ring and
// the ground station's command parser. No participant is created.
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>

#include <gtest/gtest.h>

#include "commands.hpp"
#include "tandem/dds/convert.hpp"
#include "tandem/dds/lockstep.hpp"
#include "tandem/dds/node.hpp"
#include "tandem/dds/qos.hpp"
#include "tandem/dds/validate.hpp"

namespace td = tandem::dds;
namespace core = tandem::core;
namespace gs = tandem::ground_station;

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

core::VehicleSample vehicle(std::int64_t k, core::VehicleId id = core::VehicleId::kTool) {
  core::VehicleSample s;
  s.step = k;
  s.t_s = static_cast<double>(k) * 0.001;
  s.vehicle = id;
  s.p_m = core::Vec2(5.0 + 1e-17 * static_cast<double>(k), -0.1);
  s.v_mps = core::Vec2(0.1, std::nextafter(0.2, 1.0));
  s.beta_rad = -1.0 / 3.0;
  s.omega_radps = 1e-300;
  return s;
}

}  // namespace

TEST(PeerState, APeerThatLeftStaysOneThatLeft) {
  // Seen after a kill: this participant's event thread stalled, the peer meanwhile ended on its own and left, and the
  // lease expiry of the participant it had deleted was reported afterwards. It was alive when it left: the late
  // expiry must not turn it into the crashed one.
  using clock = std::chrono::steady_clock;
  const clock::time_point t0 = clock::now(), t1 = t0 + std::chrono::seconds(1);
  td::PeerState p;
  p.gone(td::PeerEvent::kLeft, "left the domain", t0);
  p.gone(td::PeerEvent::kLost, "lease expired (no announcement)", t1);
  EXPECT_TRUE(p.lost);
  EXPECT_TRUE(p.left);
  EXPECT_EQ(p.lost_detail, "left the domain");
  EXPECT_EQ(p.lost_at, t0);
  // The other order is a crash that was noticed first, then the departure of a participant that is gone anyway.
  td::PeerState q;
  q.gone(td::PeerEvent::kLost, "lease expired (no announcement)", t0);
  EXPECT_TRUE(q.lost);
  EXPECT_FALSE(q.left);
  q.gone(td::PeerEvent::kLeft, "left the domain", t1);
  EXPECT_TRUE(q.left);
}

TEST(Convert, VehicleStateRoundTripIsBitExact) {
  const core::VehicleSample in = vehicle(1234, core::VehicleId::kBase);
  tandem::msg::VehicleState m;
  td::to_msg(in, m);
  EXPECT_EQ(m.vehicle_id(), 0);
  const core::VehicleSample out = td::from_msg(m);
  EXPECT_EQ(out.step, in.step);
  EXPECT_EQ(out.vehicle, in.vehicle);
  for (int i = 0; i < 2; ++i) {
    EXPECT_TRUE(same_bits(out.p_m[i], in.p_m[i]));
    EXPECT_TRUE(same_bits(out.v_mps[i], in.v_mps[i]));
  }
  EXPECT_TRUE(same_bits(out.beta_rad, in.beta_rad));
  EXPECT_TRUE(same_bits(out.omega_radps, in.omega_radps));
  EXPECT_TRUE(same_bits(out.t_s, in.t_s));
}

TEST(Convert, CableStateKeepsNodesAndStatus) {
  core::CableSample in;
  in.step = 7;
  in.t_s = 0.007;
  in.force_on_base_n = core::Vec2(9.6, -40.1);
  in.force_on_tool_n = core::Vec2(-9.6, -8.9);
  in.status = core::CableStatus::kTaut;
  for (int i = 0; i < 11; ++i) in.nodes_m.emplace_back(0.5 * i, -0.1 * i * i);
  tandem::msg::CableState m;
  td::to_msg(in, m);
  core::CableSample out;
  td::from_msg(m, out);
  EXPECT_EQ(out.status, core::CableStatus::kTaut);
  ASSERT_EQ(out.nodes_m.size(), in.nodes_m.size());
  for (std::size_t i = 0; i < in.nodes_m.size(); ++i) EXPECT_EQ(out.nodes_m[i], in.nodes_m[i]);
  EXPECT_EQ(out.force_on_tool_n, in.force_on_tool_n);
}

TEST(Convert, DisturbanceCommandRejectsUnknownKindAndTarget) {
  tandem::msg::DisturbanceCommand m;
  m.command_id(3);
  m.axis(1);
  m.kind(tandem::msg::DISTURBANCE_SINUSOID);
  m.amplitude(0.2);
  core::DisturbanceCommand c;
  std::string why;
  ASSERT_TRUE(td::from_msg(m, c, &why)) << why;
  EXPECT_EQ(c.disturbance.kind, core::DisturbanceKind::kSinusoid);
  m.kind(static_cast<tandem::msg::DisturbanceKindCode>(7));
  EXPECT_FALSE(td::from_msg(m, c, &why));
  EXPECT_NE(why.find("kind = 7"), std::string::npos) << why;
  m.kind(tandem::msg::DISTURBANCE_OFF);
  m.target_vehicle_id(4);
  EXPECT_FALSE(td::from_msg(m, c, &why));
  EXPECT_NE(why.find("target_vehicle_id = 4"), std::string::npos) << why;
}

TEST(Validate, VehicleSampleChecks) {
  td::SampleLimits lim;
  EXPECT_EQ(td::check(vehicle(10), core::VehicleId::kTool, lim), td::Verdict::kOk);
  EXPECT_EQ(td::check(vehicle(10), core::VehicleId::kBase, lim), td::Verdict::kBadId);
  auto s = vehicle(10);
  s.p_m.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(td::check(s, core::VehicleId::kTool, lim), td::Verdict::kNonFinite);
  s = vehicle(10);
  s.v_mps.y() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(td::check(s, core::VehicleId::kTool, lim), td::Verdict::kNonFinite);
  s = vehicle(10);
  s.p_m.y() = 1e6;
  EXPECT_EQ(td::check(s, core::VehicleId::kTool, lim), td::Verdict::kOutOfRange);
  s = vehicle(10);
  s.t_s = 0.5;  // step 10 is t = 0.01 s
  EXPECT_EQ(td::check(s, core::VehicleId::kTool, lim), td::Verdict::kBadTime);
  s = vehicle(-1);
  EXPECT_EQ(td::check(s, core::VehicleId::kTool, lim), td::Verdict::kBadTime);
}

TEST(Validate, CommandsGetReasons) {
  td::SampleLimits lim;
  core::TrajectoryCommand t;
  t.command_id = 1;
  EXPECT_EQ(td::check(t, lim), "no waypoint given");
  t.waypoints.push_back({core::Vec2(1, 2), 0.0});
  EXPECT_NE(td::check(t, lim).find("duration_s"), std::string::npos);
  t.waypoints[0] = {core::Vec2(std::nan(""), 2), 1.0};
  EXPECT_NE(td::check(t, lim).find("waypoints[0].position_m[0] = nan: must be finite"), std::string::npos);
  t.waypoints[0] = {core::Vec2(1, 2), 1.0};
  EXPECT_EQ(td::check(t, lim), "");
  core::DisturbanceCommand d;
  d.command_id = 2;
  d.disturbance.amplitude = std::numeric_limits<double>::infinity();
  EXPECT_EQ(td::check(d, lim), "disturbance.x.amplitude_m = inf: must be finite");
}

TEST(Convert, TrajectoryCommand3KeepsEachYawAndItsAbsence) {
  core::TrajectoryCommand3 c;
  c.command_id = 7;
  c.waypoints = {{core::Waypoint3{core::Vec3(6.0, 1.0, 1.0 / 3.0), 1.5}, 0.4},
                 {core::Waypoint3{core::Vec3(0.1, -0.2, 3.0), 2.0}, std::nullopt}};
  tandem::msg::TrajectoryCommand3 m;
  td::to_msg(c, m);
  core::TrajectoryCommand3 back = td::from_msg(m);
  EXPECT_EQ(back.command_id, 7u);
  EXPECT_FALSE(back.hold);
  ASSERT_EQ(back.waypoints.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(back.waypoints[i].waypoint.p_m, c.waypoints[i].waypoint.p_m) << i;
    EXPECT_EQ(back.waypoints[i].waypoint.duration_s, c.waypoints[i].waypoint.duration_s) << i;
  }
  EXPECT_EQ(back.waypoints[0].yaw_rad, std::optional<double>(0.4));
  EXPECT_FALSE(back.waypoints[1].yaw_rad.has_value());
  // The message object is reused by a writer: a hold leaves no waypoint of the previous command in it.
  c.hold = true;
  c.waypoints.clear();
  td::to_msg(c, m);
  back = td::from_msg(m);
  EXPECT_TRUE(back.hold);
  EXPECT_TRUE(back.waypoints.empty());
}

TEST(Validate, Commands3GetTheCoresReasons) {
  td::SampleLimits lim;
  core::TrajectoryCommand3 t;
  t.command_id = 1;
  EXPECT_EQ(td::check(t, lim), "no waypoint given");
  t.waypoints.push_back({core::Waypoint3{core::Vec3(1, 2, std::nan("")), 1.0}, std::nullopt});
  EXPECT_EQ(td::check(t, lim), "waypoints[0].position_m[2] = nan: must be finite");
  t.waypoints[0] = {core::Waypoint3{core::Vec3(1, 2, 3), 1.0}, -2000.0};
  EXPECT_EQ(td::check(t, lim), "waypoints[0].yaw_rad = -2000: |yaw| must be <= 1000 rad");
  t.waypoints[0].yaw_rad = 3.0;
  EXPECT_EQ(td::check(t, lim), "");
}

TEST(StepRing, NewDuplicateStaleAhead) {
  td::StepRing<core::VehicleSample, 4> ring;
  EXPECT_EQ(ring.put(vehicle(0)), td::PutResult::kNew);
  EXPECT_EQ(ring.put(vehicle(0)), td::PutResult::kDuplicate);
  EXPECT_EQ(ring.put(vehicle(3)), td::PutResult::kNew);
  EXPECT_EQ(ring.put(vehicle(4)), td::PutResult::kAhead);
  EXPECT_TRUE(ring.has(0));
  ring.set_floor(1);
  EXPECT_FALSE(ring.has(0));
  EXPECT_EQ(ring.put(vehicle(0)), td::PutResult::kStale);
  EXPECT_EQ(ring.put(vehicle(4)), td::PutResult::kNew);
  EXPECT_EQ(ring.find(4)->step, 4);
}

TEST(StepRing, KeepFollowsTheNewestOutput) {
  td::StepRing<core::VehicleSample, 4> out;
  for (int k = 0; k < 10; ++k) out.keep(vehicle(k));
  EXPECT_TRUE(out.has(9));
  EXPECT_TRUE(out.has(6));
  EXPECT_FALSE(out.has(5));
}

// The resends of one whole wait, as wait_step schedules them: the first after the resend interval, then doubling up
// to resend_ceiling(limit).
int resends_within(double limit_s) {
  using D = std::chrono::duration<double>;
  const D ceiling = tandem::dds::resend_ceiling(D(limit_s));
  D every(0.002), at(0.002);
  int n = 0;
  for (; at.count() < limit_s; at += every = tandem::dds::next_resend_interval(every, ceiling)) ++n;
  return n;
}

TEST(Resends, AWholeWaitNeverEvictsWhatTheRecorderMayStillRepair) {
  using tandem::dds::kRecorderProgressEvery;
  using tandem::dds::kRecorderWindowSteps;
  using tandem::dds::kStepHistorySamples;
  // The default peer timeout keeps the 20 ms ceiling; longer ones (--peer-timeout-s, the sanitized tests' 24 s,
  // the bound 3600 s) stretch it, so that the count of one wait stays the same.
  EXPECT_DOUBLE_EQ(tandem::dds::resend_ceiling(std::chrono::duration<double>(2.0)).count(), 0.02);
  EXPECT_DOUBLE_EQ(tandem::dds::resend_ceiling(std::chrono::duration<double>(24.0)).count(), 0.24);
  for (const double limit_s : {0.5, 2.0, 8.0, 24.0, 600.0, 3600.0}) {
    const int n = resends_within(limit_s);
    EXPECT_LE(n, 120) << limit_s;
    // The cable resends two samples each time; the vehicles run at most a window and a progress report ahead of
    // the recording; half the history stays for the resends of the ordinary short waits.
    EXPECT_LT(2 * n + kRecorderWindowSteps + kRecorderProgressEvery, kStepHistorySamples / 2) << limit_s;
  }
}

TEST(Commands, ParsesEveryForm) {
  auto r = gs::parse_command("waypoint 7 2 5 8 1 2.5");
  ASSERT_TRUE(r.command) << r.error;
  const auto& t = std::get<core::TrajectoryCommand>(*r.command);
  ASSERT_EQ(t.waypoints.size(), 2u);
  EXPECT_EQ(t.waypoints[1].p_m, core::Vec2(8, 1));
  EXPECT_EQ(t.waypoints[1].duration_s, 2.5);
  r = gs::parse_command("hold");
  EXPECT_TRUE(std::get<core::TrajectoryCommand>(*r.command).hold);
  r = gs::parse_command("disturb y sin 0.3 6.28 0.5 2.0");
  auto d = std::get<gs::DisturbanceRequest>(*r.command);
  EXPECT_EQ(d.cmd.axis, 1);
  EXPECT_EQ(d.cmd.disturbance.kind, core::DisturbanceKind::kSinusoid);
  EXPECT_EQ(d.cmd.disturbance.angular_frequency_radps, 6.28);
  EXPECT_TRUE(d.start_given);
  EXPECT_EQ(d.cmd.disturbance.start_s, 2.0);
  r = gs::parse_command("disturb x step -0.2");
  d = std::get<gs::DisturbanceRequest>(*r.command);
  EXPECT_EQ(d.cmd.disturbance.kind, core::DisturbanceKind::kStep);
  EXPECT_FALSE(d.start_given);
  r = gs::parse_command("disturb x off");
  EXPECT_EQ(std::get<gs::DisturbanceRequest>(*r.command).cmd.disturbance.kind, core::DisturbanceKind::kOff);
  EXPECT_TRUE(std::holds_alternative<gs::StopCommand>(*gs::parse_command("stop").command));
  EXPECT_FALSE(gs::parse_command("   # only a comment").command);
  EXPECT_TRUE(gs::parse_command("").error.empty());
}

TEST(Commands, ErrorsNameTheProblem) {
  EXPECT_EQ(gs::parse_command("waypoint 1 two 3").error, "waypoint: Y = 'two' is not a finite number");
  EXPECT_EQ(gs::parse_command("waypoint 1 2").error, "waypoint: expected X Y DURATION [X Y DURATION ...]");
  EXPECT_EQ(gs::parse_command("waypoint 1 2 -1").error, "waypoint: waypoints[0].duration_s = -1: must be > 0 and finite");
  EXPECT_EQ(gs::parse_command("waypoint 1 2 nan").error, "waypoint: DURATION = 'nan' is not a finite number");
  EXPECT_EQ(gs::parse_command("disturb z sin 1 1 0").error,
            "disturb: AXIS = 'z': a dimension: 2 run's base has the axes x and y only");
  EXPECT_EQ(gs::parse_command("disturb w sin 1 1 0").error, "disturb: AXIS = 'w': must be x or y");
  EXPECT_EQ(gs::parse_command("disturb x wobble").error, "disturb: KIND = 'wobble': must be sin, step or off");
  EXPECT_EQ(gs::parse_command("disturb x sin 1 1").error, "disturb: missing PHASE_RAD");
  EXPECT_EQ(gs::parse_command("disturb x step 1 2 3").error, "disturb: too many arguments");
  EXPECT_EQ(gs::parse_command("fly away").error, "fly: unknown command (try 'help')");
  EXPECT_EQ(gs::parse_command("stop now").error, "stop: takes no argument");
}

TEST(Commands, ParsesThe3dForms) {
  // A dimension: 3 run: one waypoint a line, X Y Z DURATION and an optional YAW; hold is a TrajectoryCommand3.
  auto r = gs::parse_command("waypoint 6 1 1 1.5 0.4", {}, 3);
  ASSERT_TRUE(r.command) << r.error;
  const auto& t = std::get<core::TrajectoryCommand3>(*r.command);
  ASSERT_EQ(t.waypoints.size(), 1u);
  EXPECT_EQ(t.waypoints[0].waypoint.p_m, core::Vec3(6, 1, 1));
  EXPECT_EQ(t.waypoints[0].waypoint.duration_s, 1.5);
  EXPECT_EQ(t.waypoints[0].yaw_rad, std::optional<double>(0.4));
  EXPECT_EQ(gs::describe(*r.command), "waypoint (6, 1, 1) in 1.5 s, yaw 0.4 rad");
  r = gs::parse_command("waypoint 6 1 1 1.5", {}, 3);
  ASSERT_TRUE(r.command) << r.error;
  EXPECT_FALSE(std::get<core::TrajectoryCommand3>(*r.command).waypoints[0].yaw_rad.has_value());
  EXPECT_TRUE(std::get<core::TrajectoryCommand3>(*gs::parse_command("hold", {}, 3).command).hold);
  EXPECT_EQ(gs::parse_command("waypoint 6 1 1", {}, 3).error, "waypoint: expected X Y Z DURATION [YAW]");
  EXPECT_EQ(gs::parse_command("waypoint 6 1 1 1 0 2 2 2", {}, 3).error, "waypoint: expected X Y Z DURATION [YAW]");
  EXPECT_EQ(gs::parse_command("waypoint 6 1 z 1", {}, 3).error, "waypoint: Z = 'z' is not a finite number");
  EXPECT_EQ(gs::parse_command("waypoint 6 1 1 1 north", {}, 3).error, "waypoint: YAW = 'north' is not a finite number");
  EXPECT_EQ(gs::parse_command("waypoint 6 1 1 1 1e4", {}, 3).error,
            "waypoint: waypoints[0].yaw_rad = 10000: |yaw| must be <= 1000 rad");
  EXPECT_EQ(gs::parse_command("waypoint 6 1 2e4 1", {}, 3).error,
            "waypoint: waypoints[0].position_m[2] = 20000: |x| must be <= 10000 m");
  // The planar forms are unchanged.
  EXPECT_TRUE(std::holds_alternative<core::TrajectoryCommand>(*gs::parse_command("waypoint 6 1 1").command));
}

TEST(Commands, DisturbTakesTheAxesOfTheRunsDimension) {
  // The one parser: x, y planar; x, y, z in 3-D; each axis's values under the same limits, named by its key.
  core::CommandLimits lim3;  // paper3d.yaml's: a kinematic base under a 10 m cable
  lim3.dimension = 3;
  auto r = gs::parse_command("disturb z sin 0.05 2 0.5 1.5", lim3, 3);
  ASSERT_TRUE(r.command) << r.error;
  const auto d = std::get<gs::DisturbanceRequest>(*r.command);
  EXPECT_EQ(d.cmd.axis, 2);
  EXPECT_EQ(d.cmd.disturbance.kind, core::DisturbanceKind::kSinusoid);
  EXPECT_EQ(d.cmd.disturbance.amplitude, 0.05);
  EXPECT_EQ(d.cmd.disturbance.angular_frequency_radps, 2.0);
  EXPECT_EQ(d.cmd.disturbance.phase_rad, 0.5);
  EXPECT_EQ(d.cmd.disturbance.start_s, 1.5);
  EXPECT_EQ(gs::describe(*r.command), "disturb z sinusoid A=0.05 w=2 rad/s phi=0.5 from t=1.5 s");
  // The station sends what the base then checks: command_id given when sent, the axis one of the run's.
  core::DisturbanceCommand sent = d.cmd;
  sent.command_id = 1;
  EXPECT_EQ(core::check_command(sent, lim3), "");
  EXPECT_EQ(core::check_command(sent, core::CommandLimits{}),
            "axis = 2: must be 0 (x) or 1 (y) in a dimension: 2 run (2 is z, a dimension: 3 axis)");
  sent.axis = 3;
  EXPECT_EQ(core::check_command(sent, lim3), "axis = 3: must be 0 (x), 1 (y) or 2 (z)");
  EXPECT_EQ(std::get<gs::DisturbanceRequest>(*gs::parse_command("disturb x off", lim3, 3).command).cmd.axis, 0);
  EXPECT_EQ(std::get<gs::DisturbanceRequest>(*gs::parse_command("disturb y step 0.1", lim3, 3).command).cmd.axis, 1);
  EXPECT_EQ(gs::parse_command("disturb z step 20", lim3, 3).error,
            "disturb: disturbance.z.amplitude_m = 20: |A| must be < cable.length_m = 10 m (peak displacement)");
  EXPECT_EQ(gs::parse_command("disturb w step 0.1", lim3, 3).error, "disturb: AXIS = 'w': must be x, y or z");
  EXPECT_EQ(gs::parse_command("disturb", lim3, 3).error, "disturb: expected AXIS (x|y|z) and KIND (sin|step|off)");
  // In a planar run z names itself and the run's dimension.
  EXPECT_EQ(gs::parse_command("disturb z step 0.1").error,
            "disturb: AXIS = 'z': a dimension: 2 run's base has the axes x and y only");
  EXPECT_EQ(gs::parse_command("disturb").error, "disturb: expected AXIS (x|y) and KIND (sin|step|off)");
}

// A restarted participant must not take the ports a killed one left in shared memory.
TEST(ParticipantId, SkipsGenerationsWhosePortsHaveSegments) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("tandem-pid-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                                                     "-" + std::to_string(reinterpret_cast<std::uintptr_t>(&dir)));
  fs::create_directories(dir);
  const int domain = 72;
  auto port_file = [&](int port) { std::ofstream(dir / ("fastrtps_port" + std::to_string(port))) << ""; };
  // Nothing in /dev/shm: the role's own slot.
  EXPECT_EQ(tandem::dds::choose_participant_id(domain, 0, dir.string()), 0);
  EXPECT_EQ(tandem::dds::choose_participant_id(domain, 3, dir.string()), 3);
  // A dead ground station (slot 0, id 0) left its user unicast port 7400 + 250 * 72 + 11: next generation, id 4.
  port_file(7400 + 250 * domain + 11);
  EXPECT_EQ(tandem::dds::choose_participant_id(domain, 0, dir.string()), 4);
  // ... and the one restarted after it left its metatraffic port (10 + 2 * 4): id 8. Other slots are unaffected.
  port_file(7400 + 250 * domain + 10 + 2 * 4);
  EXPECT_EQ(tandem::dds::choose_participant_id(domain, 0, dir.string()), 8);
  EXPECT_EQ(tandem::dds::choose_participant_id(domain, 1, dir.string()), 1);
  // Another domain's ports do not count.
  EXPECT_EQ(tandem::dds::choose_participant_id(domain + 1, 0, dir.string()), 0);
  fs::remove_all(dir);
}
