// tandem-sim: runs base, tool and cable in one process by direct calls (deterministic; the reference
// for the distributed run) and writes a run folder.
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "tandem/core/controller_kind.hpp"
#include "tandem/io/plot.hpp"
#include "tandem/io/recorder.hpp"
#include "tandem/io/run_folder.hpp"
#include "tandem/io/scenario_yaml.hpp"
#include "tandem/sim/lockstep.hpp"

namespace {

constexpr const char* kUsage =
    "usage: tandem-sim SCENARIO [--controller sf|ehgo|both] [--out DIR] [--overwrite]\n"
    "\n"
    "Runs the base UAV, the tool UAV and the lumped-mass cable of SCENARIO (YAML) in one process, in the\n"
    "same step order as the distributed lockstep run, and writes into DIR (default a new folder\n"
    "runs/sim-<name>-<date>-<time>-XXXXXX):\n"
    "  tool.csv, base.csv, cable.csv   one row per control step\n"
    "  run.mcap                        every live channel at each step, for Foxglove (docs/ARCHITECTURE.md)\n"
    "  summary.json                    tracking metrics per controller and every parameter used\n"
    "  tracking.png                    x, y tracking and the tracking errors (needs gnuplot)\n"
    "A dimension: 3 scenario runs the 3-D models (tool.csv with z, the attitude, three torques; tracking.png\n"
    "with x, y, z, the error norm and the path from above and from the side; run.mcap with the same channels in\n"
    "their 3-D form: positions x, y, z, attitudes as quaternions, the scene in the run's own axes, z up).\n"
    "With --controller both, the SF and EHGO runs go into DIR/sf and DIR/ehgo.\n"
    "Without --controller, the scenario's tool.controller runs; summary.json's parameters name the one that ran.\n"
    "DIR is refused when another run is writing into it, or when it already holds a run (tool.csv,\n"
    "summary.json or run.json) unless --overwrite is given.\n"
    "exit status: 0 run completed, 1 run failed (a step failed, or an output could not be written: the\n"
    "message names the file and the OS error), 2 bad command line, scenario or run folder\n";

int usage_error(const std::string& msg) {
  std::cerr << "tandem-sim: " << msg << "\n\n" << kUsage;
  return 2;
}

using tandem::core::Planar;
using tandem::core::Spatial;

/// What tandem-sim writes of a run of dimension D beside the run folder of io::BasicRunRecorder<D> (and what
/// summary.json adds of it, io::recorder_summary): the figure (planar: x, y and the errors; 3-D: x, y, z, the error
/// norm, the path with the cable at five instants of the last controller's run).
template <class D>
struct Outputs;

template <>
struct Outputs<Planar> {
  void begin() {}
  void record(const tandem::core::StepRecord&, long long) {}
  bool plot(const std::filesystem::path& png, const std::map<std::string, std::filesystem::path>& runs,
            std::string* why) const {
    return tandem::io::write_tracking_plot(png, runs, why);
  }
};

template <>
struct Outputs<Spatial> {
  std::vector<std::vector<tandem::core::Vec3>> cable_snapshots;  // the figure's cable
  void begin() { cable_snapshots.clear(); }  // the last controller's run, at five instants
  void record(const tandem::core::StepRecord3& s, long long steps) {
    const long long every = std::max(1LL, steps / 4);
    if (s.step % every == 0 || s.step + 1 == steps) cable_snapshots.push_back(s.cable.nodes_m);
  }
  bool plot(const std::filesystem::path& png, const std::map<std::string, std::filesystem::path>& runs,
            std::string* why) const {
    return tandem::io::write_tracking_plot3(png, runs, cable_snapshots, why);
  }
};

}  // namespace

int main(int argc, char** argv) {
  using namespace tandem;
  // A write beyond a file-size limit (ulimit -f) must fail with EFBIG, naming the file as a full disk does, instead
  // of killing the process (SIGXFSZ, exit 153, no message, no summary.json).
  std::signal(SIGXFSZ, SIG_IGN);
  std::string scenario_path, controller, out_dir;
  bool overwrite = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return 0;
    } else if (a == "--controller" || a == "--out") {
      if (i + 1 >= argc) return usage_error(a + " needs a value");
      (a == "--controller" ? controller : out_dir) = argv[++i];
    } else if (a == "--overwrite") {
      overwrite = true;
    } else if (!a.empty() && a[0] == '-') {
      return usage_error("unknown option '" + a + "'");
    } else if (scenario_path.empty()) {
      scenario_path = a;
    } else {
      return usage_error("more than one scenario given ('" + a + "')");
    }
  }
  if (scenario_path.empty()) return usage_error("no scenario given");

  core::Scenario scenario;
  try {
    scenario = io::load_scenario(scenario_path);
  } catch (const std::exception& e) {
    std::cerr << "tandem-sim: " << e.what() << "\n";
    return 2;
  }
  if (!scenario.defaults_used.empty()) std::cerr << "tandem-sim: defaults used for keys the scenario omits: " << io::join_keys(scenario.defaults_used) << "\n";

  std::vector<core::ControllerKind> kinds;
  if (controller.empty()) kinds = {scenario.tool.controller};
  else if (const auto kind = core::parse_controller_kind(controller)) kinds = {*kind};
  else if (controller == "both") {  // every kind
    for (const auto& e : core::kControllerKinds) kinds.push_back(e.kind);
  } else {
    return usage_error("--controller = '" + controller + "': must be " + core::controller_names(", ", ", ") + " or both");
  }
  // One controller: the run's parameters (summary.json) name the one that ran, as the ground station's do.
  if (kinds.size() == 1) scenario.tool.controller = kinds.front();

  std::filesystem::path out;
  io::RunFolderLock claim;  // held to the end: no other run writes into this folder meanwhile
  try {
    // The default is a new folder each time, so that running again never meets the previous run.
    out = out_dir.empty() ? io::make_unique_run_folder("runs", "sim-" + scenario.name + "-") : std::filesystem::path(out_dir);
    claim = io::claim_run_folder(out, overwrite);
  } catch (const std::exception& e) {  // refused, or cannot be created: a bad --out, nothing has run
    std::cerr << "tandem-sim: " << e.what() << "\n";
    return 2;
  }
  std::map<std::string, io::TrackingMetrics> metrics;
  std::map<std::string, std::filesystem::path> run_dirs;
  nlohmann::json extra = {{"runner", "tandem-sim"}, {"mode", "in-process"}};
  // The run's dimension, once: everything below is the same code for both.
  return core::with_dimension(scenario.dimension, [&](auto d) -> int {
    using D = decltype(d);
    Outputs<D> outputs;
    int status = 0;
    try {
      for (const core::ControllerKind kind : kinds) {
        const std::string name = core::to_string(kind);
        const std::filesystem::path dir = kinds.size() > 1 ? out / name : out;
        io::BasicRunRecorder<D> rec(dir, scenario);
        outputs.begin();
        // The run, timed, then its rows closed (checked: a row that did not reach the disk fails the run).
        const auto t0 = std::chrono::steady_clock::now();
        const sim::RunResult r = sim::run_in_process<D>(scenario, kind, [&](const typename D::StepRecord& s) {
          rec.record(s);
          outputs.record(s, scenario.steps());
        });
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        rec.close();
        metrics[name] = rec.metrics();
        run_dirs[name] = dir;
        extra["runs"][name] = {{"steps", r.steps}, {"ok", r.ok}, {"error", r.error}, {"wall_time_s", wall}};
        extra["runs"][name].update(io::recorder_summary(rec, scenario));
        if (!r.ok) {
          std::cerr << "tandem-sim: " << name << " run stopped: " << r.error << "\n";
          status = 1;
        }
      }
      write_summary(out, scenario, metrics, extra);
    } catch (const std::exception& e) {
      std::cerr << "tandem-sim: " << e.what() << "\n";
      if (dynamic_cast<const std::invalid_argument*>(&e)) return 2;  // the logic refused the scenario: as the participants
      // An output could not be written (a full disk, a file-size limit): summary.json says so where it can be written.
      extra["ok"] = false;
      extra["error"] = e.what();
      try {
        write_summary(out, scenario, metrics, extra);
      } catch (const std::exception& again) {
        std::cerr << "tandem-sim: no summary.json: " << again.what() << "\n";
      }
      return 1;
    }
    std::string why;
    try {
      if (!outputs.plot(out / "tracking.png", run_dirs, &why)) std::cerr << "tandem-sim: no figure: " << why << "\n";
    } catch (const std::exception& e) {
      std::cerr << "tandem-sim: " << e.what() << "\n";
      return 1;
    }
    std::printf("scenario %s (%s), %lld steps of %g s\n", scenario.name.c_str(), io::scenario_hash(scenario).c_str(),
                scenario.steps(), scenario.control_period_s);
    for (const auto& [name, m] : metrics) std::fputs(io::metrics_line(name, m).c_str(), stdout);
    std::printf("results in %s\n", std::filesystem::absolute(out).string().c_str());
    return status;
  });
}
