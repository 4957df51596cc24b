// The tracking metrics accumulator against values computed by hand on a small series.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <optional>

#include "tandem/io/metrics.hpp"

using namespace tandem;

namespace {

/// A tool step at t_s whose tracking error q1^d - q1 is err_m; everything else finite.
void add(io::MetricsAccumulator& acc, double t_s, const core::Vec2& err_m,
         const std::optional<core::Vec2>& p_base_m = core::Vec2(0.0, 0.0)) {
  core::VehicleSample tool;
  tool.t_s = t_s;
  tool.p_m = core::Vec2(1.0, -2.0);
  core::ToolTelemetry tl;
  tl.p_desired_m = tool.p_m + err_m;
  tl.thrust_n = 40.0;
  acc.add(tool, tl, core::Vec2(0.5, -1.0), p_base_m);
}

/// Every field against its hand-computed value (doubles to within 4 ulp).
void expect_metrics(const io::TrackingMetrics& m, std::int64_t steps, std::int64_t non_finite, double rms,
                    double rms_window, double max, double final) {
  EXPECT_EQ(m.steps, steps);
  EXPECT_EQ(m.non_finite_values, non_finite);
  EXPECT_DOUBLE_EQ(m.rms_error_m, rms);
  EXPECT_DOUBLE_EQ(m.rms_error_5_10_m, rms_window);
  EXPECT_DOUBLE_EQ(m.max_error_m, max);
  EXPECT_DOUBLE_EQ(m.final_error_m, final);
}

}  // namespace

TEST(Metrics, EmptyAccumulatorTracksNothing) {
  const io::TrackingMetrics m = io::MetricsAccumulator().result();
  expect_metrics(m, 0, 0, 0.0, 0.0, 0.0, 0.0);
  EXPECT_FALSE(m.tracked());
  EXPECT_FALSE(m.window_tracked());
  EXPECT_EQ(m.window_start_s, 5.0);
  EXPECT_EQ(m.window_end_s, 10.0);
}

TEST(Metrics, RmsMaxAndFinalOfASmallSeriesByHand) {
  // t [s]:    2     5 (edge)  6    9.9999999999 (rounding of k T)  10 (edge)  12   13
  // |e| [m]:  2     3         4    1                               2          6    NaN base -> not tracked
  io::MetricsAccumulator acc;
  add(acc, 2.0, {0.0, 2.0});
  add(acc, 5.0, {3.0, 0.0});
  add(acc, 6.0, {0.0, -4.0});
  add(acc, 10.0 - 1e-10, {-1.0, 0.0});
  add(acc, 10.0, {0.0, 2.0});
  add(acc, 12.0, {3.6, 4.8});
  add(acc, 13.0, {1.0, 1.0}, core::Vec2(NAN, 0.0));
  // Whole run: 4 + 9 + 16 + 1 + 4 + 36 = 70 over 6 tracked steps; window 5..10 s, both edges in:
  // 9 + 16 + 1 + 4 = 30 over 4 steps; final: the last tracked step (the non-finite one does not count).
  expect_metrics(acc.result(), 7, 1, std::sqrt(70.0 / 6.0), std::sqrt(30.0 / 4.0), 6.0, 6.0);
  EXPECT_EQ(acc.result().window_steps, 4);
}

TEST(Metrics, TheWindowIsTheOneGiven) {
  io::MetricsAccumulator acc(1.0, 2.0);
  add(acc, 0.5, {3.0, 0.0});
  add(acc, 1.0, {0.0, 1.0});
  add(acc, 2.0, {0.0, 3.0});
  add(acc, 2.5, {4.0, 0.0});
  const io::TrackingMetrics m = acc.result();
  EXPECT_DOUBLE_EQ(m.rms_error_5_10_m, std::sqrt((1.0 + 9.0) / 2.0));
  EXPECT_DOUBLE_EQ(m.rms_error_m, std::sqrt((9.0 + 1.0 + 9.0 + 16.0) / 4.0));
  EXPECT_EQ(m.window_start_s, 1.0);
  EXPECT_EQ(m.window_end_s, 2.0);
}

TEST(Metrics, NonFinitePartsAreCountedNotTracked) {
  io::MetricsAccumulator acc;
  core::VehicleSample tool;
  tool.t_s = 6.0;
  core::ToolTelemetry tl;
  tl.p_desired_m = core::Vec2(1.0, 0.0);
  tl.thrust_n = NAN;
  acc.add(tool, tl, std::nullopt, std::nullopt);  // thrust
  tl.thrust_n = 1.0;
  tl.sigma_hat_mps2 = core::Vec2(0.0, INFINITY);
  acc.add(tool, tl, std::nullopt, std::nullopt);  // sigma_hat
  tl.sigma_hat_mps2 = core::Vec2::Zero();
  acc.add(tool, tl, core::Vec2(NAN, 0.0), std::nullopt);  // cable force on the tool
  acc.add(tool, tl, std::nullopt, std::nullopt);  // missing cable and base: tracked
  expect_metrics(acc.result(), 4, 3, 1.0, 1.0, 1.0, 1.0);
}

TEST(Metrics, JsonNamesThePaperWindowAndGivesItsBounds) {
  io::MetricsAccumulator paper;
  add(paper, 6.0, {0.0, 2.0});
  const nlohmann::json j = io::to_json(paper.result());
  EXPECT_EQ(j.at("rms_error_5_10_m").get<double>(), 2.0);
  EXPECT_EQ(j.at("rms_window_s"), nlohmann::json::array({5.0, 10.0}));
  EXPECT_FALSE(j.contains("rms_error_window_m"));

  io::MetricsAccumulator other(0.0, 3.0);
  add(other, 1.0, {0.0, 2.0});
  const nlohmann::json k = io::to_json(other.result());
  EXPECT_FALSE(k.contains("rms_error_5_10_m"));
  EXPECT_EQ(k.at("rms_error_window_m").get<double>(), 2.0);
  EXPECT_EQ(k.at("rms_window_s"), nlohmann::json::array({0.0, 3.0}));
}

TEST(Metrics, AValueWithoutAStepIsNull) {
  // A run that ends before the window: its RMS is null (not 0), the others are numbers.
  io::MetricsAccumulator early;
  add(early, 1.0, {0.0, 2.0});
  const nlohmann::json j = io::to_json(early.result());
  EXPECT_TRUE(j.at("rms_error_5_10_m").is_null());
  EXPECT_EQ(j.at("rms_error_m").get<double>(), 2.0);
  EXPECT_EQ(j.at("final_error_m").get<double>(), 2.0);
  // Only non-finite steps: nothing is tracked, every error is null.
  io::MetricsAccumulator none;
  add(none, 6.0, {0.0, 2.0}, core::Vec2(NAN, 0.0));
  const nlohmann::json k = io::to_json(none.result());
  for (const char* key : {"rms_error_m", "max_error_m", "rms_error_5_10_m", "final_error_m"})
    EXPECT_TRUE(k.at(key).is_null()) << key;
  EXPECT_EQ(k.at("steps"), 1);
  EXPECT_EQ(k.at("non_finite_values"), 1);
}
