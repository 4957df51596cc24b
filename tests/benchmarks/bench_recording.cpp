// What recording one step costs: the three CSV rows against the MCAP messages of run.mcap (JSON of every live
// channel, chunking, indexes, CRC-32), each writing to a temporary folder, on the 10 000 steps of the paper run
// (EHGO) computed once beforehand. Per-step time = the benchmark's time / 10 000.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <vector>

#include "tandem/io/csv_rows.hpp"
#include "tandem/io/live_recording.hpp"
#include "tandem/io/recorder.hpp"
#include "tandem/io/scenario_yaml.hpp"
#include "tandem/sim/lockstep.hpp"

using namespace tandem;

namespace {

const core::Scenario& paper() {
  static const core::Scenario s = io::load_scenario(std::string(TANDEM_SOURCE_DIR) + "/deploy/scenarios/paper.yaml");
  return s;
}
const std::vector<core::StepRecord>& steps() {
  static const std::vector<core::StepRecord> v = [] {
    std::vector<core::StepRecord> out;
    sim::run_in_process<core::Planar>(paper(), core::ControllerKind::kEhgo, [&](const core::StepRecord& s) { out.push_back(s); });
    return out;
  }();
  return v;
}
std::filesystem::path bench_dir() {
  const auto d = std::filesystem::temp_directory_path() / "tandem-bench-recording";
  std::filesystem::create_directories(d);
  return d;
}
/// Wall time per recorded step, in ns.
void per_step(benchmark::State& state) {
  state.counters["ns_per_step"] =
      benchmark::Counter(static_cast<double>(state.iterations() * steps().size()) * 1e-9,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

}  // namespace

// The three CSV rows of each step, as RunRecorder writes them.
static void BM_CsvRows(benchmark::State& state) {
  const auto dir = bench_dir();
  const int segments = paper().cable.segments;
  std::string b;
  std::uint64_t bytes = 0;
  for (auto _ : state) {
    io::OutFile tool(dir / "tool.csv", io::OutFile::Mode::kTruncate), base(dir / "base.csv", io::OutFile::Mode::kTruncate),
        cable(dir / "cable.csv", io::OutFile::Mode::kTruncate);
    bytes = 0;
    for (const core::StepRecord& r : steps()) {
      io::csv::tool_row(b, r.tool, r.telemetry, &r.cable.force_on_tool_n);
      tool.write(b);
      bytes += b.size();
      io::csv::base_row(b, r.base, &r.cable.force_on_base_n);
      base.write(b);
      bytes += b.size();
      io::csv::cable_row(b, r.cable, segments);
      cable.write(b);
      bytes += b.size();
    }
    tool.close();
    base.close();
    cable.close();
  }
  state.counters["bytes_per_step"] = static_cast<double>(bytes) / static_cast<double>(steps().size());
  per_step(state);
}
BENCHMARK(BM_CsvRows)->Unit(benchmark::kMillisecond);

// The JSON of every live channel of each step, without writing it.
static void BM_LiveJson(benchmark::State& state) {
  std::vector<io::live::Message> out;
  const io::live::Path path = io::live::planned_path(paper());
  std::uint64_t bytes = 0;
  for (auto _ : state) {
    bytes = 0;
    for (const core::StepRecord& r : steps()) {
      out.clear();
      io::live::encode_step(r, out, &path);
      for (const auto& m : out) bytes += m.json.size();
      benchmark::DoNotOptimize(out.data());
    }
  }
  state.counters["bytes_per_step"] = static_cast<double>(bytes) / static_cast<double>(steps().size());
  per_step(state);
}
BENCHMARK(BM_LiveJson)->Unit(benchmark::kMillisecond);

// run.mcap: the JSON, the MCAP records, chunks, message indexes, CRCs, the summary, the write(2)s.
static void BM_McapRecording(benchmark::State& state) {
  const auto dir = bench_dir();
  std::uint64_t bytes = 0;
  for (auto _ : state) {
    io::live::McapRecording rec(dir / "run.mcap", io::live::planned_path(paper()));
    for (const core::StepRecord& r : steps()) rec.record(r);
    rec.close();
    bytes = std::filesystem::file_size(dir / "run.mcap");
  }
  state.counters["bytes_per_step"] = static_cast<double>(bytes) / static_cast<double>(steps().size());
  per_step(state);
}
BENCHMARK(BM_McapRecording)->Unit(benchmark::kMillisecond);

// Everything a run writes per step: RunRecorder (CSV + run.mcap + metrics).
static void BM_RunRecorder(benchmark::State& state) {
  const auto dir = bench_dir() / "run";
  for (auto _ : state) {
    io::RunRecorder rec(dir, paper());
    for (const core::StepRecord& r : steps()) rec.record(r);
    rec.close();
  }
  per_step(state);
}
BENCHMARK(BM_RunRecorder)->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
  steps();  // the run itself is not measured
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  std::filesystem::remove_all(bench_dir());
  return 0;
}
