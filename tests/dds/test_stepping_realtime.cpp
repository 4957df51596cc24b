// The stepping nodes written once over the dimension, in real time, on the in-memory bus (memory_bus.hpp): the
// step a node runs with the inputs it declares, the same code for the planar and the 3-D run. Before they were
// one node over D, the 3-D cable simulator and base were refused in real time (app::check_3d_scope): their
// inputs had no stale-stream policy, the 3-D base no catenary estimate.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <deque>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include "base_node.hpp"
#include "base_step.hpp"
#include "cable_node.hpp"
#include "cable_step.hpp"
#include "memory_bus.hpp"
#include "tandem/dds/stepping_shell.hpp"
#include "tandem/io/scenario_yaml.hpp"

namespace td = tandem::dds;
namespace tc = tandem::core;
namespace tcs = tandem::cable_sim;
namespace tbu = tandem::base_uav;
using tandem_test::MemoryLink;

namespace {

tc::Scenario load(const std::string& name) {
  return tandem::io::load_scenario(std::string(TANDEM_SOURCE_DIR) + "/deploy/scenarios/" + name);
}
tc::Scenario scenario_of(tc::Planar) { return load("paper.yaml"); }
tc::Scenario scenario_of(tc::Spatial) { return load("paper3d.yaml"); }
tc::Scenario dynamic_scenario_of(tc::Planar) { return load("dynamic_base.yaml"); }
tc::Scenario dynamic_scenario_of(tc::Spatial) { return load("dynamic_base3d.yaml"); }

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

/// tandem-base-uav's step and inputs (BaseNode<D>'s) in a shell of its own, fed by the test.
template <class D>
struct BaseProcess final : td::StepProcess {
  using VehicleSample = typename D::VehicleSample;
  using CableSample = typename D::CableSample;
  BaseProcess(const td::ShellConfig& cfg, spdlog::logger& log, const tc::Scenario& sc)
      : shell(cfg, sync, log), step_(tbu::BaseModel<D>::params(sc), sc.catenary(), cfg.steps),
        cable(shell.add_input<CableSample>(tbu::base_cable_input<D>(step_.reads_tool()))),
        tool(shell.add_input<VehicleSample>(tbu::base_tool_input<D>())) {}
  std::string unmatched_endpoints() const override { return ""; }
  void open_step(std::int64_t) override { states.push_back(step_.open()); }
  std::string step(std::int64_t k) override {
    const bool stale = cable.on_estimate();
    std::string error = step_.step(k, cable.sample(), &tool.sample(), stale);
    estimated.push_back(stale);
    if (stale) forces.push_back(step_.estimated().force_on_base_n);
    else forces.push_back(cable.sample().force_on_base_n);
    return error;
  }
  void resend_latest() override {}

  td::NodeSync sync;
  td::SteppingShell shell;
  tbu::BaseStep<D> step_;
  td::Input<CableSample>& cable;
  td::Input<VehicleSample>& tool;
  // The stepping thread's; read after run().
  std::vector<VehicleSample> states;
  std::vector<bool> estimated;
  std::vector<typename D::Vec> forces;  // the cable force on the base each step used
};

template <class D>
void expect_flies_on_the_catenary_estimate(D) {
  SCOPED_TRACE(D::kName);
  const tc::Scenario sc = dynamic_scenario_of(D{});
  ASSERT_EQ(sc.base.mode, tc::BaseMode::kDynamic);
  std::ostringstream logged;
  auto log = std::make_shared<spdlog::logger>("base", std::make_shared<spdlog::sinks::ostream_sink_mt>(logged));
  BaseProcess<D> p(realtime_config(td::Role::kBase, 50), *log, sc);
  MemoryLink link;
  // The tool's state and the cable's of step 0 (the cable at rest between the initial ends); then both stop.
  const tcs::CableLogicParams<D> cable_params = tcs::CableDimension<D>::params(sc);
  tcs::CableLogic<D> cable(cable_params);
  const typename D::VehicleSample tool0 =
      at_rest<D>(tc::VehicleId::kTool, cable_params.initial_tool_position_m);
  const typename D::CableSample cable0 = cable.step(p.step_.open(), tool0);
  p.shell.accept(p.tool, td::Verdict::kOk, tool0);
  p.shell.accept(p.cable, td::Verdict::kOk, cable0);
  ASSERT_EQ(p.shell.run(link, p), 0) << link.finished_message;
  ASSERT_EQ(p.forces.size(), 50u);
  const std::string want = std::string("no ") + td::Wire<D>::kCableType +
                           " from tandem-cable-sim since step 0: the plant holds the catenary estimate";
  EXPECT_NE(logged.str().find(want), std::string::npos) << want << " in:\n" << logged.str();
  // From step 3 on (3 - 0 > 2 steps) the base holds the quasi-static catenary force between where it is and where
  // the tool was last seen: the catenary's solution, computed here from the states the base opened each step with.
  for (std::size_t k = 0; k < p.forces.size(); ++k) {
    ASSERT_EQ(p.estimated[k], k >= 3) << k;
    if (!p.estimated[k]) continue;
    const auto cat = tc::solve_catenary(p.states[k].p_m, tool0.p_m, sc.catenary());
    ASSERT_EQ(cat.status, tc::CatenaryStatus::kOk) << k;
    for (int i = 0; i < D::kDimension; ++i) ASSERT_EQ(p.forces[k][i], cat.force_on_base_n[i]) << k;
    ASSERT_TRUE(p.states[k].p_m.allFinite()) << k;
  }
}

TEST(SteppingRealtime, TheDynamicBaseHoldsTheCatenaryEstimateWhenTheCableStopsInBothDimensions) {
  expect_flies_on_the_catenary_estimate(tc::Planar{});
  expect_flies_on_the_catenary_estimate(tc::Spatial{});
}

// Real time, the sample a step uses (td::realtime_sample): a reader catching up after a stall steps with its peers'
// samples of its own steps, not with later ones; a live vehicle stream late by a few periods is carried on at its
// velocity (a first-order hold), a stopped one stays where it was last seen, and a cable's sample is used as it came.
template <class D>
void expect_time_aligned_samples(D) {
  using V = typename D::VehicleSample;
  std::deque<V> recent;
  for (std::int64_t s = 5; s <= 10; ++s) {
    V v = at_rest<D>(tc::VehicleId::kTool, D::Vec::Constant(static_cast<double>(s)));
    v.step = s;
    v.v_mps = D::Vec::Constant(2.0);
    recent.push_back(v);
  }
  const double T = 0.001;
  // Behind its peer (it holds steps 5..10 and runs step 7): step 7's sample, exactly.
  EXPECT_EQ(td::realtime_sample(recent, 7, true, T).step, 7);
  EXPECT_EQ(td::realtime_sample(recent, 7, true, T).p_m, D::Vec::Constant(7.0));
  // Further behind than it holds: the oldest, not carried back.
  EXPECT_EQ(td::realtime_sample(recent, 2, true, T).p_m, D::Vec::Constant(5.0));
  // Ahead of its peer by 3 steps: step 10's position carried on 3 ms at 2 m/s; its step and velocity stay.
  const V ahead = td::realtime_sample(recent, 13, true, T);
  EXPECT_EQ(ahead.step, 10);
  EXPECT_EQ(ahead.v_mps, D::Vec::Constant(2.0));
  for (int i = 0; i < ahead.p_m.size(); ++i) EXPECT_NEAR(ahead.p_m[i], 10.0 + 2.0 * 0.003, 1e-12);
  // A stopped stream: where it was last seen.
  EXPECT_EQ(td::realtime_sample(recent, 13, false, T).p_m, D::Vec::Constant(10.0));
  // A cable's sample is not extrapolated.
  typename D::CableSample c{};
  c.step = 4;
  c.force_on_tool_n = D::Vec::Constant(3.0);
  const std::deque<typename D::CableSample> cables{c};
  EXPECT_EQ(td::realtime_sample(cables, 9, true, T).force_on_tool_n, D::Vec::Constant(3.0));
}

TEST(SteppingShellRealtime, AStepUsesItsOwnStepsSampleOrCarriesALateVehicleOnAtItsVelocity) {
  expect_time_aligned_samples(tc::Planar{});
  expect_time_aligned_samples(tc::Spatial{});
}

}  // namespace
