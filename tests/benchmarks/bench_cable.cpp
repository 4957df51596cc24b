// Lumped-mass cable cost: one 1 ms dynamics step (the simulation runs 10 000 of them within a
// 10 ms budget) and one discrete statics solve (init and reference forces).
#include <benchmark/benchmark.h>

#include <cmath>
#include <limits>

#include "tandem/core/cable.hpp"

namespace {

using tandem::core::CableEnds;
using tandem::core::CableParams;
using tandem::core::CableStatus;
using tandem::core::LumpedMassCable;
using tandem::core::Vec2;

CableParams paper(int segments, double ea) {
  CableParams p;  // L = 10 m, lambda = 0.5 kg/m, zeta = 0.05
  p.segments = segments;
  p.axial_stiffness_n = ea;
  return p;
}

// Paper scenario: base disturbed by 0.1 sin t in x and y, tool drifting away slowly.
void BM_CableStep(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  LumpedMassCable cable(paper(n, 1e5));
  if (cable.init_static(Vec2::Zero(), Vec2(5.0, 0.0)) != CableStatus::kOk) {
    state.SkipWithError("init_static failed");
    return;
  }
  const double dt = 1e-3;
  double t = 0.0;
  long k = 0;
  for (auto _ : state) {
    CableEnds e;
    const double s = std::sin(t), c = std::cos(t);
    e.p_base_m = Vec2(0.1 * s, 0.1 * s);
    e.v_base_mps = Vec2(0.1 * c, 0.1 * c);
    e.p_tool_m = Vec2(5.0 + 0.2 * t, 0.2 * t);
    e.v_tool_mps = Vec2(0.2, 0.2);
    auto out = cable.step(e, dt);
    benchmark::DoNotOptimize(out);
    // Wrap every 10 s of simulated time back to the start so the run length does not matter.
    if (++k == 10000) {
      k = 0;
      t = 0.0;
      cable.init_static(Vec2::Zero(), Vec2(5.0, 0.0));
    } else {
      t += dt;
    }
  }
  state.counters["substeps"] = cable.substeps(dt);
}
BENCHMARK(BM_CableStep)->Arg(10)->Arg(50);

void BM_CableStatics(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const CableParams p = paper(n, 1e5);
  int iterations = 0;
  for (auto _ : state) {
    auto s = tandem::core::solve_cable_statics(p, Vec2::Zero(), Vec2(7.0, 2.0));
    iterations = s.iterations;
    benchmark::DoNotOptimize(s);
  }
  state.counters["newton_iters"] = iterations;
}
BENCHMARK(BM_CableStatics)->Arg(10)->Arg(50);

void BM_CableStaticsInextensible(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const CableParams p = paper(n, std::numeric_limits<double>::infinity());
  for (auto _ : state) {
    auto s = tandem::core::solve_cable_statics(p, Vec2::Zero(), Vec2(7.0, 2.0));
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_CableStaticsInextensible)->Arg(10)->Arg(50);

}  // namespace

BENCHMARK_MAIN();
