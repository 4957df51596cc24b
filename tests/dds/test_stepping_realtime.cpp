// The stepping nodes written once over the dimension, in real time, on the in-memory bus (memory_bus.hpp): the
// step a node runs with the inputs it declares, the same code for the planar and the 3-D run. Before it was one
// node over D, the 3-D cable simulator was refused in real time (app::check_3d_scope); its inputs had no
// stale-stream policy of their own.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include "cable_node.hpp"
#include "cable_step.hpp"
#include "memory_bus.hpp"
#include "tandem/dds/stepping_shell.hpp"
#include "tandem/io/scenario_yaml.hpp"

namespace td = tandem::dds;
namespace tc = tandem::core;
namespace tcs = tandem::cable_sim;
using tandem_test::MemoryLink;

namespace {

tc::Scenario load(const std::string& name) {
  return tandem::io::load_scenario(std::string(TANDEM_SOURCE_DIR) + "/deploy/scenarios/" + name);
}
tc::Scenario scenario_of(tc::Planar) { return load("paper.yaml"); }
tc::Scenario scenario_of(tc::Spatial) { return load("paper3d.yaml"); }

/// A real-time shell: 2 ms steps, a stream stopped once its newest sample is 2 steps old.
td::ShellConfig realtime_config(td::Role role, std::int64_t steps) {
  td::ShellConfig cfg;
  cfg.role = role;
  cfg.mode = td::Mode::kRealtime;
  cfg.steps = steps;
  cfg.period_s = 0.002;
  cfg.stale_after_s = 0.004;
  cfg.peer_timeout_s = 5.0;
  return cfg;
}

/// tandem-cable-sim's step and inputs (CableNode<D>'s) in a shell of its own, fed by the test.
template <class D>
struct CableProcess final : td::StepProcess {
  using VehicleSample = typename D::VehicleSample;
  CableProcess(const td::ShellConfig& cfg, spdlog::logger& log, const tcs::CableLogicParams<D>& params)
      : shell(cfg, sync, log), step_(params),
        base(shell.add_input<VehicleSample>(tcs::cable_vehicle_input<D>(td::Role::kBase))),
        tool(shell.add_input<VehicleSample>(tcs::cable_vehicle_input<D>(td::Role::kTool))) {}
  std::string unmatched_endpoints() const override { return ""; }
  std::string step(std::int64_t k) override {
    std::string error = step_.step(k, base.sample(), tool.sample());
    results.push_back(step_.result());
    return error;
  }
  void resend_latest() override {}

  td::NodeSync sync;
  td::SteppingShell shell;
  tcs::CableStep<D> step_;
  td::Input<VehicleSample>& base;
  td::Input<VehicleSample>& tool;
  std::vector<typename D::CableSample> results;  // the stepping thread's; read after run()
};

template <class D>
typename D::VehicleSample at_rest(tc::VehicleId id, const typename D::Vec& p_m) {
  typename D::VehicleSample s;
  s.step = 0;
  s.vehicle = id;
  s.p_m = p_m;
  s.v_mps.setZero();
  return s;
}

template <class D>
void expect_runs_on_with_its_ends_held(D) {
  SCOPED_TRACE(D::kName);
  const tcs::CableLogicParams<D> params = tcs::CableDimension<D>::params(scenario_of(D{}));
  std::ostringstream logged;
  auto log = std::make_shared<spdlog::logger>("cable", std::make_shared<spdlog::sinks::ostream_sink_mt>(logged));
  td::ShellConfig cfg = realtime_config(td::Role::kCable, 50);
  cfg.tick_phase = 0.5;
  CableProcess<D> p(cfg, *log, params);
  MemoryLink link;
  // Both vehicles' states of step 0, the ends at rest where the cable was placed; then both streams stop.
  p.shell.accept(p.base, td::Verdict::kOk, at_rest<D>(tc::VehicleId::kBase, tcs::CableDimension<D>::initial_base_position_m(params)));
  p.shell.accept(p.tool, td::Verdict::kOk, at_rest<D>(tc::VehicleId::kTool, params.initial_tool_position_m));
  ASSERT_EQ(p.shell.run(link, p), 0) << link.finished_message;
  EXPECT_TRUE(link.finished_ok) << link.finished_message;
  // The run goes on to its end on the ends last seen, each stop named once with the node's note.
  ASSERT_EQ(p.results.size(), 50u);
  for (const char* who : {"tandem-base-uav", "tandem-tool-uav"}) {
    const std::string want = std::string("no ") + td::Wire<D>::kVehicleType + " from " + who + " since step 0";
    EXPECT_NE(logged.str().find(want), std::string::npos) << want << " in:\n" << logged.str();
  }
  EXPECT_NE(logged.str().find(": its end stays where it was"), std::string::npos) << logged.str();
  // Ends held at rest in the discrete static equilibrium: the cable stays at rest, its end forces holding its whole
  // weight lambda g L between them (the ends' half masses included) with nothing horizontal left over.
  const double weight = params.cable.lambda_kgpm * params.cable.length_m * params.gravity_mps2;
  for (std::size_t k = 0; k < p.results.size(); ++k) {
    const auto& c = p.results[k];
    ASSERT_EQ(c.status, tc::CableStatus::kOk) << k;
    ASSERT_EQ(c.step, static_cast<std::int64_t>(k));
    const typename D::Vec sum = c.force_on_base_n + c.force_on_tool_n;
    constexpr int up = D::kDimension - 1;
    EXPECT_NEAR(sum[up], -weight, 1e-6 * weight) << k;
    EXPECT_NEAR(sum.template head<up>().norm(), 0.0, 1e-6 * weight) << k;
  }
}

TEST(SteppingRealtime, TheCableRunsOnTheEndsLastSeenWhenBothVehicleStreamsStopInBothDimensions) {
  expect_runs_on_with_its_ends_held(tc::Planar{});
  expect_runs_on_with_its_ends_held(tc::Spatial{});
}

}  // namespace
