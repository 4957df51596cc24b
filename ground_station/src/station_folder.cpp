#include "tandem/ground_station/station_folder.hpp"

#include <fstream>

#include <nlohmann/json.hpp>

#include "tandem/core/dimension.hpp"
#include "tandem/io/out_file.hpp"

namespace tandem::ground_station {

namespace fs = std::filesystem;

namespace {
std::string holds_a_run(const fs::path& dir, const std::string& found) {
  return "run folder '" + dir.string() + "' already holds a run (" + found + "); use --overwrite or another --out";
}

/// The recorder of `out`: resumed from the rows in dir when `resume` (*last_step: the last step on disk), or a
/// new run folder.
template <class D>
void open_recorder(BasicOpenedFolder<D>& out, const fs::path& dir, const core::Scenario& scenario, bool resume,
                   std::int64_t* last_step) {
  using Recorder = io::BasicRunRecorder<D>;
  out.recorder = resume ? Recorder::resume(dir, scenario, last_step) : std::make_unique<Recorder>(dir, scenario);
}
}  // namespace

FolderResult claim_station_folder(const fs::path& out_dir, bool realtime, bool overwrite, io::RunFolderLock* lock) {
  try {
    *lock = io::lock_run_folder(out_dir);
  } catch (const io::RunFolderRefused& e) {
    return {e.what(), true};
  } catch (const std::exception& e) {
    return {e.what(), false};
  }
  const std::string found = io::run_output_in(out_dir);
  const bool may_rejoin = realtime && fs::exists(out_dir / "run.json");
  if (!found.empty() && !overwrite && !may_rejoin) return {holds_a_run(out_dir, found), true};
  return {};
}

template <class D>
BasicOpenedFolder<D> open_station_folder(const fs::path& dir, const core::Scenario& scenario, const RunInfo& info,
                                         bool rejoining, bool overwrite, io::RunFolderLock* lock) {
  BasicOpenedFolder<D> out;
  const fs::path run_json = dir / "run.json";
  try {
    if (!lock->held()) *lock = io::lock_run_folder(dir);
    if (rejoining && fs::exists(run_json)) {
      nlohmann::json j;
      std::ifstream(run_json) >> j;
      const std::string folder_run = j.value("run_id", std::string());
      if (folder_run != info.run_id) {
        out.error = dir.string() + " holds run " + folder_run + ", not run " + info.run_id + ": pass another --out";
        out.refused = true;
        return out;
      }
      std::int64_t last = -1;
      open_recorder(out, dir, scenario, true, &last);
      out.rows_on_disk = last + 1;
      return out;
    }
    if (const std::string found = io::run_output_in(dir); !found.empty() && !overwrite) {
      out.error = holds_a_run(dir, found);
      out.refused = true;
      return out;
    }
    open_recorder(out, dir, scenario, false, nullptr);
    const nlohmann::json j = {{"run_id", info.run_id}, {"scenario", info.scenario}, {"scenario_hash", info.scenario_hash},
                              {"mode", info.mode}, {"start_time_ns", info.start_time_ns}};
    io::write_file_atomically(run_json, j.dump(2) + "\n");
  } catch (const io::RunFolderRefused& e) {
    out.recorder.reset();
    out.error = e.what();
    out.refused = true;
  } catch (const std::exception& e) {
    out.recorder.reset();
    out.error = std::string("run folder ") + dir.string() + ": " + e.what();
  }
  return out;
}

template BasicOpenedFolder<core::Planar> open_station_folder<core::Planar>(const fs::path&, const core::Scenario&,
                                                                           const RunInfo&, bool, bool,
                                                                           io::RunFolderLock*);
template BasicOpenedFolder<core::Spatial> open_station_folder<core::Spatial>(const fs::path&, const core::Scenario&,
                                                                             const RunInfo&, bool, bool,
                                                                             io::RunFolderLock*);

std::string write_rows(io::RunRecorder& recorder, const std::vector<io::PartialRecord>& rows) {
  std::string error;
  try {
    for (const auto& r : rows) {
      if (r.tool && r.base && r.cable && r.telemetry) recorder.record(core::StepRecord{*r.tool, *r.base, *r.cable, *r.telemetry});
      else recorder.record(r);
      if (r.cable && r.cable->status != core::CableStatus::kOk && error.empty())  // as the in-process run: stop there
        error = std::string("cable: ") + core::to_string(r.cable->status) + " at step " + std::to_string(r.cable->step);
    }
  } catch (const std::runtime_error& e) {
    error = e.what();  // a failed write (a full disk): the run stops, the rows written so far stay
  }
  return error;
}

std::string write_rows(io::SpaceRunRecorder& recorder, std::vector<PartialRecord3>&& rows, bool dynamic_base,
                       const std::function<void(const core::StepRecord3&)>& written) {
  std::string error;
  try {
    for (PartialRecord3& r : rows) {
      if (!(r.tool && r.base && r.cable && r.telemetry && r.base_telemetry)) {
        // Real time: what arrived of the step, the missing parts' columns empty.
        recorder.record(r);
        if (r.cable && r.cable->status != core::CableStatus::kOk)
          return std::string("cable: ") + core::to_string(r.cable->status) + " at step " + std::to_string(r.step());
        continue;
      }
      const core::StepRecord3 rec = record_of(std::move(r), dynamic_base);
      recorder.record(rec);
      if (written) written(rec);
      if (rec.cable.status != core::CableStatus::kOk)  // as run_in_process3d: this step is the last one recorded
        return std::string("cable: ") + core::to_string(rec.cable.status) + " at step " + std::to_string(rec.step);
    }
  } catch (const std::runtime_error& e) {
    error = e.what();  // a failed write (a full disk): the run stops, the rows written so far stay
  }
  return error;
}

}  // namespace tandem::ground_station
