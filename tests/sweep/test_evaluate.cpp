// One run's outcome, checked against the rows the recorder writes for the same run (computed here from
// tool.csv and cable.csv, independently of the sweep's accumulators).
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "sweep_test_util.hpp"
#include "tandem/io/csv_rows.hpp"
#include "tandem/io/recorder.hpp"
#include "tandem/io/scenario_yaml.hpp"
#include "tandem/sweep/evaluate.hpp"

using namespace tandem;
using namespace tandem::sweep;
using tandem::sweep_test::SweepDir;
namespace sweep_test = tandem::sweep_test;

namespace {

struct Columns {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  std::vector<double> col(const std::string& name) const {
    const auto i = static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
    std::vector<double> out;
    for (const auto& r : rows) out.push_back(r.at(i));
    return out;
  }
};

Columns read_csv(const std::filesystem::path& p) {
  std::istringstream in(sweep_test::read_file(p));
  std::string line;
  Columns c;
  std::getline(in, line);
  for (const auto f : io::csv::split(line)) c.names.emplace_back(f);
  while (std::getline(in, line)) {
    std::vector<double> r;
    for (const auto f : io::csv::split(line)) r.push_back(f.empty() ? NAN : std::strtod(std::string(f).c_str(), nullptr));
    c.rows.push_back(r);
  }
  return c;
}

core::Scenario paper(const SweepDir& d) { return io::load_scenario(d.path() / "paper.yaml"); }

// The run's rows, with no divergence bound, into dir.
Columns recorded(const core::Scenario& s, const std::filesystem::path& dir) {
  io::RunRecorder rec(dir, s);
  execute_run_of<core::Planar>(s, Limits{1e300}, nullptr, [&](const core::StepRecord& r) { rec.record(r); });
  rec.close();
  return read_csv(dir / "tool.csv");
}

}  // namespace

TEST(Evaluate, MetricsAndPeaksAreThoseOfTheRecordedRows) {
  SweepDir d;
  const core::Scenario s = paper(d);
  const RunOutcome r = execute_run_of<core::Planar>(s, Limits{}, nullptr, {});
  ASSERT_EQ(r.status, RunStatus::kOk) << r.reason;
  EXPECT_EQ(r.steps, 10000);
  const Columns tool = recorded(s, d.path() / "run");
  const Columns cable = read_csv(d.path() / "run" / "cable.csv");
  double sum = 0, sum_w = 0, max = 0, tension = 0, thrust = 0, tilt = 0;
  int n_w = 0;
  const auto e = tool.col("error_m"), t = tool.col("t_s"), f = tool.col("thrust_n"), b = tool.col("beta_rad");
  const auto fx = tool.col("cable_fx_on_tool_n"), fy = tool.col("cable_fy_on_tool_n");
  for (std::size_t k = 0; k < e.size(); ++k) {
    sum += e[k] * e[k];
    max = std::max(max, e[k]);
    if (t[k] >= 5.0 - 1e-9 && t[k] <= 10.0 + 1e-9) sum_w += e[k] * e[k], ++n_w;
    tension = std::max(tension, std::hypot(fx[k], fy[k]));
    thrust = std::max(thrust, f[k]);
    tilt = std::max(tilt, std::abs(b[k]));
  }
  EXPECT_NEAR(r.metrics.rms_error_m, std::sqrt(sum / e.size()), 1e-15);
  EXPECT_NEAR(r.metrics.rms_error_5_10_m, std::sqrt(sum_w / n_w), 1e-15);
  EXPECT_EQ(r.metrics.max_error_m, max);
  EXPECT_EQ(r.metrics.final_error_m, e.back());
  EXPECT_NEAR(r.peak_tension_n, tension, 1e-12 * tension);
  EXPECT_EQ(r.peak_thrust_n, thrust);
  EXPECT_EQ(r.peak_tilt_rad, tilt);
  EXPECT_EQ(cable.rows.size(), e.size());
  // The paper's result (docs/MODEL.md): EHGO 0.0094 m RMS.
  EXPECT_NEAR(r.metrics.rms_error_m, 0.0094, 0.00005);
}

TEST(Evaluate, AnUnstableRunIsDivergedAtTheStepItsErrorLeavesTheBound) {
  // epsilon = T = 1 ms: the sampled closed loop is unstable (docs/MODEL.md, "Studies").
  SweepDir d;
  core::Scenario s = paper(d);
  s.tool.ehgo.epsilon_s = 0.001;
  const RunOutcome r = execute_run_of<core::Planar>(s, Limits{0.5}, nullptr, {});
  ASSERT_EQ(r.status, RunStatus::kDiverged);
  const Columns tool = recorded(s, d.path() / "run");
  const auto e = tool.col("error_m");
  const auto first = static_cast<std::int64_t>(std::find_if(e.begin(), e.end(), [](double v) { return v > 0.5; }) - e.begin());
  ASSERT_LT(first, static_cast<std::int64_t>(e.size()));
  EXPECT_EQ(*r.event_step, first);
  EXPECT_EQ(r.steps, first + 1);
  EXPECT_NE(r.reason.find("at step " + std::to_string(first)), std::string::npos) << r.reason;
  // The row says diverged and carries no metric, not a large number.
  const std::string row = results_row(0, {}, r);
  EXPECT_EQ(row.rfind("0,diverged," + std::to_string(first) + "," + std::to_string(first + 1) + ",,,,,,,,", 0), 0u) << row;
}

TEST(Evaluate, ASaturatedEstimateIsReportedFromItsFirstStep) {
  // sigma of the paper run peaks near 3 m/s^2; with the estimate limited to 1 m/s^2 it saturates.
  SweepDir d;
  core::Scenario s = paper(d);
  s.tool.ehgo.max_sigma_mps2 = 1.0;
  const RunOutcome r = execute_run_of<core::Planar>(s, Limits{}, nullptr, {});
  ASSERT_EQ(r.status, RunStatus::kSaturated) << r.reason;
  const Columns tool = recorded(s, d.path() / "run");
  const auto sx = tool.col("sigma_x_hat_mps2"), sy = tool.col("sigma_y_hat_mps2");
  std::int64_t first = -1, count = 0;
  for (std::size_t k = 0; k < sx.size(); ++k)
    if (std::abs(sx[k]) >= 1.0 || std::abs(sy[k]) >= 1.0) {
      if (first < 0) first = static_cast<std::int64_t>(k);
      ++count;
    }
  ASSERT_GE(first, 0);
  EXPECT_EQ(*r.event_step, first);
  EXPECT_NE(r.reason.find("max_sigma_mps2 from step " + std::to_string(first)), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find(std::to_string(count) + " steps in all"), std::string::npos) << r.reason;
  EXPECT_GT(r.metrics.rms_error_m, 0.0);  // it ran to the end: its metrics are the run's
  EXPECT_EQ(r.metrics.steps, 10000);
}

TEST(Evaluate, AStopRequestAbandonsTheRun) {
  SweepDir d;
  const std::atomic<bool> stop{true};
  EXPECT_THROW(execute_run_of<core::Planar>(paper(d), Limits{}, &stop, {}), RunInterrupted);
}

TEST(Evaluate, ARunThatThrowsIsAnError) {
  SweepDir d;
  core::Scenario s = paper(d);
  s.tool.initial_position_m = core::Vec2(12.0, 0.0);  // not validated: beyond the 10 m cable
  const RunOutcome r = execute_run_of<core::Planar>(s, Limits{}, nullptr, {});
  EXPECT_EQ(r.status, RunStatus::kError);
  EXPECT_FALSE(r.reason.empty());
  EXPECT_NE(results_row(0, {}, r).find(",error,,0,,,,,,,,"), std::string::npos);
}
