// Catenary solver timing. Target: one 2-D solve <= 200 ns median (Release).
// Run: build/bin/tandem-bench-catenary   (repetitions and the median are reported by default)
#include <cmath>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "tandem/core/catenary.hpp"

namespace {

using tandem::core::CatenaryParams;
using tandem::core::Vec2;
using tandem::core::Vec3;

struct Config {
  Vec2 base, tool;
};

// Tool positions spread over the reachable disc (slack >= 1 mm), base at the origin, paper cable.
std::vector<Config> configs(std::size_t n) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::vector<Config> v;
  while (v.size() < n) {
    const Vec2 t(10.0 * uni(rng), 10.0 * uni(rng));
    if (t.norm() < 10.0 - 1e-3) v.push_back({Vec2::Zero(), t});
  }
  return v;
}

void BM_Catenary2d_Paper(benchmark::State& state) {
  const CatenaryParams p{10.0, 0.5, 9.81};
  Vec2 tool(7.0, 2.0);
  for (auto _ : state) {
    benchmark::DoNotOptimize(tool);
    auto r = tandem::core::solve_catenary(Vec2::Zero(), tool, p);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_Catenary2d_Paper)->Repetitions(9)->ReportAggregatesOnly(true);

void BM_Catenary2d_Mixed(benchmark::State& state) {
  const CatenaryParams p{10.0, 0.5, 9.81};
  const std::vector<Config> cs = configs(1024);
  std::size_t i = 0;
  for (auto _ : state) {
    const Config& c = cs[i++ & 1023];
    auto r = tandem::core::solve_catenary(c.base, c.tool, p);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_Catenary2d_Mixed)->Repetitions(9)->ReportAggregatesOnly(true);

void BM_Catenary2d_Slack(benchmark::State& state) {
  // Very slack / near-vertical ends: the asymptotic branch of the solver.
  const CatenaryParams p{10.0, 0.5, 9.81};
  const Vec2 tools[] = {Vec2(1e-3, 0.0), Vec2(0.05, 4.0), Vec2(1e-6, -5.0), Vec2(0.2, -2.0)};
  std::size_t i = 0;
  for (auto _ : state) {
    auto r = tandem::core::solve_catenary(Vec2::Zero(), tools[i++ & 3], p);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_Catenary2d_Slack)->Repetitions(9)->ReportAggregatesOnly(true);

void BM_Catenary3d_Mixed(benchmark::State& state) {
  const CatenaryParams p{10.0, 0.5, 9.81};
  std::vector<Vec3> tools;
  for (const Config& c : configs(1024)) {
    const double phi = 0.37 * static_cast<double>(tools.size());
    tools.emplace_back(c.tool.x() * std::cos(phi), c.tool.x() * std::sin(phi), c.tool.y());
  }
  std::size_t i = 0;
  for (auto _ : state) {
    auto r = tandem::core::solve_catenary(Vec3::Zero(), tools[i++ & 1023], p);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_Catenary3d_Mixed)->Repetitions(9)->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
