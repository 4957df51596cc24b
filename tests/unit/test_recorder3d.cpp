// The 3-D run-folder recorder in real time: a step whose cable or base sample did not arrive, and resuming the
// folder a killed ground station left (SpaceRunRecorder::record(PartialRecord3), SpaceRunRecorder::resume).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "tandem/io/csv_rows.hpp"
#include "tandem/io/recorder.hpp"

#include "temp_dir.hpp"

using namespace tandem;
using tandem::test_support::TempDir;
namespace fs = std::filesystem;

namespace {

core::Scenario scenario3(core::BaseMode base = core::BaseMode::kKinematic) {
  core::Scenario s;
  s.dimension = 3;
  s.cable.segments = 2;
  s.base.mode = base;
  return s;
}

/// Step k with tracking error |(k, 0, 0)| m (exact in binary), the thrust bound acting at odd steps.
core::StepRecord3 record3(std::int64_t k) {
  core::StepRecord3 r;
  r.step = k;
  r.t_s = static_cast<double>(k);
  r.tool.step = r.base.step = r.cable.step = r.telemetry.step = r.base_telemetry.step = k;
  r.tool.t_s = r.base.t_s = r.cable.t_s = r.telemetry.t_s = r.base_telemetry.t_s = r.t_s;
  r.tool.p_m = core::Vec3(1.0, 2.0, 0.5);
  r.telemetry.p_desired_m = r.tool.p_m + core::Vec3(static_cast<double>(k), 0.0, 0.0);
  r.telemetry.actuation.thrust_n = 20.5;
  r.telemetry.actuation.saturation.thrust = (k % 2) == 1;
  r.telemetry.sigma_hat_mps2 = core::Vec3(0.25, -0.5, 0.125);
  r.base.vehicle = core::VehicleId::kBase;
  r.base.p_m = core::Vec3(-7.0, 0.5, 0.25);
  r.base_telemetry.actuation.saturation.torque = (k % 3) == 0;
  r.cable.force_on_base_n = core::Vec3(10.5, -20.0, 3.0);
  r.cable.force_on_tool_n = core::Vec3(-10.5, 20.0, -3.0);
  r.cable.nodes_m = {core::Vec3(-7.0, 0.5, 0.25), core::Vec3(-3.0, 1.0, -1.0), core::Vec3(1.0, 2.0, 0.5)};
  return r;
}

/// Which parts of a step arrived.
struct Have {
  bool tool, base, cable, telemetry, base_telemetry;
};
constexpr Have kNoCable{true, true, false, true, true};

/// The parts of step r that arrived, as the ground station's assembly releases them.
io::PartialRecord3 parts_of(const core::StepRecord3& r, const Have& have) {
  io::PartialRecord3 p;
  if (have.tool) p.tool = r.tool;
  if (have.base) p.base = r.base;
  if (have.cable) p.cable = r.cable;
  if (have.telemetry) p.telemetry = r.telemetry;
  if (have.base_telemetry) p.base_telemetry = r.base_telemetry;
  return p;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream s(text);
  for (std::string l; std::getline(s, l);) out.push_back(l);
  return out;
}

std::vector<std::string> fields(const std::string& line) {
  const auto views = io::csv::split(line);
  return {views.begin(), views.end()};
}

/// The fields of `row` under the columns of `header` whose names start with `prefix`.
std::vector<std::string> columns(const std::string& header, const std::string& row, const std::string& prefix) {
  const auto names = fields(header), values = fields(row);
  std::vector<std::string> out;
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i].rfind(prefix, 0) == 0) out.push_back(values.at(i));
  return out;
}

}  // namespace

TEST(SpaceRecorderPartial, MissingCableLeavesItsColumnsEmptyAndCountsAGap) {
  TempDir tmp;
  {
    io::SpaceRunRecorder rec(tmp.path(), scenario3());
    rec.record(record3(0));
    rec.record(parts_of(record3(1), kNoCable));
    EXPECT_EQ(rec.gaps().cable, 1);
    EXPECT_EQ(rec.gaps().tool, 0);
    EXPECT_EQ(rec.gaps().base, 0);
    rec.close();
    EXPECT_EQ(rec.metrics().steps, 2);  // the tool's row is tracked without the cable
    EXPECT_EQ(rec.saturation().thrust_steps, 1);
  }
  const auto tool = lines(slurp(tmp.path() / "tool.csv")), base = lines(slurp(tmp.path() / "base.csv")),
             cable = lines(slurp(tmp.path() / "cable.csv"));
  ASSERT_EQ(tool.size(), 3u);
  ASSERT_EQ(base.size(), 3u);
  ASSERT_EQ(cable.size(), 2u);  // header and step 0
  EXPECT_EQ(columns(tool[0], tool[2], "cable_f"), (std::vector<std::string>{"", "", ""}));
  EXPECT_EQ(columns(tool[0], tool[1], "cable_f"), (std::vector<std::string>{"-10.5", "20", "-3"}));
  EXPECT_EQ(columns(base[0], base[2], "cable_f"), (std::vector<std::string>{"", "", ""}));
  // Everything else of the row is the complete row's (only the step, time and error differ from step 0's).
  std::string whole;
  io::csv::tool_row3(whole, record3(1));
  const auto w = fields(whole.substr(0, whole.size() - 1)), p = fields(tool[2]);
  const auto names = fields(tool[0]);
  ASSERT_EQ(w.size(), p.size());
  for (std::size_t i = 0; i < w.size(); ++i)
    if (names[i].rfind("cable_f", 0) != 0) {
      EXPECT_EQ(p[i], w[i]) << names[i];
    }
}

TEST(SpaceRecorderPartial, MissingToolOrBaseTelemetryOfADynamicBaseSkipsTheirRows) {
  TempDir tmp;
  io::SpaceRunRecorder rec(tmp.path(), scenario3(core::BaseMode::kDynamic));
  rec.record(parts_of(record3(0), {false, true, true, true, true}));
  rec.record(parts_of(record3(1), {true, true, true, true, false}));
  rec.close();
  EXPECT_EQ(rec.gaps().tool, 1);
  EXPECT_EQ(rec.gaps().base, 1);
  EXPECT_EQ(rec.gaps().cable, 0);
  EXPECT_EQ(lines(slurp(tmp.path() / "tool.csv")).size(), 2u);
  EXPECT_EQ(lines(slurp(tmp.path() / "base.csv")).size(), 2u);
  EXPECT_EQ(lines(slurp(tmp.path() / "cable.csv")).size(), 3u);
}

TEST(SpaceRecorderResume, CutsTheHalfLineRebuildsMetricsAndSaturationAndAppends) {
  TempDir tmp;
  const core::Scenario s = scenario3(core::BaseMode::kDynamic);
  const fs::path run = tmp.path() / "run", ref = tmp.path() / "reference";
  auto record_steps = [](io::SpaceRunRecorder& rec, int from, int to) {
    for (int k = from; k < to; ++k) k == 2 ? rec.record(parts_of(record3(k), kNoCable)) : rec.record(record3(k));
  };
  io::TrackingMetrics uninterrupted;
  io::SaturationCounts sat, base_sat;
  {
    io::SpaceRunRecorder rec(ref, s);
    record_steps(rec, 0, 7);
    rec.close();
    uninterrupted = rec.metrics();
    sat = rec.saturation();
    base_sat = rec.base_saturation();
  }
  {
    io::SpaceRunRecorder rec(run, s);
    record_steps(rec, 0, 6);
    rec.close();
  }
  for (const char* f : {"tool.csv", "base.csv", "cable.csv"}) {  // a process killed mid-write
    std::ofstream(run / f, std::ios::binary | std::ios::app) << "6,6,7,2,0.";
  }
  std::int64_t last = -7;
  const auto rec = io::SpaceRunRecorder::resume(run, s, &last);
  EXPECT_EQ(last, 5);
  record_steps(*rec, 6, 7);
  rec->close();
  // The interrupted-and-resumed folder holds what the uninterrupted recorder wrote, and the counts agree.
  for (const char* f : {"tool.csv", "base.csv", "cable.csv"}) EXPECT_EQ(slurp(run / f), slurp(ref / f)) << f;
  const io::TrackingMetrics m = rec->metrics();
  EXPECT_EQ(m.steps, uninterrupted.steps);
  EXPECT_EQ(m.rms_error_m, uninterrupted.rms_error_m);
  EXPECT_EQ(m.max_error_m, uninterrupted.max_error_m);
  EXPECT_EQ(m.final_error_m, uninterrupted.final_error_m);
  // By hand: errors 0..6 m -> max 6, sum of squares 91 over 7 steps.
  EXPECT_DOUBLE_EQ(m.rms_error_m, std::sqrt(91.0 / 7.0));
  EXPECT_EQ(rec->saturation().thrust_steps, sat.thrust_steps);
  EXPECT_EQ(sat.thrust_steps, 3);  // steps 1, 3, 5
  EXPECT_EQ(rec->base_saturation().torque_steps, base_sat.torque_steps);
  EXPECT_EQ(base_sat.torque_steps, 3);  // steps 0, 3, 6
}

TEST(SpaceRecorderResume, WrongHeaderThrowsNamingTheFile) {
  TempDir tmp;
  {
    io::SpaceRunRecorder rec(tmp.path(), scenario3());
    rec.record(record3(0));
  }
  try {
    io::SpaceRunRecorder::resume(tmp.path(), scenario3(core::BaseMode::kDynamic), nullptr);
    ADD_FAILURE() << "resume with another base header did not throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("base.csv"), std::string::npos) << e.what();
  }
}

TEST(PartialRecord, TheStepIsThatOfAnyPartPresentInBothDimensions) {
  io::PartialRecord3 r;
  EXPECT_EQ(r.step(), -1);
  r.base_telemetry = core::BaseTelemetry3{};
  r.base_telemetry->step = 9;
  EXPECT_EQ(r.step(), 9);  // the fifth 3-D stream alone names the step
  r.cable = core::CableSample3{};
  r.cable->step = 9;
  EXPECT_EQ(r.step(), 9);
  io::PartialRecord p;
  EXPECT_EQ(p.step(), -1);
  p.telemetry = core::ToolTelemetry{};
  p.telemetry->step = 4;
  EXPECT_EQ(p.step(), 4);
  EXPECT_FALSE(p.base_telemetry.has_value());  // a planar run has no base-telemetry stream: left empty
  static_assert(std::is_same_v<io::PartialRecord, io::BasicPartialRecord<core::Planar>>);
  static_assert(std::is_same_v<decltype(r.base_telemetry), std::optional<core::Spatial::BaseTelemetry>>);
}
