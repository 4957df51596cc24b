// tandem-sweep: runs a sweep of a scenario (a grid of values, Monte Carlo draws) in process, on N threads, into
// one folder: results.csv, sweep.json and the figures. `tandem-sweep merge` joins the folders of its shards.
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "executor.hpp"
#include "sweep_files.hpp"
#include "tandem/io/out_file.hpp"
#include "tandem/io/run_folder.hpp"
#include "tandem/sweep/plan.hpp"

namespace {

namespace fs = std::filesystem;
using namespace tandem;
using namespace tandem::sweep;

constexpr const char* kUsage =
    "usage: tandem-sweep SWEEP.yaml --out DIR [--jobs N] [--shard I/N] [--resume] [--overwrite] [--keep-runs]\n"
    "       tandem-sweep merge DIR... --out OUT [--overwrite]\n"
    "\n"
    "Runs every run of the sweep SWEEP.yaml (a base scenario, grid axes over its keys, Monte Carlo draws; the\n"
    "format is in docs/ARCHITECTURE.md, \"Sweeps\") in this process, on N threads (default: every CPU this\n"
    "process may use), each run deterministic. Every run's scenario goes through the scenario loader before\n"
    "any runs: a bad key or value stops the sweep (exit 2), naming the entry. A sweep is over one dimension,\n"
    "its base scenario's: a dimension: 3 scenario runs the 3-D models (the same columns, the errors in space),\n"
    "and 'dimension' is not a key a sweep sets. Writes into DIR:\n"
    "  results.csv   one row per run: its values, status (ok, saturated, diverged, refused, error), metrics\n"
    "  sweep.json    the sweep, its seed and hash, the version, timings, counts of each status\n"
    "  *.png, *.gp   figures (gnuplot): metrics.png (one axis), heatmap.png (two), mc_rms.png (Monte Carlo)\n"
    "  runs/<id>/    tool.csv, base.csv, cable.csv, run.mcap, summary.json of each run (only with --keep-runs)\n"
    "--shard I/N   only the runs whose id is I-1 modulo N; join the N folders with tandem-sweep merge\n"
    "--resume      continue an interrupted sweep in DIR (same sweep file, base scenario and shard)\n"
    "--overwrite   replace the sweep DIR holds: remove what it wrote (sweep.json lists it), nothing else\n"
    "Ctrl-C (or SIGTERM) stops it: the runs in flight are dropped, results.csv keeps the finished ones.\n"
    "exit status: 0 every run done (whatever their status), 1 an output could not be written, 2 bad command\n"
    "line, sweep file or folder, 130 / 143 interrupted by SIGINT / SIGTERM (continue with --resume)\n";

std::atomic<bool> g_interrupt{false};  // set by the signal handler only
std::atomic<int> g_signal{0};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free);

extern "C" void on_signal(int sig) {
  g_signal.store(sig);
  g_interrupt.store(true);
}

int usage_error(const std::string& msg) {
  std::cerr << "tandem-sweep: " << msg << "\n\n" << kUsage;
  return 2;
}

struct Options {
  std::string sweep_file, out;
  int jobs{0};
  Shard shard;
  bool resume{false}, overwrite{false}, keep_runs{false};
};

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (!args.empty() && args[0] == "merge") return merge_main(std::vector<std::string>(args.begin() + 1, args.end()));
  Options o;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    const auto value = [&]() -> const std::string* { return i + 1 < args.size() ? &args[++i] : nullptr; };
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return 0;
    } else if (a == "--out" || a == "--jobs" || a == "--shard") {
      const std::string* v = value();
      if (!v) return usage_error(a + " needs a value");
      if (a == "--out") {
        o.out = *v;
      } else if (a == "--jobs") {
        try {
          std::size_t used = 0;
          o.jobs = std::stoi(*v, &used);
          if (used != v->size() || o.jobs < 1 || o.jobs > 1024) throw std::invalid_argument("range");
        } catch (const std::exception&) {
          return usage_error("--jobs '" + *v + "': must be an integer in 1..1024");
        }
      } else {
        try {
          o.shard = parse_shard(*v);
        } catch (const std::invalid_argument& e) {
          return usage_error(e.what());
        }
      }
    } else if (a == "--resume") {
      o.resume = true;
    } else if (a == "--overwrite") {
      o.overwrite = true;
    } else if (a == "--keep-runs") {
      o.keep_runs = true;
    } else if (!a.empty() && a[0] == '-') {
      return usage_error("unknown option '" + a + "'");
    } else if (o.sweep_file.empty()) {
      o.sweep_file = a;
    } else {
      return usage_error("more than one sweep file given ('" + a + "')");
    }
  }
  if (o.sweep_file.empty()) return usage_error("no sweep file given");
  if (o.out.empty()) return usage_error("--out DIR is required");
  if (o.resume && o.overwrite) return usage_error("--resume and --overwrite exclude each other");
  if (o.jobs == 0) o.jobs = available_cpus();

  const auto t0 = std::chrono::steady_clock::now();
  const char* const iso_utc = "%Y-%m-%dT%H:%M:%SZ";
  const std::string started = io::time_now(iso_utc, true);
  // 1. The sweep and every run's scenario, before anything is created or run.
  std::optional<SweepPlan> plan;
  try {
    plan.emplace(load_sweep(o.sweep_file));
  } catch (const std::exception& e) {
    std::cerr << "tandem-sweep: " << e.what() << "\n";
    return 2;
  }
  // From here on a signal stops the sweep cleanly (during the preparation too: nothing runs then).
  std::signal(SIGPIPE, SIG_IGN);
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  const fs::path dir(o.out);
  io::RunFolderLock lock;  // held to the end: no other sweep writes into DIR meanwhile
  nlohmann::json sj_written;
  ResultsTable table;
  table.header = results_header(plan->value_columns(), plan->window_column());
  try {
    lock = io::lock_run_folder(dir);
    std::string note;
    if (o.resume) table = read_for_resume(dir, *plan, o.shard, &note);
    else settle_fresh_folder(dir, o.overwrite, true);
    // What this sweep writes into DIR (and, resumed, what it wrote before): what --overwrite removes.
    const nlohmann::json before = o.resume ? written_in(dir) : nlohmann::json::object();
    sj_written = {{"files", before.value("files", nlohmann::json::array())},
                  {"kept_runs", o.keep_runs || before.value("kept_runs", false)}};
    add_written(sj_written, {kSweepJsonFile, kResultsFile});
    if (!note.empty()) std::cerr << "tandem-sweep: " << note << "\n";
  } catch (const std::exception& e) {
    std::cerr << "tandem-sweep: " << e.what() << "\n";
    return 2;
  }
  const std::int64_t in_shard = o.shard.size(plan->total_runs());
  std::vector<PreparedRun> runs;
  std::int64_t refused = 0, failed_before = 0;
  for (const auto& [id, row] : table.rows) {
    const auto f = split_csv(std::string_view(row).substr(0, row.size() - 1));
    if (is_failure(*parse_status(f[f.size() - 11]))) ++failed_before;
  }
  for (std::int64_t id = o.shard.index - 1; id < plan->total_runs(); id += o.shard.count) {
    if (table.rows.count(id)) continue;
    PreparedRun r;
    r.id = id;
    for (const auto& v : plan->values(id)) r.values.push_back(v.text);
    r.scenario = plan->scenario(id, &r.refusal);
    if (!r.scenario) ++refused;
    runs.push_back(std::move(r));
  }
  const double prepare_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (refused > 0) {
    const auto first = std::find_if(runs.begin(), runs.end(), [](const PreparedRun& r) { return !r.scenario; });
    std::cerr << "tandem-sweep: " << refused << " of " << runs.size() << " runs refused by the scenario checks, recorded "
              << "as refused (first: run " << first->id << ": " << first->refusal << ")\n";
  }

  // 2. sweep.json, then results.csv (header and any resumed rows), then the runs.
  nlohmann::json sj = {{"tool", "tandem-sweep"}, {"version", version()}, {"sweep_file", fs::absolute(o.sweep_file).string()},
                       {"base_scenario", fs::absolute(plan->spec().scenario_path).string()},
                       {"sweep_hash", plan->sweep_hash()}, {"identity", plan->identity()},
                       {"seed", plan->spec().monte_carlo ? nlohmann::json(plan->spec().monte_carlo->seed) : nlohmann::json()},
                       {"columns", plan->value_columns()}, {"window_column", plan->window_column()},
                       {"runs_total", plan->total_runs()}, {"shard", o.shard.text()}, {"runs_in_shard", in_shard},
                       {"files", sj_written["files"]}, {"kept_runs", sj_written["kept_runs"]}};
  const auto write_sweep_json = [&](bool complete, const nlohmann::json& timings) {
    sj["complete"] = complete;
    sj["runs_recorded"] = table.rows.size();
    sj["status_counts"] = status_counts(table);
    sj["timings"] = timings;
    io::write_file_atomically(dir / kSweepJsonFile, sj.dump(2) + "\n");
  };
  ExecStats stats;
  try {
    write_sweep_json(false, {{"started_utc", started}});
    io::write_file_atomically(dir / kResultsFile, results_text(table));
    io::OutFile results(dir / kResultsFile, io::OutFile::Mode::kAppend);
    ExecOptions eo;
    eo.jobs = o.jobs;
    eo.limits = plan->spec().limits;
    if (o.keep_runs) eo.keep_runs_dir = dir / kRunsFolder;
    eo.shard_total = in_shard;
    eo.done_before = static_cast<std::int64_t>(table.rows.size());
    eo.failed_before = failed_before;
    eo.terminal = ::isatty(STDERR_FILENO) == 1;
    // Each row reaches the file as its run finishes (in completion order): a killed sweep keeps its rows.
    stats = execute(runs, eo, g_interrupt, [&](std::int64_t id, const std::string& line, RunStatus) {
      results.write(line);
      results.flush();
      table.rows.emplace(id, line);
    });
    results.close();
    // The file in run order: the same bytes however many threads, shards or resumptions made it.
    io::write_file_atomically(dir / kResultsFile, results_text(table));
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const bool complete = static_cast<std::int64_t>(table.rows.size()) == in_shard;
    write_sweep_json(complete, {{"started_utc", started}, {"finished_utc", io::time_now(iso_utc, true)},
                                {"jobs", o.jobs}, {"prepare_s", prepare_s}, {"run_wall_s", stats.wall_s}, {"wall_s", wall},
                                {"runs_this_session", stats.done},
                                {"runs_per_s", stats.wall_s > 0 ? static_cast<double>(stats.done) / stats.wall_s : 0.0}});
    if (!complete) {
      std::cerr << "tandem-sweep: interrupted: " << table.rows.size() << " of " << in_shard << " runs in "
                << (dir / kResultsFile).string() << "; continue with --resume\n";
      return 128 + (g_signal.load() ? g_signal.load() : SIGINT);
    }
    write_figures_into(dir, sj, table, "tandem-sweep");
  } catch (const std::exception& e) {
    std::cerr << "tandem-sweep: " << e.what() << "\n";
    return 1;
  }
  const nlohmann::json counts = sj["status_counts"];
  std::string by_status;
  for (const auto& [k, v] : counts.items())
    if (v.get<int>() > 0) by_status += (by_status.empty() ? "" : ", ") + std::to_string(v.get<int>()) + " " + k;
  std::printf("sweep %s (%s): %zu runs (%s) in %.2f s, %d jobs, %.1f runs/s\nresults in %s\n", plan->spec().name.c_str(),
              plan->sweep_hash().c_str(), table.rows.size(), by_status.c_str(), stats.wall_s, o.jobs,
              stats.wall_s > 0 ? static_cast<double>(stats.done) / stats.wall_s : 0.0,
              fs::absolute(dir / kResultsFile).string().c_str());
  return 0;
}
