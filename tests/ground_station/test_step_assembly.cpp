// The ground station's step assembly and stream alarms, without DDS: samples filed by step in any order,
// released in step order; real time, a stopped stream's steps released with what arrived after the settle
// margin, the alarm raised at the right step and cleared when the stream is back.
#include <gtest/gtest.h>

#include <array>
#include <string>
#include <vector>

#include "station_samples.hpp"
#include "tandem/ground_station/step_assembly.hpp"
#include "tandem/ground_station/stream_alarms.hpp"

namespace tandem::ground_station {
namespace {

using test::step_samples;

/// Files all four parts of step k, the base first.
std::vector<Filed> file_all(StepAssembler& a, std::int64_t k) {
  const core::StepRecord r = step_samples(k);
  return {a.file_base(r.base), a.file_tool(r.tool), a.file_cable(r.cable), a.file_telemetry(r.telemetry)};
}

std::vector<std::int64_t> steps_of(const std::vector<io::PartialRecord>& rows) {
  std::vector<std::int64_t> out;
  for (const auto& r : rows) out.push_back(r.tool ? r.tool->step : r.base ? r.base->step : r.cable->step);
  return out;
}

bool whole(const io::PartialRecord& r) { return r.tool && r.base && r.cable && r.telemetry; }

TEST(StepAssembly, MarginsAreWholePeriodsAndAtLeastOne) {
  EXPECT_EQ(margin_steps(0.05, 0.001), 50);
  EXPECT_EQ(margin_steps(2.0 * 0.05, 0.001), 100);
  EXPECT_EQ(margin_steps(0.0001, 0.001), 1);
}

TEST(StepAssembly, InOrderEachStepReleasedOnceComplete) {
  StepAssembler a({10, false, 1});
  const core::StepRecord r = step_samples(0);
  EXPECT_EQ(a.file_base(r.base), Filed::kStored);
  EXPECT_EQ(a.file_tool(r.tool), Filed::kStored);
  EXPECT_EQ(a.file_cable(r.cable), Filed::kStored);
  EXPECT_TRUE(a.release(false).empty());  // telemetry still missing
  EXPECT_EQ(a.missing_for(0), "ToolTelemetry from tandem-tool-uav");
  EXPECT_EQ(a.file_telemetry(r.telemetry), Filed::kCompletesNext);
  const auto rows = a.release(false);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_TRUE(whole(rows[0]));
  EXPECT_EQ(rows[0].cable->nodes_m.size(), 3u);
  EXPECT_EQ(a.next(), 1);
  EXPECT_DOUBLE_EQ(a.latest_t_s(), 0.0);
  file_all(a, 1);
  EXPECT_EQ(steps_of(a.release(false)), (std::vector<std::int64_t>{1}));
  EXPECT_DOUBLE_EQ(a.latest_t_s(), 0.001);
  EXPECT_FALSE(a.holding());
  EXPECT_EQ(a.steps_missing(), 0);
}

TEST(StepAssembly, OutOfOrderReleasedInStepOrder) {
  StepAssembler a({10, false, 1});
  // Steps 2 and 1 complete before step 0: nothing can go before step 0.
  for (Filed f : file_all(a, 2)) EXPECT_NE(f, Filed::kCompletesNext);
  file_all(a, 1);
  EXPECT_TRUE(a.release(false).empty());
  EXPECT_EQ(a.missing_for(0),
            "VehicleState from tandem-base-uav, VehicleState from tandem-tool-uav, CableState from tandem-cable-sim, "
            "ToolTelemetry from tandem-tool-uav");
  const core::StepRecord r = step_samples(0);
  a.file_telemetry(r.telemetry);
  a.file_cable(r.cable);
  a.file_tool(r.tool);
  EXPECT_EQ(a.file_base(r.base), Filed::kCompletesNext);
  const auto rows = a.release(false);
  EXPECT_EQ(steps_of(rows), (std::vector<std::int64_t>{0, 1, 2}));
  for (const auto& row : rows) EXPECT_TRUE(whole(row));
  EXPECT_EQ(a.next(), 3);
  EXPECT_EQ(a.newest(), 2);
}

TEST(StepAssembly, DuplicatesAndSamplesBeyondTheRunAreRefused) {
  StepAssembler a({3, false, 1});
  const core::StepRecord r0 = step_samples(0);
  EXPECT_EQ(a.file_cable(r0.cable), Filed::kStored);
  EXPECT_EQ(a.file_cable(r0.cable), Filed::kDuplicate);  // held already: a resend
  file_all(a, 0);
  ASSERT_EQ(a.release(false).size(), 1u);
  for (Filed f : file_all(a, 0)) EXPECT_EQ(f, Filed::kDuplicate);  // released already
  for (Filed f : file_all(a, 3)) EXPECT_EQ(f, Filed::kAhead);     // the run has steps 0..2
  EXPECT_EQ(a.newest(), 3);  // still seen: an ahead sample is a sign of life
  EXPECT_TRUE(a.release(false).empty());
  EXPECT_EQ(a.next(), 1);
}

TEST(StepAssembly, LockstepNeverReleasesAnIncompleteStep) {
  StepAssembler a({1000, false, 2});
  const core::StepRecord r0 = step_samples(0);
  a.file_base(r0.base);
  a.file_tool(r0.tool);
  a.file_telemetry(r0.telemetry);
  for (std::int64_t k = 1; k < 50; ++k) file_all(a, k);
  EXPECT_TRUE(a.release(false).empty());
  EXPECT_TRUE(a.release(true).empty());
  EXPECT_EQ(a.next(), 0);
}

TEST(StepAssembly, RealTimeGapReleasedWithEmptyColumnsAfterTheMargin) {
  const std::int64_t settle = 4;
  StepAssembler a({100, true, settle});
  for (std::int64_t k = 0; k < 5; ++k) file_all(a, k);
  EXPECT_EQ(a.release(false).size(), 5u);
  // The cable simulator stops after step 4: steps 5.. have three parts.
  auto without_cable = [&](std::int64_t k) {
    const core::StepRecord r = step_samples(k);
    a.file_base(r.base);
    a.file_tool(r.tool);
    core::ToolTelemetry t = r.telemetry;
    t.cable_estimated = true;
    a.file_telemetry(t);
  };
  for (std::int64_t k = 5; k <= 5 + settle; ++k) without_cable(k);
  // Newest 9 = 5 + settle: step 5 is not yet settle steps behind.
  EXPECT_TRUE(a.release(false).empty());
  EXPECT_EQ(a.missing_for(5), "CableState from tandem-cable-sim");
  without_cable(10);
  auto rows = a.release(false);
  ASSERT_EQ(steps_of(rows), (std::vector<std::int64_t>{5}));
  EXPECT_TRUE(rows[0].tool && rows[0].base && rows[0].telemetry);
  EXPECT_FALSE(rows[0].cable);  // its columns stay empty
  for (std::int64_t k = 11; k < 20; ++k) without_cable(k);
  rows = a.release(false);
  // Newest 19: every step up to 14 is settle steps behind it.
  EXPECT_EQ(steps_of(rows), (std::vector<std::int64_t>{6, 7, 8, 9, 10, 11, 12, 13, 14}));
  for (const auto& row : rows) EXPECT_FALSE(row.cable);
  EXPECT_EQ(a.estimated_steps(), 10);
  EXPECT_EQ(a.steps_missing(), 0);  // something of every step arrived
  const auto last = a.last_steps();
  EXPECT_EQ(last[kCableState], 4);
  EXPECT_EQ(last[kBaseState], 19);
}

TEST(StepAssembly, RealTimeStepsNobodySentAreSkippedAndCountedMissing) {
  StepAssembler a({100, true, 3});
  a.continue_from(10);  // a rejoin: rows 0..9 on disk
  EXPECT_EQ(a.next(), 10);
  for (std::int64_t k = 25; k < 30; ++k) file_all(a, k);  // joined late: 10..24 never arrive
  // Steps 25..29 complete, but 10..24 must go first: skipped as missing once the margin is past.
  const auto rows = a.release(false);
  EXPECT_EQ(steps_of(rows), (std::vector<std::int64_t>{25, 26, 27, 28, 29}));
  EXPECT_EQ(a.steps_missing(), 15);
  EXPECT_EQ(a.next(), 30);
}

TEST(StepAssembly, RealTimeEverythingHeldReleasedOnceNoPeerIsLeft) {
  StepAssembler a({20, true, 100});
  for (std::int64_t k = 0; k < 3; ++k) file_all(a, k);
  const core::StepRecord r3 = step_samples(3);
  a.file_base(r3.base);  // the last sample anyone sent
  EXPECT_EQ(a.release(false).size(), 3u);
  EXPECT_TRUE(a.holding());
  const auto rows = a.release(true);  // every peer done or lost
  ASSERT_EQ(steps_of(rows), (std::vector<std::int64_t>{3}));
  EXPECT_TRUE(rows[0].base);
  EXPECT_FALSE(rows[0].tool);
  EXPECT_FALSE(a.holding());
  EXPECT_EQ(a.next(), 20);  // nothing more will come: the rest is missing
  EXPECT_EQ(a.steps_missing(), 16);
}

// ---- alarms ----

std::array<std::int64_t, kStreams> steps(std::int64_t base, std::int64_t tool, std::int64_t cable, std::int64_t tel) {
  return {base, tool, cable, tel};
}
const std::array<StreamLoss, kStreams> kNoLoss{};

TEST(StreamAlarms, RaisedOnceThePeersAreMoreThanTheMarginAheadAndClearedWhenBack) {
  StreamAlarms al(50);
  EXPECT_TRUE(al.update(100, steps(100, 100, 100, 100), kNoLoss).empty());
  // The cable stopped at step 2011: 50 steps behind is still fresh, 51 is not.
  EXPECT_TRUE(al.update(2061, steps(2061, 2061, 2011, 2061), kNoLoss).empty());
  auto ch = al.update(2062, steps(2062, 2062, 2011, 2062), kNoLoss);
  ASSERT_EQ(ch.size(), 1u);
  EXPECT_TRUE(ch[0].raised);
  EXPECT_EQ(ch[0].stream, kCableState);
  EXPECT_EQ(ch[0].step, 2062);
  EXPECT_EQ(ch[0].text,
            "ALARM at step 2062: no CableState from tandem-cable-sim since step 2011; the tool flies on its catenary "
            "estimate");
  EXPECT_TRUE(al.update(2500, steps(2500, 2500, 2011, 2500), kNoLoss).empty());  // raised once
  ch = al.update(2600, steps(2600, 2600, 2599, 2600), kNoLoss);
  ASSERT_EQ(ch.size(), 1u);
  EXPECT_FALSE(ch[0].raised);
  EXPECT_EQ(ch[0].text, "alarm cleared at step 2600: CableState from tandem-cable-sim again");
  ASSERT_EQ(al.alarms().size(), 1u);
  EXPECT_EQ(al.alarms()[0].raised_at_step, 2062);
  EXPECT_EQ(al.alarms()[0].cleared_at_step, 2600);

  const nlohmann::json j = al.to_json(0.001);
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(j[0]["stream"], "CableState from tandem-cable-sim");
  EXPECT_EQ(j[0]["participant"], "tandem-cable-sim");
  EXPECT_EQ(j[0]["raised_at_step"], 2062);
  EXPECT_DOUBLE_EQ(j[0]["raised_at_s"].get<double>(), 2062 * 0.001);
  EXPECT_EQ(j[0]["cleared_at_step"], 2600);
  EXPECT_EQ(al.completion_error(),
            "completed with 1 alarm(s): step 2062: no CableState from tandem-cable-sim since step 2011; the tool flies "
            "on its catenary estimate");
}

TEST(StreamAlarms, A3dRunNamesTheStreamsByTheir3dTypes) {
  StreamAlarms al(50, /*spatial=*/true);
  auto ch = al.update(2062, steps(2062, 2062, 2011, 2062), kNoLoss);
  ASSERT_EQ(ch.size(), 1u);
  EXPECT_EQ(ch[0].text,
            "ALARM at step 2062: no CableState3 from tandem-cable-sim since step 2011; the tool flies on its catenary "
            "estimate");
  ch = al.update(2600, steps(2600, 2600, 2599, 2600), kNoLoss);
  ASSERT_EQ(ch.size(), 1u);
  EXPECT_EQ(ch[0].text, "alarm cleared at step 2600: CableState3 from tandem-cable-sim again");
  const nlohmann::json j = al.to_json(0.001);
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(j[0]["stream"], "CableState3 from tandem-cable-sim");
  EXPECT_EQ(j[0]["participant"], "tandem-cable-sim");
}

TEST(StreamAlarms, LateTogetherIsNotStopped) {
  StreamAlarms al(5);
  // Every stream equally behind a clock: relative to one another nothing stopped.
  EXPECT_TRUE(al.update(1000, steps(1000, 1000, 1000, 1000), kNoLoss).empty());
  EXPECT_TRUE(al.update(1003, steps(1003, 999, 1001, 998), kNoLoss).empty());
  EXPECT_TRUE(al.alarms().empty());
  EXPECT_EQ(al.completion_error(), "");
  EXPECT_TRUE(al.to_json(0.001).is_array());
  EXPECT_TRUE(al.to_json(0.001).empty());
}

TEST(StreamAlarms, LostWriterRaisesAtOnceNamingTheLoss) {
  StreamAlarms al(50);
  std::array<StreamLoss, kStreams> loss{};
  loss[kToolState] = loss[kTelemetry] = {true, "lease expired"};
  const auto ch = al.update(300, steps(300, 299, 300, 299), loss);
  ASSERT_EQ(ch.size(), 2u);
  EXPECT_EQ(ch[0].stream, kToolState);
  EXPECT_EQ(ch[0].text, "ALARM at step 300: no VehicleState from tandem-tool-uav since step 299 (tandem-tool-uav lost: "
                        "lease expired)");
  EXPECT_EQ(ch[1].stream, kTelemetry);
  EXPECT_EQ(al.to_json(0.001)[1]["cleared_at_step"], nullptr);
  EXPECT_EQ(al.completion_error().rfind("completed with 2 alarm(s): step 300: no VehicleState", 0), 0u);
}

TEST(StreamAlarms, ARejoinCountsAStreamNeverSeenFromTheJoin) {
  StreamAlarms al(50);
  al.joined_at(1000);
  // The cable's stream has not arrived since the join at 1000: fresh until the others are 50 steps further.
  EXPECT_TRUE(al.update(1040, steps(1040, 1040, -1, 1040), kNoLoss).empty());
  const auto ch = al.update(1051, steps(1051, 1051, -1, 1051), kNoLoss);
  ASSERT_EQ(ch.size(), 1u);
  EXPECT_EQ(ch[0].text.rfind("ALARM at step 1051: no CableState from tandem-cable-sim since step -1", 0), 0u);
}

// ---- dimension: 3: five streams ----

/// The five samples of 3-D step k (exactly representable values; 3 nodes).
PartialRecord3 step_samples3(std::int64_t k) {
  const double t = static_cast<double>(k) * 0.001;
  PartialRecord3 r;
  r.tool = core::VehicleSample3{k, t, core::VehicleId::kTool, {1.0, 2.0, 3.0}, {0.5, 0.0, -0.25}, Eigen::Quaterniond::Identity(), {0.0, 0.125, 0.0}};
  r.base = core::VehicleSample3{k, t, core::VehicleId::kBase, {-7.0, 0.5, 1.0}, core::Vec3::Zero(),
                              Eigen::Quaterniond(0.5, 0.5, 0.5, 0.5), core::Vec3::Zero()};
  r.cable = core::CableSample3{k, t, {10.5, 0.0, -20.25}, {-11.5, 0.0, 21.75}, core::CableStatus::kOk,
                               {{-7.0, 0.5, 1.0}, {-3.0, 1.0, -1.0}, {1.0, 2.0, 3.0}}};
  core::ToolTelemetry3 tel;
  tel.step = k;
  tel.t_s = t;
  tel.p_desired_m = {1.5, 2.0, 3.0};
  tel.actuation.thrust_n = 39.25;
  r.telemetry = tel;
  core::BaseTelemetry3 btel;
  btel.step = k;
  btel.t_s = t;
  btel.actuation.thrust_n = 19.5;
  btel.actuation.saturation.torque = true;
  r.base_telemetry = btel;
  return r;
}

TEST(StepAssembly3, AStepIsReleasedOnceAllFiveStreamsAreIn) {
  StepAssembler3 a({10, false, 1});
  const PartialRecord3 r = step_samples3(0);
  EXPECT_EQ(a.file_telemetry(*r.telemetry), Filed::kStored);
  EXPECT_EQ(a.file_cable(*r.cable), Filed::kStored);
  EXPECT_EQ(a.file_tool(*r.tool), Filed::kStored);
  EXPECT_EQ(a.file_base(*r.base), Filed::kStored);
  EXPECT_TRUE(a.release(false).empty());
  EXPECT_EQ(a.missing_for(0), "BaseTelemetry3 from tandem-base-uav");
  EXPECT_EQ(a.missing_for(1),
            "VehicleState3 from tandem-base-uav, VehicleState3 from tandem-tool-uav, CableState3 from tandem-cable-sim, "
            "ToolTelemetry3 from tandem-tool-uav, BaseTelemetry3 from tandem-base-uav");
  EXPECT_TRUE(a.holding());
  EXPECT_EQ(a.file_base_telemetry(*r.base_telemetry), Filed::kCompletesNext);
  std::vector<PartialRecord3> rows = a.release(false);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].cable->nodes_m.size(), 3u);
  EXPECT_EQ(a.next(), 1);
  EXPECT_FALSE(a.holding());
  EXPECT_EQ(a.steps_missing(), 0);
  EXPECT_EQ(a.estimated_steps(), 0);
}

TEST(StepAssembly3, StepsComeOutInOrderWhateverOrderTheyArriveIn) {
  StepAssembler3 a({10, false, 1});
  const auto file_all = [&](std::int64_t k) {
    const PartialRecord3 r = step_samples3(k);
    return std::vector<Filed>{a.file_base(*r.base), a.file_tool(*r.tool), a.file_cable(*r.cable),
                              a.file_telemetry(*r.telemetry), a.file_base_telemetry(*r.base_telemetry)};
  };
  file_all(2);
  file_all(1);
  EXPECT_TRUE(a.release(false).empty());  // step 0 first
  EXPECT_EQ(a.newest(), 2);
  EXPECT_EQ(file_all(0).back(), Filed::kCompletesNext);
  const std::vector<PartialRecord3> rows = a.release(false);
  ASSERT_EQ(rows.size(), 3u);
  for (std::size_t i = 0; i < rows.size(); ++i) EXPECT_EQ(rows[i].tool->step, static_cast<std::int64_t>(i));
  EXPECT_DOUBLE_EQ(a.latest_t_s(), 0.002);
  EXPECT_EQ(a.next(), 3);
}

TEST(StepAssembly3, ResendsAndStepsBeyondTheRunAreNotKept) {
  StepAssembler3 a({2, false, 1});
  const PartialRecord3 r = step_samples3(0);
  EXPECT_EQ(a.file_tool(*r.tool), Filed::kStored);
  EXPECT_EQ(a.file_tool(*r.tool), Filed::kDuplicate);  // this stream's part is held
  EXPECT_EQ(a.file_base(*r.base), Filed::kStored);
  EXPECT_EQ(a.file_cable(*r.cable), Filed::kStored);
  EXPECT_EQ(a.file_telemetry(*r.telemetry), Filed::kStored);
  EXPECT_EQ(a.file_base_telemetry(*r.base_telemetry), Filed::kCompletesNext);
  EXPECT_EQ(a.release(false).size(), 1u);
  EXPECT_EQ(a.file_cable(*r.cable), Filed::kDuplicate);  // released already: a lockstep resend
  EXPECT_EQ(a.file_base_telemetry(*step_samples3(2).base_telemetry), Filed::kAhead);
  EXPECT_EQ(a.last_steps()[kBaseTelemetry3], 2);
  EXPECT_EQ(a.last_steps()[kToolState3], 0);
}

TEST(StepAssembly3, TheRecordIsRecordOfItsSamples) {
  PartialRecord3 r = step_samples3(4);
  const PartialRecord3 copy = r;
  const core::StepRecord3 dynamic = record_of(PartialRecord3(r), true);
  EXPECT_EQ(dynamic.step, 4);
  EXPECT_EQ(dynamic.t_s, copy.tool->t_s);
  EXPECT_EQ(dynamic.tool.p_m, copy.tool->p_m);
  EXPECT_EQ(dynamic.base.q_wb.coeffs(), copy.base->q_wb.coeffs());
  EXPECT_EQ(dynamic.cable.nodes_m, copy.cable->nodes_m);
  EXPECT_EQ(dynamic.telemetry.p_desired_m, copy.telemetry->p_desired_m);
  EXPECT_EQ(dynamic.base_telemetry.actuation.thrust_n, 19.5);
  EXPECT_TRUE(dynamic.base_telemetry.actuation.saturation.torque);
  // A kinematic base's telemetry is recorded as zero, whatever it holds.
  const core::StepRecord3 kinematic = record_of(std::move(r), false);
  EXPECT_EQ(kinematic.base_telemetry.actuation.thrust_n, 0.0);
  EXPECT_FALSE(kinematic.base_telemetry.actuation.saturation.any());
  EXPECT_EQ(kinematic.base_telemetry.step, 4);
}

}  // namespace
}  // namespace tandem::ground_station
