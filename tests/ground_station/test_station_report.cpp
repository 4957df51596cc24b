// The ground station's run report (summary.json extras, console summary) and its run folder: gaps written as
// empty columns and counted, a folder claimed or refused, and a rejoin continuing the rows a killed ground
// station left on disk (a half-written last line cut, the metrics rebuilt). Without DDS.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "command_log.hpp"
#include "station_samples.hpp"
#include "tandem/ground_station/run_report.hpp"
#include "tandem/ground_station/station_folder.hpp"
#include "tandem/ground_station/step_assembly.hpp"

namespace tandem::ground_station {
namespace {

namespace fs = std::filesystem;
using test::step_samples;
using test::whole;

using StationFolder = test::TempDirTest;

core::Scenario scenario() {
  core::Scenario s;
  s.cable.segments = 2;
  return s;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

std::size_t line_count(const fs::path& p) {
  const std::string t = slurp(p);
  return static_cast<std::size_t>(std::count(t.begin(), t.end(), '\n'));
}

int empty_fields(const std::string& csv_line) {
  int n = 0;
  std::size_t from = 0;
  for (;;) {
    const std::size_t comma = csv_line.find(',', from);
    const std::size_t end = comma == std::string::npos ? csv_line.size() : comma;
    if (end == from) ++n;
    if (comma == std::string::npos) return n;
    from = comma + 1;
  }
}

const RunInfo kInfo{"20260101-120000", "paper", "0123456789abcdef", "realtime", 1'700'000'000'000'000'000};

// ---- report ----

ReportInputs inputs() {
  ReportInputs in;
  in.mode = "realtime";
  in.run_id = "20260101-120000";
  in.domain = 72;
  in.controller = "ehgo";
  in.ok = false;
  in.error = "completed with 1 alarm(s): step 2062: no CableState";
  in.steps = 10000;
  in.steps_recorded = 10000;
  in.wall_time_s = 4.0;
  in.control_period_s = 0.001;
  in.drops = {3, 7, 1, 2, 0, 0};
  const PeerCounters c{true, "done", 10000, 4, 5, 6, 2, 8, 0.5, 0.25, 0.125, 4.0, 9};
  in.peers = {{"tandem-base-uav", true, c, std::nullopt},
              {"tandem-tool-uav", true, c, std::nullopt},
              {"tandem-cable-sim", false, std::nullopt, std::string("lease expired")}};
  in.steps_missing = 12;
  in.row_gaps = {0, 0, 7938};
  in.estimated_steps = 7938;
  return in;
}

TEST(RunReport, SummaryExtrasCarryEveryField) {
  StreamAlarms alarms(50);
  std::array<std::int64_t, kStreams> last{2062, 2062, 2011, 2062};
  alarms.update(2062, last, {});
  CommandLog log;
  log.open(1);
  log.acked(1, {{"accepted", true}, {"reason", ""}, {"by", "tandem-base-uav"}, {"step", 40}, {"t_s", 0.04}});
  log.sent(1, "disturb x step 0.5", 39, true);

  ReportInputs in = inputs();
  nlohmann::json j = report_extras(in, alarms, log);
  EXPECT_EQ(j["runner"], "tandem-ground-station");
  EXPECT_EQ(j["mode"], "realtime");
  EXPECT_EQ(j["run_id"], "20260101-120000");
  EXPECT_EQ(j["domain"], 72);
  EXPECT_EQ(j["controller"], "ehgo");
  EXPECT_EQ(j["ok"], false);
  EXPECT_EQ(j["error"], in.error);
  EXPECT_EQ(j["completed"], true);
  EXPECT_EQ(j["stopped_by_operator"], false);
  EXPECT_EQ(j["steps_recorded"], 10000 - 12);  // released, but the 12 missing
  EXPECT_EQ(j["steps_released"], 10000);
  EXPECT_DOUBLE_EQ(j["steps_per_s"].get<double>(), 2500.0);
  EXPECT_DOUBLE_EQ(j["real_time_factor"].get<double>(), 2.5);
  EXPECT_EQ(j["ground_station"],
            (nlohmann::json{{"dropped_samples", 3}, {"duplicate_samples", 7}, {"non_finite", 1}, {"out_of_range", 2},
                            {"bad_time", 0}, {"bad_id", 0}}));
  const auto& base = j["participants"]["tandem-base-uav"];
  EXPECT_EQ(base["reported"], true);
  EXPECT_EQ(base["ok"], true);
  EXPECT_EQ(base["message"], "done");
  EXPECT_EQ(base["steps"], 10000);
  EXPECT_EQ(base["resends"], 6);
  EXPECT_EQ(base["dropped_samples"], 4);
  EXPECT_EQ(base["duplicate_samples"], 5);
  EXPECT_EQ(base["stale_samples"], 9);
  EXPECT_DOUBLE_EQ(base["deadline_miss_ratio"].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(base["mean_sample_age_s"].get<double>(), 0.125);
  EXPECT_FALSE(base.contains("lost"));
  // Never heard from, lost: only what is known.
  EXPECT_EQ(j["participants"]["tandem-cable-sim"], (nlohmann::json{{"reported", false}, {"lost", "lease expired"}}));
  ASSERT_EQ(j["commands"].size(), 1u);
  EXPECT_EQ(j["commands"][0]["command"], "disturb x step 0.5");
  EXPECT_EQ(j["commands"][0]["ack"]["step"], 40);  // the acknowledgement came first and was kept
  ASSERT_EQ(j["alarms"].size(), 1u);
  EXPECT_EQ(j["alarms"][0]["raised_at_step"], 2062);
  EXPECT_EQ(j["alarms"][0]["cleared_at_step"], nullptr);
  EXPECT_EQ(j["steps_missing"], 12);
  EXPECT_EQ(j["row_gaps"], (nlohmann::json{{"tool", 0}, {"base", 0}, {"cable", 7938}}));
  EXPECT_EQ(j["tool_on_catenary_estimate_steps"], 7938);
  EXPECT_EQ(j["rejoined"], nullptr);

  in.rejoined_at_step = 4200;
  in.rows_on_disk_before = 4100;
  in.wall_time_s = 0.0;
  j = report_extras(in, alarms, log);
  EXPECT_EQ(j["rejoined"], (nlohmann::json{{"at_step", 4200}, {"rows_on_disk_before", 4100}}));
  EXPECT_EQ(j["steps_per_s"], 0.0);
}

TEST(RunReport, ConsoleSummaryLines) {
  StreamAlarms alarms(50);
  CommandLog log;
  ReportInputs in = inputs();
  in.ok = true;
  in.error = "";
  const nlohmann::json extras = report_extras(in, alarms, log);
  ConsoleInputs c{"paper", "0123456789abcdef", 10000, "ehgo", {}, "", "/abs/runs/x"};
  c.metrics.steps = 10000;
  c.metrics.window_steps = 5001;
  c.metrics.rms_error_m = 0.5;
  c.metrics.max_error_m = 1.0;
  c.metrics.rms_error_5_10_m = 0.25;
  c.metrics.final_error_m = 0.125;
  EXPECT_EQ(console_summary(c, extras),
            "scenario paper (0123456789abcdef), realtime, 9988 of 10000 steps in 4.000 s (2500 steps/s, 2.5x real "
            "time)\n"
            "  ehgo rms 0.50000 m  max 1.00000 m  rms(5-10 s) 0.25000 m  final 0.12500 m\n"
            "  tandem-base-uav        dropped 4  duplicates 5  stale 9  resends 6  deadline misses 2/8 (worst 0.5000 s "
            "late)  max age 0.2500 s\n"
            "  tandem-cable-sim       no report (lost: lease expired)\n"
            "  tandem-tool-uav        dropped 4  duplicates 5  stale 9  resends 6  deadline misses 2/8 (worst 0.5000 s "
            "late)  max age 0.2500 s\n"
            "  ground station: dropped 3, duplicates 7\n"
            "run complete; results in /abs/runs/x\n");
  c.failure = "cannot write 'x/tool.csv': No space left on device";
  const std::string failed = console_summary(c, extras);
  EXPECT_NE(failed.find("\nRUN FAILED: cannot write 'x/tool.csv': No space left on device (partial results in "
                        "/abs/runs/x)\n"),
            std::string::npos);
  EXPECT_EQ(failed.find("run complete"), std::string::npos);
  in.operator_stop = true;
  c.failure = "";
  const std::string stopped = console_summary(c, report_extras(in, alarms, log));
  EXPECT_NE(stopped.find("\nstopped by the operator; results in /abs/runs/x\n"), std::string::npos);
}

TEST(RunReport, AParticipantThatNeverReportedShowsNoCounters) {
  // "deadline misses 0/0" read as a perfect run for a participant that never said anything.
  const nlohmann::json extras = report_extras(inputs(), StreamAlarms(50), CommandLog());
  const ConsoleInputs c{"paper", "0123456789abcdef", 10000, "ehgo", {}, "", "/abs/runs/x"};
  const std::string s = console_summary(c, extras);
  EXPECT_NE(s.find("\n  tandem-cable-sim       no report (lost: lease expired)\n"), std::string::npos) << s;
  EXPECT_EQ(s.find("deadline misses 0/0"), std::string::npos) << s;
}

TEST(RunReport, StepsRecordedLeaveOutTheStepsNeverRecorded) {
  // A rejoined real-time run: 20 000 steps released, 1 153 of them skipped (never recorded).
  ReportInputs in = inputs();
  in.steps = 20000;
  in.steps_recorded = 20000;  // released: recorded or skipped
  in.steps_missing = 1153;
  in.rejoined_at_step = 9000;
  in.rows_on_disk_before = 7847;
  const nlohmann::json j = report_extras(in, StreamAlarms(50), CommandLog());
  EXPECT_EQ(j["steps_recorded"], 20000 - 1153);
  EXPECT_EQ(j["steps_released"], 20000);
  EXPECT_EQ(j["completed"], true);  // the run reached its end
  const ConsoleInputs c{"paper", "0123456789abcdef", 20000, "ehgo", {}, "", "/abs/runs/x"};
  const std::string s = console_summary(c, j);
  EXPECT_EQ(s.rfind("scenario paper (0123456789abcdef), realtime, 18847 of 20000 steps in ", 0), 0u) << s;
}

TEST(RunReport, ManyAlarmsMakeAShortError) {
  // 32 alarms were one 3 KB line, printed three times (log, RUN FAILED, stderr).
  StreamAlarms alarms(5);
  std::array<std::int64_t, kStreams> last{0, 0, 0, 0};
  for (std::int64_t k = 1; k <= 16; ++k) {  // the cable stops and comes back 32 times
    last = {100 * k, 100 * k, 100 * k - 50, 100 * k};
    alarms.update(100 * k, last, {});
    last[2] = 100 * k;
    alarms.update(100 * k, last, {});
    last = {100 * k + 50, 100 * k + 50, 100 * k - 10, 100 * k + 50};
    alarms.update(100 * k + 50, last, {});
    last[2] = 100 * k + 50;
    alarms.update(100 * k + 50, last, {});
  }
  ASSERT_EQ(alarms.alarms().size(), 32u);
  const std::string e = alarms.completion_error();
  EXPECT_LT(e.size(), 400u) << e;
  EXPECT_EQ(e.rfind("completed with 32 alarm(s): step 100: no CableState from tandem-cable-sim since step 50", 0), 0u) << e;
  EXPECT_NE(e.find("; and 29 more (summary.json \"alarms\")"), std::string::npos) << e;
  EXPECT_EQ(alarms.to_json(0.001).size(), 32u);  // every one is kept there
}

/// The console inputs of an sf run of the paper with `steps` tracked steps, `window_steps` of them in the window.
ConsoleInputs sf_console(std::int64_t steps, std::int64_t window_steps) {
  ConsoleInputs c{"paper", "0123456789abcdef", 10000, "sf", {}, "", "/abs/runs/x"};
  c.metrics.steps = steps;
  c.metrics.window_steps = window_steps;
  return c;
}

TEST(RunReport, ConsoleSummaryNamesTheScenariosRmsWindow) {
  const nlohmann::json extras = report_extras(inputs(), StreamAlarms(50), CommandLog());
  ConsoleInputs c = sf_console(10000, 5001);
  c.metrics.rms_error_5_10_m = 0.25;
  c.metrics.window_start_s = 2.0;
  c.metrics.window_end_s = 8.0;
  EXPECT_NE(console_summary(c, extras).find("  rms(2-8 s) 0.25000 m  "), std::string::npos) << console_summary(c, extras);
  c.metrics.window_start_s = 2.5;
  c.metrics.window_end_s = 4.0;
  const std::string s = console_summary(c, extras);
  EXPECT_NE(s.find("  rms(2.5-4 s) 0.25000 m  "), std::string::npos) << s;
  EXPECT_EQ(s.find("5-10"), std::string::npos) << s;
}

TEST(RunReport, AnRmsWithoutAStepIsNotANumber) {
  // Stopped before the window (or shorter than it): the window RMS is n/a, not 0; before any tracked step, every
  // error is n/a.
  ConsoleInputs c = sf_console(3000, 0);
  c.metrics.rms_error_m = 0.5;
  c.metrics.max_error_m = 1.0;
  c.metrics.final_error_m = 0.125;
  const nlohmann::json extras = report_extras(inputs(), StreamAlarms(50), CommandLog());
  std::string s = console_summary(c, extras);
  EXPECT_NE(s.find("\n  sf   rms 0.50000 m  max 1.00000 m  rms(5-10 s) n/a  final 0.12500 m\n"), std::string::npos) << s;
  c.metrics.non_finite_values = 3000;
  s = console_summary(c, extras);
  EXPECT_NE(s.find("\n  sf   rms n/a  max n/a  rms(5-10 s) n/a  final n/a\n"), std::string::npos) << s;
}

// ---- run folder ----

TEST_F(StationFolder, GapsWrittenAsEmptyColumnsAndCounted) {
  io::RunFolderLock lock;
  OpenedFolder f = open_station_folder(dir() / "run", scenario(), kInfo, false, false, &lock);
  ASSERT_EQ(f.error, "");
  ASSERT_TRUE(f.recorder);
  EXPECT_TRUE(lock.held());
  EXPECT_EQ(nlohmann::json::parse(slurp(dir() / "run" / "run.json"))["run_id"], kInfo.run_id);
  // Real time, the cable simulator gone after step 1: the assembly releases steps 2.. without CableState.
  StepAssembler a({10, true, 2});
  for (std::int64_t k = 0; k < 8; ++k) {
    const core::StepRecord r = step_samples(k);
    a.file_base(r.base);
    a.file_tool(r.tool);
    a.file_telemetry(r.telemetry);
    if (k < 2) a.file_cable(r.cable);
  }
  const auto rows = a.release(false);
  ASSERT_EQ(rows.size(), 5u);  // 0..4: newest 7, margin 2
  EXPECT_EQ(write_rows(*f.recorder, rows), "");
  f.recorder->close();
  EXPECT_EQ(f.recorder->gaps().cable, 3);
  EXPECT_EQ(f.recorder->gaps().tool, 0);
  EXPECT_EQ(f.recorder->gaps().base, 0);
  EXPECT_EQ(line_count(dir() / "run" / "tool.csv"), 6u);
  EXPECT_EQ(line_count(dir() / "run" / "cable.csv"), 3u);
  // The cable force columns of base.csv are empty for the steps without CableState, and only those.
  std::istringstream base(slurp(dir() / "run" / "base.csv"));
  std::string line;
  std::getline(base, line);  // header
  for (int k = 0; k < 5; ++k) {
    ASSERT_TRUE(std::getline(base, line));
    EXPECT_EQ(line.rfind(std::to_string(k) + ",", 0), 0u) << line;
    EXPECT_EQ(empty_fields(line), k < 2 ? 0 : 2) << line;
  }
  EXPECT_FALSE(std::getline(base, line));
  EXPECT_EQ(f.recorder->metrics().steps, 5);
}

TEST_F(StationFolder, ACableStatusOtherThanOkStopsTheRunAtItsStep) {
  io::RunFolderLock lock;
  OpenedFolder f = open_station_folder(dir(), scenario(), kInfo, false, false, &lock);
  ASSERT_TRUE(f.recorder);
  core::StepRecord r = step_samples(3);
  r.cable.status = core::CableStatus::kTaut;
  EXPECT_EQ(write_rows(*f.recorder, {whole(step_samples(2)), whole(r)}),
            std::string("cable: ") + core::to_string(core::CableStatus::kTaut) + " at step 3");
}

TEST_F(StationFolder, ClaimRefusesAFolderHoldingARunUnlessItMayBeRejoined) {
  {
    io::RunFolderLock lock;
    OpenedFolder f = open_station_folder(dir(), scenario(), kInfo, false, false, &lock);
    ASSERT_TRUE(f.recorder);
    f.recorder->close();
    // In use: a second claim while this one holds the lock.
    io::RunFolderLock other;
    const FolderResult busy = claim_station_folder(dir(), true, false, &other);
    EXPECT_TRUE(busy.refused);
    EXPECT_NE(busy.error.find("in use"), std::string::npos) << busy.error;
  }
  io::RunFolderLock lock;
  FolderResult lockstep = claim_station_folder(dir(), false, false, &lock);
  EXPECT_TRUE(lockstep.refused);
  EXPECT_EQ(lockstep.error, "run folder '" + dir().string() +
                                "' already holds a run (tool.csv); use --overwrite or another --out");
  lock = io::RunFolderLock();
  EXPECT_EQ(claim_station_folder(dir(), false, true, &lock).error, "");  // --overwrite
  lock = io::RunFolderLock();
  EXPECT_EQ(claim_station_folder(dir(), true, false, &lock).error, "");  // real time with run.json: maybe ours
  // ... but only the run run.json names.
  RunInfo other = kInfo;
  other.run_id = "20260101-130000";
  OpenedFolder f = open_station_folder(dir(), scenario(), other, true, false, &lock);
  EXPECT_TRUE(f.refused);
  EXPECT_FALSE(f.recorder);
  EXPECT_EQ(f.error, dir().string() + " holds run 20260101-120000, not run 20260101-130000: pass another --out");
  // Not rejoining, a folder holding a run is refused there too.
  f = open_station_folder(dir(), scenario(), kInfo, false, false, &lock);
  EXPECT_TRUE(f.refused);
  EXPECT_NE(f.error.find("already holds a run (tool.csv)"), std::string::npos);
}

TEST_F(StationFolder, RejoinContinuesFromTheRowsOnDisk) {
  const fs::path run = dir() / "run", ref = dir() / "reference";
  const double err[] = {5.0, 1.0, 2.0, 3.0, 4.0, 0.5, 6.0, 7.0};
  {
    // The killed ground station: steps 0..5 written, then half a line of step 6.
    io::RunFolderLock lock;
    OpenedFolder f = open_station_folder(run, scenario(), kInfo, false, false, &lock);
    ASSERT_TRUE(f.recorder);
    std::vector<io::PartialRecord> rows;
    for (int k = 0; k < 6; ++k) rows.push_back(whole(step_samples(k, err[k])));
    ASSERT_EQ(write_rows(*f.recorder, rows), "");
    f.recorder->close();
  }
  {
    std::ofstream(run / "tool.csv", std::ios::app | std::ios::binary) << "6,0.006,1,2,0";
    std::ofstream(run / "cable.csv", std::ios::app | std::ios::binary) << "6,0.0";
  }
  {
    io::RunRecorder rec(ref, scenario());
    for (int k = 0; k < 8; ++k) rec.record(step_samples(k, err[k]));
  }
  io::RunFolderLock lock;
  ASSERT_EQ(claim_station_folder(run, true, false, &lock).error, "");
  OpenedFolder f = open_station_folder(run, scenario(), kInfo, true, false, &lock);
  ASSERT_EQ(f.error, "");
  ASSERT_TRUE(f.recorder);
  EXPECT_FALSE(f.refused);
  EXPECT_EQ(f.rows_on_disk, 6);  // steps 0..5; the half line of step 6 is cut
  io::TrackingMetrics m = f.recorder->metrics();
  EXPECT_EQ(m.steps, 6);
  EXPECT_DOUBLE_EQ(m.max_error_m, 5.0);
  EXPECT_DOUBLE_EQ(m.final_error_m, 0.5);
  EXPECT_DOUBLE_EQ(m.rms_error_m, std::sqrt((25.0 + 1 + 4 + 9 + 16 + 0.25) / 6.0));

  // The station continues from there: the assembly skips what is on disk and records steps 6 and 7.
  StepAssembler a({8, true, 2});
  a.continue_from(f.rows_on_disk);
  for (int k = 4; k < 8; ++k) {
    const core::StepRecord r = step_samples(k, err[k]);
    const Filed expect = k < 6 ? Filed::kDuplicate : Filed::kStored;
    EXPECT_EQ(a.file_base(r.base), expect) << k;
    a.file_tool(r.tool);
    a.file_cable(r.cable);
    a.file_telemetry(r.telemetry);
  }
  const auto rows = a.release(false);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].tool->step, 6);
  EXPECT_EQ(write_rows(*f.recorder, rows), "");
  f.recorder->close();
  EXPECT_EQ(a.steps_missing(), 0);
  m = f.recorder->metrics();
  EXPECT_EQ(m.steps, 8);
  EXPECT_DOUBLE_EQ(m.max_error_m, 7.0);
  EXPECT_DOUBLE_EQ(m.final_error_m, 7.0);
  // The continued folder holds what an uninterrupted recorder wrote, byte for byte.
  for (const char* file : {"tool.csv", "base.csv", "cable.csv"}) EXPECT_EQ(slurp(run / file), slurp(ref / file)) << file;
}

}  // namespace
}  // namespace tandem::ground_station
