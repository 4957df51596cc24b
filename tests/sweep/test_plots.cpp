// Which figures a sweep gets, what their data hold, and that gnuplot draws them.
#include <gtest/gtest.h>

#include "sweep_test_util.hpp"
#include "tandem/io/plot.hpp"
#include "tandem/sweep/plots.hpp"

using namespace tandem;
using namespace tandem::sweep;
using tandem::sweep_test::SweepDir;
namespace sweep_test = tandem::sweep_test;

namespace {

nlohmann::json axis(const std::string& key, const std::vector<std::string>& values, bool log = false) {
  return {{"key", key}, {"scale", log ? "log" : "linear"}, {"values", values}};
}

RunOutcome ok(double rms) {
  RunOutcome r;
  r.steps = 100;
  r.metrics.steps = 100;
  r.metrics.window_steps = 50;
  r.metrics.rms_error_m = rms;
  r.metrics.max_error_m = 2 * rms;
  r.metrics.rms_error_5_10_m = rms;
  r.metrics.final_error_m = rms / 2;
  r.peak_tension_n = 30;
  r.peak_thrust_n = 40;
  r.peak_tilt_rad = 0.3;
  return r;
}

RunOutcome diverged(std::int64_t step) {
  RunOutcome r;
  r.status = RunStatus::kDiverged;
  r.event_step = step;
  r.steps = step + 1;
  return r;
}

std::vector<FigureScript> figures(const nlohmann::json& sweep, const ResultsTable& t, std::vector<std::string>* notes) {
  return figure_scripts(sweep, t, 0.001, [](const std::string& png) { return "'" + png + "'"; }, notes);
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

}  // namespace

TEST(Plots, OneAxisGivesTheMetricsAgainstItPerController) {
  const nlohmann::json sweep = {{"name", "eps"}, {"grid", {axis("tool.ehgo.epsilon_s", {"0.01", "0.001"}, true), axis("tool.controller", {"sf", "ehgo"})}}};
  ResultsTable t{results_header({"tool.ehgo.epsilon_s", "tool.controller"}, "rms_error_5_10_m"), {}};
  t.rows[0] = results_row(0, {"0.01", "sf"}, ok(0.18));
  t.rows[1] = results_row(1, {"0.01", "ehgo"}, ok(0.0094));
  t.rows[2] = results_row(2, {"0.001", "sf"}, ok(0.18));
  t.rows[3] = results_row(3, {"0.001", "ehgo"}, diverged(482));
  std::vector<std::string> notes;
  const auto f = figures(sweep, t, &notes);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_TRUE(notes.empty());
  EXPECT_EQ(f[0].png, "metrics.png");
  const std::string& g = f[0].script;
  EXPECT_NE(g.find("set logscale x\n"), std::string::npos);  // a log axis
  EXPECT_NE(g.find("set xrange [0.001:0.01]"), std::string::npos);
  EXPECT_NE(g.find("$ok0 << EOD\n0.001 0.18 0.18 0.36 0.09 30 40 0.3\n0.01 0.18"), std::string::npos) << g;
  EXPECT_NE(g.find("$ok1 << EOD\n0.01 0.0094 "), std::string::npos);
  EXPECT_NE(g.find("$failed1 << EOD\n0.001 0.482 1\nEOD"), std::string::npos) << g;  // diverged at 0.482 s
  EXPECT_EQ(count(g, "title 'ehgo'"), 8u);
}

TEST(Plots, AWindowWithoutAStepInAnyRunIsAnEmptyPanelThatSaysSo) {
  // Runs shorter than the metrics window: their window RMS is empty, which gnuplot cannot autoscale.
  const nlohmann::json sweep = {{"name", "short"}, {"grid", {axis("tool.ehgo.epsilon_s", {"0.01", "0.001"}, true), axis("tool.controller", {"sf"})}}};
  ResultsTable t{results_header({"tool.ehgo.epsilon_s", "tool.controller"}, "rms_error_5_10_m"), {}};
  RunOutcome a = ok(0.18), b = ok(0.2);
  a.metrics.window_steps = b.metrics.window_steps = 0;
  t.rows[0] = results_row(0, {"0.01", "sf"}, a);
  t.rows[1] = results_row(1, {"0.001", "sf"}, b);
  const auto f = figures(sweep, t, nullptr);
  ASSERT_EQ(f.size(), 1u);
  const std::string& g = f[0].script;
  EXPECT_NE(g.find("$ok0 << EOD\n0.001 0.2 NaN 0.4 0.1 30 40 0.3\n"), std::string::npos) << g;
  EXPECT_NE(g.find("set title 'RMS error 5-10 s [m]'\nset ylabel ''\nunset logscale y\nset yrange [0:1]\nset label 1 'no step "
                   "in the window' at graph 0.5,0.5 center\nplot "),
            std::string::npos) << g;
  EXPECT_EQ(count(g, "set label 1 'no step in the window'"), 1u);
  EXPECT_EQ(count(g, "set label 1 'no value'"), 0u);  // the other panels have values
  EXPECT_NE(g.find("unset label 1\nset yrange [*:*]\n"), std::string::npos);
}

TEST(Plots, TwoAxesGiveAHeatMapWithFailedCellsMarked) {
  const nlohmann::json sweep = {{"name", "eps_T"}, {"grid", {axis("tool.ehgo.epsilon_s", {"0.01", "0.001"}, true), axis("control_period_s", {"0.002", "0.001"}, true)}}};
  ResultsTable t{results_header({"tool.ehgo.epsilon_s", "control_period_s", "tool.controller"}, "rms_error_5_10_m"), {}};
  t.rows[0] = results_row(0, {"0.01", "0.002", "ehgo"}, ok(0.01));
  t.rows[1] = results_row(1, {"0.01", "0.001", "ehgo"}, ok(0.0094));
  t.rows[2] = results_row(2, {"0.001", "0.002", "ehgo"}, diverged(100));
  t.rows[3] = results_row(3, {"0.001", "0.001", "ehgo"}, diverged(482));
  const auto f = figures(sweep, t, nullptr);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].png, "heatmap.png");
  const std::string& g = f[0].script;
  // Cells in ascending order of each axis: x index 0 is epsilon = 0.001, y index 0 the period 0.001.
  EXPECT_NE(g.find("$cells0 << EOD\n0 0 NaN\n1 0 0.0094\n0 1 NaN\n1 1 0.01\nEOD"), std::string::npos) << g;
  EXPECT_NE(g.find("$status0 << EOD\n0 0 110 110 110 255\n1 0 0 0 0 0\n0 1 110 110 110 255\n1 1 0 0 0 0\nEOD"), std::string::npos) << g;
  EXPECT_NE(g.find("$marks0 << EOD\n0 1 D\n0 0 D\nEOD"), std::string::npos) << g;
  EXPECT_NE(g.find("set xtics ('0.001' 0, '0.01' 1)"), std::string::npos) << g;
}

TEST(Plots, MonteCarloGivesHistogramAndCdfPerController) {
  const nlohmann::json sweep = {{"name", "mc"}, {"grid", {axis("tool.controller", {"sf", "ehgo"})}}, {"monte_carlo", {{"runs", 3}}}};
  ResultsTable t{results_header({"tool.controller", "tool.mass_kg"}, "rms_error_5_10_m"), {}};
  const double rms[] = {0.2, 0.18, 0.19, 0.01, 0.009, 0.011};
  for (int i = 0; i < 6; ++i) t.rows[i] = results_row(i, {i < 3 ? "sf" : "ehgo", "1.5"}, ok(rms[i]));
  t.rows[6] = results_row(6, {"ehgo", "1.5"}, diverged(5));
  const auto f = figures(sweep, t, nullptr);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].png, "mc_rms.png");
  const std::string& g = f[0].script;
  // The CDF: each series' values sorted, i / n; the failed run is counted in the title, not drawn.
  EXPECT_NE(g.find("$cdf0 << EOD\n0.18 0.3333333333333333\n0.19 0.6666666666666666\n0.2 1\nEOD"), std::string::npos) << g;
  EXPECT_NE(g.find("$cdf1 << EOD\n0.009 0.3333333333333333\n0.01 0.6666666666666666\n0.011 1\nEOD"), std::string::npos) << g;
  EXPECT_NE(g.find("not shown: 1 diverged"), std::string::npos);
  EXPECT_NE(g.find("set logscale x"), std::string::npos);  // 0.009 to 0.2: log bins
}

TEST(Plots, TooManyAxesGiveANoteNotAFigure) {
  const nlohmann::json sweep = {{"name", "x"}, {"grid", {axis("a", {"1", "2"}), axis("b", {"1", "2"}), axis("c", {"1", "2"})}}};
  ResultsTable t{results_header({"a", "b", "c", "tool.controller"}, "rms_error_5_10_m"), {}};
  t.rows[0] = results_row(0, {"1", "1", "1", "ehgo"}, ok(0.1));
  std::vector<std::string> notes;
  EXPECT_TRUE(figures(sweep, t, &notes).empty());
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_EQ(notes[0], "no grid figure: 3 numeric axes (a figure shows one or two)");
}

TEST(Plots, GnuplotDrawsEachFigure) {
  SweepDir d;
  const nlohmann::json sweep = {{"name", "eps_T"}, {"grid", {axis("tool.ehgo.epsilon_s", {"0.01", "0.005", "0.001"}, true), axis("control_period_s", {"0.002", "0.001"}, true)}}};
  ResultsTable t{results_header({"tool.ehgo.epsilon_s", "control_period_s", "tool.controller"}, "rms_error_5_10_m"), {}};
  std::int64_t id = 0;
  for (const char* e : {"0.01", "0.005", "0.001"})
    for (const char* p : {"0.002", "0.001"}) t.rows[id] = results_row(id, {e, p, "ehgo"}, id == 4 ? diverged(3) : ok(0.01 + id)), ++id;
  for (const auto& sw : {sweep, nlohmann::json{{"name", "eps"}, {"grid", {sweep["grid"][0]}}},
                         nlohmann::json{{"name", "mc"}, {"grid", nlohmann::json::array()}, {"monte_carlo", {{"runs", 6}}}}}) {
    for (const FigureScript& f : figure_scripts(sw, t, 0.001, [&](const std::string& png) {
           std::string q;
           io::gnuplot_quoted(d.path() / png, &q, nullptr);
           return q;
         }, nullptr)) {
      sweep_test::write_file(d.path() / "f.gp", f.script);
      std::string why;
      if (!io::run_gnuplot(d.path() / "f.gp", d.path() / f.png, &why)) {
        if (why.find("cannot start gnuplot") != std::string::npos) GTEST_SKIP() << why;
        ADD_FAILURE() << f.png << ": " << why << "\n" << f.script;
      }
    }
  }
}

// A sweep of one axis in which no run failed: the panel of the failed runs has no point, which gnuplot cannot
// autoscale ("all points y value undefined"); it is an empty panel that says so.
TEST(Plots, OneAxisWithoutAFailedRunIsDrawn) {
  SweepDir d;
  const nlohmann::json sweep = {{"name", "mass"}, {"grid", {axis("tool.mass_kg", {"1.4", "1.6"}), axis("tool.controller", {"sf"})}}};
  ResultsTable t{results_header({"tool.mass_kg", "tool.controller"}, "rms_error_5_10_m"), {}};
  t.rows[0] = results_row(0, {"1.4", "sf"}, ok(0.18));
  t.rows[1] = results_row(1, {"1.6", "sf"}, ok(0.2));
  const auto f = figure_scripts(sweep, t, 0.001, [&](const std::string& png) {
    std::string q;
    io::gnuplot_quoted(d.path() / png, &q, nullptr);
    return q;
  }, nullptr);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_NE(f[0].script.find("set label 1 'no failed run' at graph 0.5,0.5 center\n"), std::string::npos) << f[0].script;
  sweep_test::write_file(d.path() / "f.gp", f[0].script);
  std::string why;
  if (!io::run_gnuplot(d.path() / "f.gp", d.path() / f[0].png, &why)) {
    if (why.find("cannot start gnuplot") != std::string::npos) GTEST_SKIP() << why;
    ADD_FAILURE() << why << "\n" << f[0].script;
  }
}
