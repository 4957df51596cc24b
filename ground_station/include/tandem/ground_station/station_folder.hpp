#pragma once
/// @file station_folder.hpp
/// The ground station's run folder: claimed before the run starts, opened new (with its run.json) or, when a
/// restarted ground station rejoins a real-time run, continued from the rows its predecessor left on disk
/// (io::RunRecorder::resume cuts a half-written last line and rebuilds the tracking metrics). And the rows the
/// step assembly releases, written. Files only: no DDS, no threads, no clock.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "tandem/core/scenario.hpp"
#include "tandem/ground_station/step_assembly.hpp"
#include "tandem/io/recorder.hpp"
#include "tandem/io/run_folder.hpp"

namespace tandem::ground_station {

/// A folder claimed or opened, or why not.
struct FolderResult {
  std::string error;     ///< "" when it succeeded
  bool refused{false};   ///< the folder is another run's, or in use: a configuration error (exit 2)
};

/// Before the run: locks --out (into *lock, held for the process's life) and refuses it when it holds a run
/// that cannot become this station's own. A real-time folder with a run.json may be one to rejoin:
/// open_station_folder() decides once the run id is known.
FolderResult claim_station_folder(const std::filesystem::path& out_dir, bool realtime, bool overwrite,
                                  io::RunFolderLock* lock);

/// What run.json records of the run.
struct RunInfo {
  std::string run_id, scenario, scenario_hash, mode;
  std::int64_t start_time_ns{0};  ///< when step 0 runs, system clock [ns]
};

/// The run folder of a run of dimension D (core::Planar, core::Spatial), opened.
template <class D>
struct BasicOpenedFolder : FolderResult {
  std::unique_ptr<io::BasicRunRecorder<D>> recorder;  ///< null on error
  std::int64_t rows_on_disk{0};  ///< rejoined: steps already in tool.csv (its largest step + 1); the next to record
};
using OpenedFolder = BasicOpenedFolder<core::Planar>;

/// Opens dir for a run of dimension D (the scenario's), locking it into *lock unless it is held already. Rejoining
/// and dir holds a run.json: it must name info.run_id (else refused) and the folder is continued
/// (io::BasicRunRecorder<D>::resume); otherwise a new recorder (a folder that holds a run refused unless
/// overwrite) and run.json are written.
template <class D = core::Planar>
BasicOpenedFolder<D> open_station_folder(const std::filesystem::path& dir, const core::Scenario& scenario,
                                         const RunInfo& info, bool rejoining, bool overwrite, io::RunFolderLock* lock);
extern template BasicOpenedFolder<core::Planar> open_station_folder<core::Planar>(
    const std::filesystem::path&, const core::Scenario&, const RunInfo&, bool, bool, io::RunFolderLock*);
extern template BasicOpenedFolder<core::Spatial> open_station_folder<core::Spatial>(
    const std::filesystem::path&, const core::Scenario&, const RunInfo&, bool, bool, io::RunFolderLock*);

/// Writes the released records, in order (whole ones exactly as the in-process run writes them). Returns what
/// stops the run, "" if nothing: a failed write (the rows before it stay), or the first cable status other than
/// ok ("cable: taut at step 812"), as in the in-process run.
std::string write_rows(io::RunRecorder& recorder, const std::vector<io::PartialRecord>& rows);

/// The same for a dimension: 3 run's complete steps: each written as record_of() its samples, exactly the record
/// tandem-sim writes (the nodes move out of rows). `written` (if set) is given each record once it is written:
/// the live view's feed.
std::string write_rows(io::SpaceRunRecorder& recorder, std::vector<PartialRecord3>&& rows, bool dynamic_base,
                       const std::function<void(const core::StepRecord3&)>& written = {});

}  // namespace tandem::ground_station
