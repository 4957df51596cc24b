// The paper's scenario closed in one process: both controllers track, the EHGO better (Section V).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "tandem/io/recorder.hpp"
#include "tandem/io/scenario_yaml.hpp"
#include "tandem/sim/lockstep.hpp"

using namespace tandem;

namespace {

core::Scenario paper() { return io::load_scenario(std::string(TANDEM_SOURCE_DIR) + "/deploy/scenarios/paper.yaml"); }

io::TrackingMetrics run(const core::Scenario& s, core::ControllerKind kind, sim::RunResult* result = nullptr) {
  io::MetricsAccumulator acc;
  const sim::RunResult r = sim::run_in_process<core::Planar>(s, kind, [&](const core::StepRecord& rec) { acc.add(rec); });
  if (result) *result = r;
  return acc.result();
}

}  // namespace

TEST(PaperScenario, BothControllersTrackAndEhgoIsBetter) {
  const core::Scenario s = paper();
  sim::RunResult rs, re;
  const io::TrackingMetrics sf = run(s, core::ControllerKind::kStateFeedback, &rs);
  const io::TrackingMetrics eh = run(s, core::ControllerKind::kEhgo, &re);
  ASSERT_TRUE(rs.ok) << rs.error;
  ASSERT_TRUE(re.ok) << re.error;
  EXPECT_EQ(sf.steps, 10000);
  EXPECT_EQ(eh.non_finite_values, 0);
  EXPECT_EQ(sf.non_finite_values, 0);
  EXPECT_LE(eh.rms_error_m, 0.02);
  EXPECT_GE(sf.rms_error_m / eh.rms_error_m, 5.0);
  EXPECT_LT(sf.final_error_m, 0.05);
  EXPECT_LT(eh.final_error_m, 0.05);
  std::printf("SF rms %.5f max %.5f final %.5f | EHGO rms %.5f max %.5f final %.5f | ratio %.2f\n", sf.rms_error_m,
              sf.max_error_m, sf.final_error_m, eh.rms_error_m, eh.max_error_m, eh.final_error_m,
              sf.rms_error_m / eh.rms_error_m);
}

TEST(PaperScenario, EhgoEstimateFollowsTheTrueSigma) {
  const core::Scenario s = paper();
  double sum_sq = 0.0, sum_sq_true = 0.0;
  sim::run_in_process<core::Planar>(s, core::ControllerKind::kEhgo, [&](const core::StepRecord& r) {
    if (r.tool.t_s < 1.0) return;  // past the observer's transient
    sum_sq += (r.telemetry.sigma_hat_mps2 - r.telemetry.sigma_true_mps2).squaredNorm();
    sum_sq_true += r.telemetry.sigma_true_mps2.squaredNorm();
  });
  // The estimate explains most of the catenary's mismatch with the dynamic cable.
  EXPECT_LT(sum_sq, 0.05 * sum_sq_true);
}

TEST(PaperScenario, TwoRunsAreBitIdentical) {
  const core::Scenario s = paper();
  std::vector<double> a, b;
  auto collect = [](std::vector<double>& out) {
    return [&out](const core::StepRecord& r) {
      const double v[] = {r.tool.p_m.x(), r.tool.p_m.y(), r.tool.beta_rad, r.telemetry.thrust_n,
                          r.telemetry.torque_nm, r.telemetry.sigma_hat_mps2.x(), r.cable.force_on_tool_n.x(),
                          r.cable.force_on_tool_n.y(), r.cable.nodes_m[5].x(), r.base.p_m.y()};
      out.insert(out.end(), std::begin(v), std::end(v));
    };
  };
  sim::run_in_process<core::Planar>(s, core::ControllerKind::kEhgo, collect(a));
  sim::run_in_process<core::Planar>(s, core::ControllerKind::kEhgo, collect(b));
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
}

TEST(PaperScenario, TrimStartHasNoInitialTransient) {
  const core::Scenario s = paper();
  double max_err_first_100ms = 0.0;
  sim::run_in_process<core::Planar>(s, core::ControllerKind::kEhgo, [&](const core::StepRecord& r) {
    if (r.tool.t_s < 0.1) max_err_first_100ms = std::max(max_err_first_100ms, (r.telemetry.p_desired_m - r.tool.p_m).norm());
  });
  EXPECT_LT(max_err_first_100ms, 1e-3);
}
