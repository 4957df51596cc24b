// The run-folder recorder: row layout, partial records (a stream stopped), resuming a run folder.
#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "tandem/io/csv_rows.hpp"
#include "tandem/io/recorder.hpp"

#include "temp_dir.hpp"

using namespace tandem;
using tandem::test_support::TempDir;
namespace fs = std::filesystem;

namespace {

core::Scenario scenario(int segments = 2) {
  core::Scenario s;
  s.cable.segments = segments;
  return s;
}

/// Every value exactly representable, so the expected text is known without running the formatter.
/// The tracking error q1^d - q1 is err_m.
core::StepRecord make_record(std::int64_t k, double t_s, const core::Vec2& err_m) {
  core::StepRecord r;
  r.tool.step = k;
  r.tool.t_s = t_s;
  r.tool.vehicle = core::VehicleId::kTool;
  r.tool.p_m = core::Vec2(1.0, 2.0);
  r.tool.v_mps = core::Vec2(0.5, -0.5);
  r.tool.beta_rad = 0.25;
  r.tool.omega_radps = -0.125;

  r.telemetry.step = k;
  r.telemetry.t_s = t_s;
  r.telemetry.p_desired_m = r.tool.p_m + err_m;
  r.telemetry.beta_c_rad = 0.375;
  r.telemetry.thrust_n = 39.25;
  r.telemetry.torque_nm = -0.0625;
  r.telemetry.sigma_true_mps2 = core::Vec2(0.75, -1.5);
  r.telemetry.sigma_hat_mps2 = core::Vec2(0.625, -1.25);
  r.telemetry.sigma_beta_hat_radps2 = 2.5;
  r.telemetry.catenary_tension_n = core::Vec2(3.5, -4.5);
  r.telemetry.catenary_status = core::CatenaryStatus::kOk;
  r.telemetry.base_position_used_m = core::Vec2(-7.0, 0.5);

  r.base.step = k;
  r.base.t_s = t_s;
  r.base.vehicle = core::VehicleId::kBase;
  r.base.p_m = core::Vec2(-7.0, 0.5);
  r.base.v_mps = core::Vec2(0.25, 0.125);
  r.base.beta_rad = -0.5;
  r.base.omega_radps = 1.5;

  r.cable.step = k;
  r.cable.t_s = t_s;
  r.cable.force_on_base_n = core::Vec2(10.5, -20.25);
  r.cable.force_on_tool_n = core::Vec2(-11.5, 21.75);
  r.cable.status = core::CableStatus::kOk;
  r.cable.nodes_m = {core::Vec2(-7.0, 0.5), core::Vec2(-3.0, -1.0), core::Vec2(1.0, 2.0)};
  return r;
}

io::PartialRecord whole(const core::StepRecord& r) { return {r.tool, r.base, r.cable, r.telemetry, std::nullopt}; }

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

void append_raw(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary | std::ios::app);
  f << text;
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

std::size_t column(const std::string& header, const std::string& name) {
  const auto names = fields(header);
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return i;
  ADD_FAILURE() << "no column " << name << " in " << header;
  return 0;
}

std::string resume_error(const fs::path& dir, const core::Scenario& s) {
  std::int64_t last = 0;
  try {
    io::RunRecorder::resume(dir, s, &last);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "resume of " << dir << " did not throw";
  return {};
}

// Expected rows of make_record(0, 0.0, (3, 4)), written out by hand from the values above.
const char* const kToolRow0 =
    "0,0,4,6,1,2,3,4,5,0.25,0.375,39.25,-0.0625,0.75,-1.5,0.625,-1.25,2.5,3.5,-4.5,-11.5,21.75,-7,0.5,ok";
const char* const kBaseRow0 = "0,0,-7,0.5,0.25,0.125,-0.5,1.5,10.5,-20.25";
const char* const kCableRow0 = "0,0,10.5,-20.25,-11.5,21.75,ok,-7,0.5,-3,-1,1,2";

}  // namespace

TEST(RecorderRows, StepRecordGivesTheDocumentedLayout) {
  TempDir tmp;
  {
    io::RunRecorder rec(tmp.path(), scenario());
    rec.record(make_record(0, 0.0, core::Vec2(3.0, 4.0)));
  }
  const auto tool = lines(slurp(tmp.path() / "tool.csv"));
  const auto base = lines(slurp(tmp.path() / "base.csv"));
  const auto cable = lines(slurp(tmp.path() / "cable.csv"));
  ASSERT_EQ(tool.size(), 2u);
  ASSERT_EQ(base.size(), 2u);
  ASSERT_EQ(cable.size(), 2u);
  EXPECT_EQ(tool[1], kToolRow0);
  EXPECT_EQ(base[1], kBaseRow0);
  EXPECT_EQ(cable[1], kCableRow0);
  EXPECT_EQ(cable[0],
            "step,t_s,fx_on_base_n,fy_on_base_n,fx_on_tool_n,fy_on_tool_n,status,"
            "node0_x_m,node0_y_m,node1_x_m,node1_y_m,node2_x_m,node2_y_m");
}

TEST(RecorderPartial, CompleteRecordGivesTheSameBytesAsAStepRecord) {
  TempDir tmp;
  const fs::path a = tmp.path() / "step_record", b = tmp.path() / "partial";
  {
    io::RunRecorder ra(a, scenario()), rb(b, scenario());
    for (int k = 0; k < 5; ++k) {
      core::StepRecord r = make_record(k, 0.001 * k, core::Vec2(0.1 * k, -0.3 * k));
      r.cable.status = k == 3 ? core::CableStatus::kTaut : core::CableStatus::kOk;
      ra.record(r);
      rb.record(whole(r));
    }
    EXPECT_EQ(rb.gaps().tool, 0);
    EXPECT_EQ(rb.gaps().base, 0);
    EXPECT_EQ(rb.gaps().cable, 0);
    EXPECT_EQ(ra.metrics().steps, 5);
    EXPECT_EQ(rb.metrics().rms_error_m, ra.metrics().rms_error_m);
  }
  for (const char* f : {"tool.csv", "base.csv", "cable.csv"}) {
    const std::string sa = slurp(a / f), sb = slurp(b / f);
    EXPECT_EQ(lines(sa).size(), 6u) << f;
    EXPECT_EQ(sa, sb) << f;
  }
  {
    io::RunRecorder rc(tmp.path() / "one", scenario());
    rc.record(whole(make_record(0, 0.0, core::Vec2(3.0, 4.0))));
  }
  EXPECT_EQ(lines(slurp(tmp.path() / "one" / "tool.csv"))[1], kToolRow0);
  EXPECT_EQ(lines(slurp(tmp.path() / "one" / "base.csv"))[1], kBaseRow0);
  EXPECT_EQ(lines(slurp(tmp.path() / "one" / "cable.csv"))[1], kCableRow0);
}

TEST(RecorderPartial, MissingCableLeavesTheCableForceColumnsEmpty) {
  TempDir tmp;
  io::RunRecorder rec(tmp.path(), scenario());
  io::PartialRecord p = whole(make_record(0, 0.0, core::Vec2(3.0, 4.0)));
  p.cable.reset();
  rec.record(p);
  rec.flush();

  const auto tool = lines(slurp(tmp.path() / "tool.csv"));
  ASSERT_EQ(tool.size(), 2u);
  const auto th = fields(tool[0]), tr = fields(tool[1]);
  ASSERT_EQ(th.size(), 25u);
  ASSERT_EQ(tr.size(), th.size());
  const std::size_t fx = column(tool[0], "cable_fx_on_tool_n"), fy = column(tool[0], "cable_fy_on_tool_n");
  EXPECT_EQ(fx, 20u);
  EXPECT_EQ(fy, 21u);
  for (std::size_t i = 0; i < tr.size(); ++i) EXPECT_EQ(tr[i].empty(), i == fx || i == fy) << th[i];
  EXPECT_EQ(tool[1], "0,0,4,6,1,2,3,4,5,0.25,0.375,39.25,-0.0625,0.75,-1.5,0.625,-1.25,2.5,3.5,-4.5,,,-7,0.5,ok");

  const auto base = lines(slurp(tmp.path() / "base.csv"));
  ASSERT_EQ(base.size(), 2u);
  const auto bh = fields(base[0]), br = fields(base[1]);
  ASSERT_EQ(br.size(), bh.size());
  const std::size_t bx = column(base[0], "cable_fx_on_base_n"), by = column(base[0], "cable_fy_on_base_n");
  for (std::size_t i = 0; i < br.size(); ++i) EXPECT_EQ(br[i].empty(), i == bx || i == by) << bh[i];
  EXPECT_EQ(base[1], "0,0,-7,0.5,0.25,0.125,-0.5,1.5,,");

  EXPECT_EQ(lines(slurp(tmp.path() / "cable.csv")).size(), 1u);  // header only
  EXPECT_EQ(rec.gaps().tool, 0);
  EXPECT_EQ(rec.gaps().base, 0);
  EXPECT_EQ(rec.gaps().cable, 1);
  EXPECT_EQ(rec.metrics().steps, 1);
  EXPECT_EQ(rec.metrics().non_finite_values, 0);
  EXPECT_DOUBLE_EQ(rec.metrics().final_error_m, 5.0);
}

TEST(RecorderPartial, MissingToolOrTelemetrySkipsTheToolRowAndCountsAGap) {
  TempDir tmp;
  io::RunRecorder rec(tmp.path(), scenario());
  io::PartialRecord no_tool = whole(make_record(0, 0.0, core::Vec2(3.0, 4.0)));
  no_tool.tool.reset();
  io::PartialRecord no_telemetry = whole(make_record(1, 0.001, core::Vec2(3.0, 4.0)));
  no_telemetry.telemetry.reset();
  io::PartialRecord no_base = whole(make_record(2, 0.002, core::Vec2(0.0, 2.0)));
  no_base.base.reset();
  no_base.cable->force_on_tool_n = core::Vec2(NAN, 0.0);  // checked: the cable sample is present
  io::PartialRecord no_cable_nan_base = whole(make_record(3, 0.003, core::Vec2(1.0, 0.0)));
  no_cable_nan_base.cable.reset();
  no_cable_nan_base.base->p_m = core::Vec2(0.0, INFINITY);  // checked: the base sample is present
  io::PartialRecord only_tool = whole(make_record(4, 0.004, core::Vec2(0.0, 1.0)));
  only_tool.base.reset();
  only_tool.cable.reset();
  for (const auto* p : {&no_tool, &no_telemetry, &no_base, &no_cable_nan_base, &only_tool}) rec.record(*p);
  rec.flush();

  const auto tool = lines(slurp(tmp.path() / "tool.csv"));
  ASSERT_EQ(tool.size(), 4u);  // steps 2, 3, 4
  EXPECT_EQ(fields(tool[1])[0], "2");
  EXPECT_EQ(fields(tool[2])[0], "3");
  EXPECT_EQ(fields(tool[3])[0], "4");
  EXPECT_EQ(lines(slurp(tmp.path() / "base.csv")).size(), 4u);   // header, steps 0, 1, 3
  EXPECT_EQ(lines(slurp(tmp.path() / "cable.csv")).size(), 4u);  // header, steps 0, 1, 2
  EXPECT_EQ(rec.gaps().tool, 2);
  EXPECT_EQ(rec.gaps().base, 2);
  EXPECT_EQ(rec.gaps().cable, 2);
  // Steps 2 and 3 are non-finite (cable force, base position); only step 4 (error 1) is tracked.
  const io::TrackingMetrics m = rec.metrics();
  EXPECT_EQ(m.steps, 3);
  EXPECT_EQ(m.non_finite_values, 2);
  EXPECT_DOUBLE_EQ(m.rms_error_m, 1.0);
  EXPECT_DOUBLE_EQ(m.final_error_m, 1.0);
}

// Steps 0..6 with errors of known norm at chosen times; step 2 without cable, step 5 with a non-finite base.
//   step   t     error  tracked  in [5, 10] s
//   0      4     5      yes      no
//   1      5     1      yes      yes
//   2      7.5   2      yes      yes
//   3      10    3      yes      yes
//   4      11    4      yes      no
//   5      11.5  -      no (base position NaN)
//   6      12    6      yes      no
io::PartialRecord scripted(int k) {
  static const double t[] = {4.0, 5.0, 7.5, 10.0, 11.0, 11.5, 12.0};
  static const core::Vec2 err[] = {{3.0, 4.0}, {1.0, 0.0}, {0.0, 2.0}, {3.0, 0.0},
                                   {0.0, 4.0}, {1.0, 1.0}, {6.0, 0.0}};
  io::PartialRecord p = whole(make_record(k, t[k], err[k]));
  if (k == 2) p.cable.reset();
  if (k == 5) p.base->p_m = core::Vec2(NAN, 0.5);
  return p;
}

TEST(RecorderResume, CutsTheHalfLineRebuildsTheMetricsAndAppends) {
  TempDir tmp;
  const fs::path run = tmp.path() / "run", ref = tmp.path() / "reference";
  {
    io::RunRecorder rec(run, scenario());
    for (int k = 0; k < 6; ++k) rec.record(scripted(k));
  }
  {
    io::RunRecorder rec(ref, scenario());
    for (int k = 0; k < 7; ++k) rec.record(scripted(k));
  }
  // A process killed mid-write: every file ends in a partial line.
  append_raw(run / "tool.csv", "6,12,7,2,1,2,6");
  append_raw(run / "base.csv", "6,1");
  append_raw(run / "cable.csv", "6,12,10.5,-20.");

  std::int64_t last = -7;
  const auto rec = io::RunRecorder::resume(run, scenario(), &last);
  EXPECT_EQ(last, 5);
  // Header + steps 0..5; cable.csv has no row for step 2.
  for (const auto& [f, n] : {std::pair{"tool.csv", 7u}, std::pair{"base.csv", 7u}, std::pair{"cable.csv", 6u}}) {
    const std::string text = slurp(run / f);
    ASSERT_FALSE(text.empty());
    EXPECT_EQ(text.back(), '\n') << f;
    const auto ls = lines(text);
    ASSERT_EQ(ls.size(), n) << f;
    EXPECT_EQ(fields(ls.back())[0], "5") << f;  // the half line of step 6 is gone
    EXPECT_EQ(fields(ls.back()).size(), fields(ls.front()).size()) << f;
  }
  // By hand: tracked errors 5, 1, 2, 3, 4 -> sum of squares 55; window errors 1, 2, 3 -> 14.
  io::TrackingMetrics m = rec->metrics();
  EXPECT_EQ(m.steps, 6);
  EXPECT_EQ(m.non_finite_values, 1);
  EXPECT_DOUBLE_EQ(m.rms_error_m, std::sqrt(55.0 / 5.0));
  EXPECT_DOUBLE_EQ(m.rms_error_5_10_m, std::sqrt(14.0 / 3.0));
  EXPECT_DOUBLE_EQ(m.max_error_m, 5.0);
  EXPECT_DOUBLE_EQ(m.final_error_m, 4.0);

  rec->record(scripted(6));
  rec->flush();
  m = rec->metrics();
  EXPECT_EQ(m.steps, 7);
  EXPECT_EQ(m.non_finite_values, 1);
  EXPECT_DOUBLE_EQ(m.rms_error_m, std::sqrt(91.0 / 6.0));
  EXPECT_DOUBLE_EQ(m.rms_error_5_10_m, std::sqrt(14.0 / 3.0));
  EXPECT_DOUBLE_EQ(m.max_error_m, 6.0);
  EXPECT_DOUBLE_EQ(m.final_error_m, 6.0);
  EXPECT_EQ(rec->gaps().cable, 0);  // this recorder's own calls only

  // The interrupted-and-resumed folder now holds what an uninterrupted recorder wrote.
  for (const char* f : {"tool.csv", "base.csv", "cable.csv"}) EXPECT_EQ(slurp(run / f), slurp(ref / f)) << f;
}

TEST(RecorderResume, FolderWithoutRowsGivesLastStepMinusOne) {
  TempDir tmp;
  { io::RunRecorder rec(tmp.path(), scenario()); }
  std::int64_t last = 99;
  const auto rec = io::RunRecorder::resume(tmp.path(), scenario(), &last);
  EXPECT_EQ(last, -1);
  EXPECT_EQ(rec->metrics().steps, 0);
  rec->record(whole(make_record(0, 0.0, core::Vec2(3.0, 4.0))));
  rec->flush();
  const auto tool = lines(slurp(tmp.path() / "tool.csv"));
  ASSERT_EQ(tool.size(), 2u);
  EXPECT_EQ(tool[1], kToolRow0);
}

TEST(RecorderResume, WrongHeaderThrowsNamingTheFile) {
  TempDir tmp;
  {
    io::RunRecorder rec(tmp.path(), scenario());
    rec.record(make_record(0, 0.0, core::Vec2(3.0, 4.0)));
  }
  // A cable with another number of segments: cable.csv's node columns differ.
  std::string msg = resume_error(tmp.path(), scenario(3));
  EXPECT_NE(msg.find("cable.csv"), std::string::npos) << msg;
  EXPECT_NE(msg.find("header differs"), std::string::npos) << msg;

  // base.csv with a renamed column; the folder is left as it was.
  std::string base = slurp(tmp.path() / "base.csv");
  base.replace(base.find("vx_mps"), 6, "u_mps");
  { std::ofstream(tmp.path() / "base.csv", std::ios::binary | std::ios::trunc) << base; }
  const std::string tool_before = slurp(tmp.path() / "tool.csv");
  append_raw(tmp.path() / "tool.csv", "1,0.0");
  msg = resume_error(tmp.path(), scenario());
  EXPECT_NE(msg.find("base.csv"), std::string::npos) << msg;
  EXPECT_NE(msg.find("header differs"), std::string::npos) << msg;
  EXPECT_EQ(slurp(tmp.path() / "tool.csv"), tool_before + "1,0.0");
}

TEST(RecorderResume, MissingFolderOrFileThrowsNamingIt) {
  TempDir tmp;
  std::string msg = resume_error(tmp.path() / "no_such_run", scenario());
  EXPECT_NE(msg.find("no_such_run"), std::string::npos) << msg;
  { io::RunRecorder rec(tmp.path(), scenario()); }
  fs::remove(tmp.path() / "cable.csv");
  msg = resume_error(tmp.path(), scenario());
  EXPECT_NE(msg.find("cable.csv"), std::string::npos) << msg;
}

TEST(RecorderResume, UnparsableRowThrowsNamingFileAndLine) {
  TempDir tmp;
  {
    io::RunRecorder rec(tmp.path(), scenario());
    rec.record(make_record(0, 0.0, core::Vec2(3.0, 4.0)));
    rec.record(make_record(1, 0.001, core::Vec2(3.0, 4.0)));
  }
  std::string tool = slurp(tmp.path() / "tool.csv");
  const std::size_t row2 = tool.find("\n1,0.001,") + 1;
  tool.replace(tool.find(",4,6,", row2), 5, ",4,x6,");  // yd_m of step 1, on line 3
  { std::ofstream(tmp.path() / "tool.csv", std::ios::binary | std::ios::trunc) << tool; }
  const std::string msg = resume_error(tmp.path(), scenario());
  EXPECT_NE(msg.find("tool.csv"), std::string::npos) << msg;
  EXPECT_NE(msg.find("line 3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("yd_m"), std::string::npos) << msg;
}

namespace {
void expect_same_metrics(const io::TrackingMetrics& a, const io::TrackingMetrics& b) {
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.non_finite_values, b.non_finite_values);
  EXPECT_EQ(a.rms_error_m, b.rms_error_m);  // the same doubles in the same order: bit-equal
  EXPECT_EQ(a.rms_error_5_10_m, b.rms_error_5_10_m);
  EXPECT_EQ(a.max_error_m, b.max_error_m);
  EXPECT_EQ(a.final_error_m, b.final_error_m);
  EXPECT_EQ(a.window_start_s, b.window_start_s);
  EXPECT_EQ(a.window_end_s, b.window_end_s);
}
}  // namespace

TEST(RecorderResume, RebuiltMetricsEqualThoseOfTheUninterruptedRecording) {
  TempDir tmp;
  core::Scenario s = scenario();
  s.metrics.window_start_s = 7.0;  // a window of its own: the resume must take the scenario's too
  s.metrics.window_end_s = 11.0;
  const fs::path run = tmp.path() / "run";
  io::TrackingMetrics uninterrupted;
  {
    io::RunRecorder rec(run, s);
    for (int k = 0; k < 7; ++k) rec.record(scripted(k));
    uninterrupted = rec.metrics();
  }
  // A half-written row of a step 7 that never completed.
  append_raw(run / "tool.csv", "7,13,7,2,1,2,6,0,6,0.25,0.3");
  std::int64_t last = -7;
  const auto rec = io::RunRecorder::resume(run, s, &last);
  EXPECT_EQ(last, 6);
  const std::string tool = slurp(run / "tool.csv");
  EXPECT_EQ(tool.back(), '\n');
  EXPECT_EQ(tool.find("\n7,13,"), std::string::npos);  // the half line is cut
  expect_same_metrics(rec->metrics(), uninterrupted);
  // By hand, window 7..11 s: errors 2, 3, 4 (steps 2, 3, 4) -> 29 / 3.
  EXPECT_DOUBLE_EQ(rec->metrics().rms_error_5_10_m, std::sqrt(29.0 / 3.0));
}

TEST(TrackingPlot, ScriptNamesItsColumnsNeverTheirNumbers) {
  const std::string g = io::tracking_plot_script("'f.png'", {{"ehgo", "'a/tool.csv'"}, {"sf", "'b/tool.csv'"}});
  for (const char* name : {"t_s", "xd_m", "yd_m", "x_m", "y_m", "ex_m", "ey_m"})
    EXPECT_NE(g.find(std::string("column('") + name + "')"), std::string::npos) << name << "\n" << g;
  EXPECT_EQ(g.find("using 2"), std::string::npos) << g;
  EXPECT_NE(g.find("set datafile separator ','"), std::string::npos);
  EXPECT_NE(g.find("set datafile columnheaders"), std::string::npos);
  EXPECT_NE(g.find("'a/tool.csv'"), std::string::npos);
  EXPECT_NE(g.find("'b/tool.csv'"), std::string::npos);
}

TEST(TrackingPlot, FigureSurvivesAColumnInsertedAndColumnsReordered) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) GTEST_SKIP() << "gnuplot is not installed";
  TempDir tmp;
  const fs::path run = tmp.path() / "run";
  {
    io::RunRecorder rec(run, scenario());
    for (int k = 0; k < 7; ++k) rec.record(scripted(k));
  }
  // A copy of tool.csv with a new first column and its columns in reverse order.
  const fs::path copy = tmp.path() / "copy";
  fs::create_directories(copy);
  {
    std::ofstream out(copy / "tool.csv", std::ios::binary);
    const auto ls = lines(slurp(run / "tool.csv"));
    for (std::size_t i = 0; i < ls.size(); ++i) {
      auto f = fields(ls[i]);
      std::string row = i == 0 ? "new_column_s" : std::to_string(i);
      for (auto it = f.rbegin(); it != f.rend(); ++it) row += "," + *it;
      out << row << "\n";
    }
  }
  std::string why;
  EXPECT_TRUE(io::write_tracking_plot(copy / "tracking.png", {{"sf", copy}}, &why)) << why;
  EXPECT_GT(fs::file_size(copy / "tracking.png"), 0u);
  // The same figure data from the original: gnuplot found x_m in either order (both succeed, neither warns).
  EXPECT_TRUE(io::write_tracking_plot(run / "tracking.png", {{"sf", run}}, &why)) << why;
}

TEST(TrackingPlot3d, ScriptNamesItsColumnsAndCarriesTheCableSnapshotsInline) {
  // Two instants of a 3-node cable: two data blocks after a header line, comma-separated like the CSV files.
  const std::vector<std::vector<core::Vec3>> cable = {{core::Vec3(0, 0, 0), core::Vec3(1, 0.5, -1), core::Vec3(2, 1, 0)},
                                                      {core::Vec3(0, 0, 0.1), core::Vec3(1, 0.25, -2), core::Vec3(3, 0, 1)}};
  const std::string g = io::tracking_plot_script3("'f.png'", {{"ehgo", "'a/tool.csv'"}, {"sf", "'b/tool.csv'"}}, cable);
  for (const char* name : {"t_s", "xd_m", "yd_m", "zd_m", "x_m", "y_m", "z_m", "error_m"})
    EXPECT_NE(g.find(std::string("column('") + name + "')"), std::string::npos) << name << "\n" << g;
  EXPECT_NE(g.find("$cable << EOD\nx_m,y_m,z_m\n0,0,0\n1,0.5,-1\n2,1,0\n\n\n0,0,0.10000000000000001\n1,0.25,-2\n3,0,1\n\n\nEOD\n"),
            std::string::npos)
      << g;
  EXPECT_NE(g.find("plot $cable using 1:2 "), std::string::npos) << g;  // top view: x-y
  EXPECT_NE(g.find("plot $cable using 1:3 "), std::string::npos) << g;  // side view: x-z
  EXPECT_NE(g.find("cable at 2 instants"), std::string::npos) << g;
  EXPECT_NE(g.find("'b/tool.csv'"), std::string::npos);
}
