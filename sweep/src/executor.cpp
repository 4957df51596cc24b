#include "executor.hpp"

#include <sched.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <mutex>
#include <thread>

#include "tandem/io/recorder.hpp"
#include "tandem/sweep/evaluate.hpp"

namespace tandem::sweep {

namespace {

using Clock = std::chrono::steady_clock;

std::string duration_text(double s) {
  char buf[32];
  if (s < 100) std::snprintf(buf, sizeof buf, "%.0f s", s);
  else if (s < 6000) std::snprintf(buf, sizeof buf, "%.0f min", s / 60);
  else std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  return buf;
}

class Progress {
 public:
  explicit Progress(const ExecOptions& o) : o_(o), start_(Clock::now()), last_line_(start_) {}

  // done, failed: this session's.
  void show(std::int64_t done, std::int64_t failed, bool final) {
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    const std::int64_t all = o_.done_before + done, total = o_.shard_total;
    const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
    const std::string eta = rate > 0 && all < total ? duration_text(static_cast<double>(total - all) / rate) : "-";
    char line[200];
    std::snprintf(line, sizeof line, "%lld/%lld runs, %.1f runs/s, ETA %s, %lld failed", static_cast<long long>(all),
                  static_cast<long long>(total), rate, eta.c_str(), static_cast<long long>(o_.failed_before + failed));
    if (o_.terminal) {
      if (!final && Clock::now() - last_line_ < std::chrono::milliseconds(100)) return;  // ~10 redraws a second
      last_line_ = Clock::now();
      constexpr int kWidth = 30;
      const int filled = total > 0 ? static_cast<int>(kWidth * all / total) : kWidth;
      std::fprintf(stderr, "\r\033[K[%s%s] %s%s", std::string(filled, '#').c_str(), std::string(kWidth - filled, '.').c_str(),
                   line, final ? "\n" : "");
    } else {
      // Plain lines for a log file: every tenth of the runs or every 10 s, and at the end.
      const std::int64_t tenth = std::max<std::int64_t>(1, total / 10);
      const bool step = all / tenth != last_tenth_;
      if (final ? all == last_shown_ : !step && Clock::now() - last_line_ < std::chrono::seconds(10)) return;
      last_tenth_ = all / tenth;
      last_shown_ = all;
      last_line_ = Clock::now();
      std::fprintf(stderr, "tandem-sweep: %s\n", line);
    }
    std::fflush(stderr);
  }

 private:
  const ExecOptions& o_;
  Clock::time_point start_, last_line_;
  std::int64_t last_tenth_{0};
  std::int64_t last_shown_{-1};
};

RunOutcome run_one(const PreparedRun& run, const ExecOptions& o, const std::atomic<bool>* halt) {
  if (!run.scenario) {
    RunOutcome r;
    r.status = RunStatus::kRefused;
    r.reason = run.refusal;
    return r;
  }
  // The sweep's one turn of the dimension into a type (a sweep is over its base scenario's dimension).
  return core::with_dimension(run.scenario->dimension, [&](auto d) {
    using D = decltype(d);
    if (!o.keep_runs_dir) return execute_run_of<D>(*run.scenario, o.limits, halt, {});
    // --keep-runs: the run's rows and summary, as tandem-sim writes them.
    const std::filesystem::path dir = *o.keep_runs_dir / std::to_string(run.id);
    io::BasicRunRecorder<D> rec(dir, *run.scenario);
    const RunOutcome r =
        execute_run_of<D>(*run.scenario, o.limits, halt, [&](const typename D::StepRecord& s) { rec.record(s); });
    rec.close();
    const std::string name = core::to_string(run.scenario->tool.controller);
    nlohmann::json extra = {{"runner", "tandem-sweep"}, {"run", run.id}, {"status", to_string(r.status)}, {"reason", r.reason}};
    extra.update(io::recorder_summary(rec, *run.scenario));
    io::write_summary(dir, *run.scenario, {{name, rec.metrics()}}, extra);
    return r;
  });
}

}  // namespace

int available_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1u, std::thread::hardware_concurrency());
}

ExecStats execute(const std::vector<PreparedRun>& runs, const ExecOptions& o, const std::atomic<bool>& interrupt,
                  const std::function<void(std::int64_t, const std::string&, RunStatus)>& on_row) {
  ExecStats stats;
  const auto t0 = Clock::now();
  std::atomic<std::size_t> next{0};
  std::atomic<bool> halt{false};  // interrupt, or a failed write: no new run starts, runs in flight stop
  std::mutex m;
  std::condition_variable cv;
  std::exception_ptr failure;
  std::int64_t finished = 0;  // threads that have left their loop (under m)

  const auto worker = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= runs.size() || halt.load() || interrupt.load()) break;
      try {
        const RunOutcome r = run_one(runs[i], o, &halt);
        const std::string line = results_row(runs[i].id, runs[i].values, r);
        std::lock_guard<std::mutex> lock(m);
        on_row(runs[i].id, line, r.status);
        ++stats.done;
        if (is_failure(r.status)) ++stats.failed;
      } catch (const RunInterrupted&) {
        break;
      } catch (...) {
        std::lock_guard<std::mutex> lock(m);
        if (!failure) failure = std::current_exception();
        halt = true;
        break;
      }
      cv.notify_one();
    }
    std::lock_guard<std::mutex> lock(m);
    ++finished;
    cv.notify_one();
  };

  const int n = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(std::max(1, o.jobs)), std::max<std::size_t>(1, runs.size())));
  Progress progress(o);  // its clock starts with the first run
  std::vector<std::thread> threads;
  for (int t = 0; t < n; ++t) threads.emplace_back(worker);
  {
    std::unique_lock<std::mutex> lock(m);
    while (finished < n) {
      cv.wait_for(lock, std::chrono::milliseconds(200));
      if (interrupt.load()) halt = true;  // the runs in flight stop at their next poll
      progress.show(stats.done, stats.failed, false);
    }
    progress.show(stats.done, stats.failed, true);
  }
  for (auto& th : threads) th.join();
  stats.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  stats.interrupted = interrupt.load() && stats.done < static_cast<std::int64_t>(runs.size());
  if (failure) std::rethrow_exception(failure);
  return stats;
}

}  // namespace tandem::sweep
