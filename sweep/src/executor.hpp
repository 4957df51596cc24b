#pragma once
// The sweep's runs on N threads, with the progress display. Each run is independent and deterministic; the rows
// come back in completion order through on_row, one at a time.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "tandem/core/scenario.hpp"
#include "tandem/sweep/results.hpp"
#include "tandem/sweep/spec.hpp"

namespace tandem::sweep {

struct PreparedRun {
  std::int64_t id{0};
  std::vector<std::string> values;         // results.csv texts, one per value column
  std::optional<core::Scenario> scenario;  // nullopt: refused by the scenario checks
  std::string refusal;
};

struct ExecOptions {
  int jobs{1};
  Limits limits{};
  std::optional<std::filesystem::path> keep_runs_dir;  // --keep-runs: DIR/runs
  std::int64_t shard_total{0};                         // runs of this shard, done before included
  std::int64_t done_before{0};                         // rows already in results.csv (--resume)
  std::int64_t failed_before{0};
  bool terminal{false};                                // a progress bar on stderr, else plain lines
};

struct ExecStats {
  std::int64_t done{0};  // this session
  std::int64_t failed{0};
  double wall_s{0.0};
  bool interrupted{false};
};

/// Runs `runs` until all are done or `interrupt` becomes true (then the runs in flight are abandoned, not
/// recorded). on_row(id, line, status) is called under a lock; an exception from it (a failed write) stops the
/// sweep and is rethrown here after every thread has stopped.
ExecStats execute(const std::vector<PreparedRun>& runs, const ExecOptions& options, const std::atomic<bool>& interrupt,
                  const std::function<void(std::int64_t, const std::string&, RunStatus)>& on_row);

/// The CPUs this process may run on (sched_getaffinity: what Slurm or taskset grants), at least 1.
int available_cpus();

}  // namespace tandem::sweep
