// Controller steps and the whole in-process paper run (no file output): where the time goes.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "tandem/base_uav/base_logic.hpp"
#include "tandem/cable_sim/cable_logic.hpp"
#include "tandem/io/recorder.hpp"
#include "tandem/io/scenario_yaml.hpp"
#include "tandem/sim/lockstep.hpp"
#include "tandem/tool_uav/tool_logic.hpp"

using namespace tandem;

namespace {
const core::Scenario& paper() {
  static const core::Scenario s = io::load_scenario(std::string(TANDEM_SOURCE_DIR) + "/deploy/scenarios/paper.yaml");
  return s;
}

void controller_step(benchmark::State& state, core::ControllerKind kind) {
  const core::ControllerParams p = core::tool_uav_params(paper()).controller();
  auto ctl = core::make_controller(kind, p);
  core::ControlInput in;
  in.p_m = core::Vec2(5.0, 0.0);
  in.catenary_tension_n = core::Vec2(5.6, 24.5);
  ctl->reset(in);
  double t = 0.0;
  for (auto _ : state) {
    in.t_s = t;
    in.p_m.x() = 5.0 + 1e-3 * std::sin(t);
    const core::ControlOutput u = ctl->update(in);
    benchmark::DoNotOptimize(u);
    t += 1e-3;
  }
}
}  // namespace

static void BM_ControllerStepSf(benchmark::State& s) { controller_step(s, core::ControllerKind::kStateFeedback); }
static void BM_ControllerStepEhgo(benchmark::State& s) { controller_step(s, core::ControllerKind::kEhgo); }
BENCHMARK(BM_ControllerStepSf);
BENCHMARK(BM_ControllerStepEhgo);

// One tool step: catenary + EHGO update + plant RK4 (what tandem-tool-uav does per step).
static void BM_ToolLogicStep(benchmark::State& state) {
  tool_uav::ToolLogic<core::Planar> tool(core::tool_uav_params(paper()), core::ControllerKind::kEhgo);
  base_uav::BaseLogic<core::Planar> base(core::base_uav_params(paper()));
  cable_sim::CableLogic<core::Planar> cable(core::cable_sim_params(paper()));
  const core::CableSample c = cable.step(base.sample(), tool.sample());
  const core::VehicleSample b = base.sample();
  for (auto _ : state) benchmark::DoNotOptimize(tool.advance(b, c));
}
BENCHMARK(BM_ToolLogicStep);

// tandem-sim paper.yaml --controller ehgo without file output: 10 000 steps of 1 ms = 10 s simulated.
static void BM_PaperRunEhgo(benchmark::State& state) {
  for (auto _ : state) {
    const sim::RunResult r = sim::run_in_process<core::Planar>(paper(), core::ControllerKind::kEhgo, {});
    benchmark::DoNotOptimize(r);
  }
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(10.0 * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PaperRunEhgo)->Unit(benchmark::kMillisecond);

// The same with the recorder writing the three CSV files (to a temporary folder).
static void BM_PaperRunEhgoRecorded(benchmark::State& state) {
  const auto dir = std::filesystem::temp_directory_path() / "tandem-bench-run";
  for (auto _ : state) {
    io::RunRecorder rec(dir, paper());
    const sim::RunResult r = sim::run_in_process<core::Planar>(paper(), core::ControllerKind::kEhgo, [&](const core::StepRecord& s) { rec.record(s); });
    benchmark::DoNotOptimize(r);
  }
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_PaperRunEhgoRecorded)->Unit(benchmark::kMillisecond);

// tandem-sim paper3d.yaml --controller ehgo without file output: the 3-D models, 10 000 steps = 10 s simulated.
static void BM_Paper3dRun(benchmark::State& state) {
  static const core::Scenario s3 =
      io::load_scenario(std::string(TANDEM_SOURCE_DIR) + "/deploy/scenarios/paper3d.yaml");
  for (auto _ : state) {
    const sim::RunResult r = sim::run_in_process<core::Spatial>(s3, core::ControllerKind::kEhgo, {});
    benchmark::DoNotOptimize(r);
  }
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(10.0 * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Paper3dRun)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
