#pragma once
/// @file recorder.hpp
/// Writes a run folder: tool.csv, base.csv, cable.csv (one row per control step, layout in csv_rows.hpp),
/// run.mcap (every live channel at the step rate and the events, live_recording.hpp), and computes the
/// tracking metrics (metrics.hpp). One recorder, written once over the run's dimension D (core::Planar,
/// core::Spatial; what differs, the rows of D's samples, is in the recorder's row table, recorder_rows.hpp). The
/// same recorder serves tandem-sim, tandem-sweep and tandem-ground-station, so that their files are
/// byte-identical for identical samples. summary.json and the figure of a run folder are in summary.hpp and
/// plot.hpp, included here for the recorder's users.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "tandem/core/dimension.hpp"
#include "tandem/core/scenario.hpp"
#include "tandem/io/metrics.hpp"
#include "tandem/io/out_file.hpp"
#include "tandem/io/partial_record.hpp"
#include "tandem/io/plot.hpp"
#include "tandem/io/summary.hpp"

namespace tandem::io {

namespace live {
class McapRecording;
struct Event;
}  // namespace live

/// Steps whose row a recorder could not write, per file (record() calls with that row's parts missing).
struct RowGaps {
  std::int64_t tool{0}, base{0}, cable{0};
};

/// Steps of a 3-D run at which a bound acted (summary.json's "saturation"; a planar run's stay zero).
struct SaturationCounts {
  std::int64_t thrust_steps{0}, torque_steps{0}, tilt_clamped_steps{0};
};

/// The run folder of a run of dimension D. Planar: csv_rows.hpp's planar rows, run.mcap on live::channels(), the
/// scene drawing live::planned_path(). dimension: 3: the 3-D rows (a dynamic base's base.csv adds its hover law's
/// columns), run.mcap on live::space_channels(), the scene drawing live::planned_path3(), and the steps at which
/// a bound acted (saturation(), base_saturation()).
template <class D>
class BasicRunRecorder {
 public:
  using StepRecord = typename D::StepRecord;
  using Partial = BasicPartialRecord<D>;
  using Path = std::vector<typename D::Vec>;

  /// Creates dir (and parents), the three CSV files with their headers and run.mcap (existing files are
  /// truncated; the run.<N>.mcap segments of an earlier resumed run are removed). Throws std::runtime_error.
  /// Claiming the folder (io::claim_run_folder) is the caller's business.
  BasicRunRecorder(const std::filesystem::path& dir, const core::Scenario& scenario);

  /// Continues the run folder dir written by a recorder for the same scenario: checks the three headers,
  /// cuts off a partial last line (a process killed mid-write), rebuilds the tracking metrics (and, 3-D, the
  /// saturation counts) from the rows and opens the files for appending. *last_step (if not null) receives the
  /// largest step in tool.csv, -1 if it has no rows. Throws std::runtime_error naming the folder or file when it
  /// is missing, its header differs, or a row cannot be parsed (with the line number); the files are unchanged
  /// then. gaps() of the result counts only this recorder's own record() calls. The MCAP recording goes on in a
  /// new segment, run.<N>.mcap (live::mcap_segment_path()): the earlier segments are left as they are.
  static std::unique_ptr<BasicRunRecorder> resume(const std::filesystem::path& dir, const core::Scenario& scenario,
                                                  std::int64_t* last_step);
  ~BasicRunRecorder();
  BasicRunRecorder(const BasicRunRecorder&) = delete;
  BasicRunRecorder& operator=(const BasicRunRecorder&) = delete;

  /// Appends one row to each file and the step's messages to run.mcap. Rows reach the disk at least every 1000
  /// steps. A failed write throws std::runtime_error naming the file and the OS error ("cannot write
  /// 'runs/x/tool.csv': No space left on device"); the files then hold complete lines only.
  void record(const StepRecord& r);
  /// Real time: a step as far as it arrived; with every part of D's step streams present (planar: tool, base,
  /// cable, telemetry; 3-D also base_telemetry) exactly record(StepRecord). Otherwise each file's row as far as
  /// the parts allow, each row not written counting in gaps():
  /// - tool.csv iff tool and telemetry (cable_f*_on_tool_n empty without cable; 3-D: base_*_m empty without base);
  /// - base.csv iff base (3-D, base.mode: dynamic: and its telemetry); cable_f*_on_base_n empty without cable;
  /// - cable.csv iff cable.
  /// The metrics take the step iff tool and telemetry are present. run.mcap: a planar step's messages of the
  /// parts present (live::encode_step(PartialRecord)); a 3-D run's takes complete steps only.
  void record(const Partial& r);
  /// An event of the run (alarm, command, acknowledgement) on run.mcap's "/events". Throws like record(), or
  /// std::invalid_argument for an event kind live::encode_event() does not know.
  void record_event(const live::Event& e);
  /// The scene in run.mcap draws this desired path from the next step on (the scenario's planned path until then).
  void set_desired_path(Path path);
  /// Writes the buffered rows and messages; throws like record().
  void flush();
  /// flush() and close the files, checked (run.mcap gets its index and summary), even when one fails; throws the
  /// first error. The destructor closes too, unchecked.
  void close();
  TrackingMetrics metrics() const { return metrics_.result(); }
  RowGaps gaps() const { return gaps_; }
  /// The tool's steps at which a bound acted (3-D; zero for a planar run).
  SaturationCounts saturation() const { return saturation_; }
  /// The dynamic base's (3-D, base.mode: dynamic; zero otherwise).
  SaturationCounts base_saturation() const { return base_saturation_; }
  const std::filesystem::path& dir() const { return dir_; }
  /// The MCAP file of this recorder: dir/run.mcap, or the segment dir/run.<N>.mcap of a resumed folder.
  const std::filesystem::path& mcap_path() const;

 private:
  struct Resumed {};
  BasicRunRecorder(Resumed, const std::filesystem::path& dir, const core::Scenario& scenario);
  void count_row();

  std::filesystem::path dir_;
  int segments_;
  bool dynamic_base_;
  OutFile tool_, base_, cable_;
  std::string buf_;
  std::unique_ptr<live::McapRecording> mcap_;
  MetricsAccumulator metrics_;
  SaturationCounts saturation_, base_saturation_;
  RowGaps gaps_;
  std::int64_t since_flush_{0};
};

extern template class BasicRunRecorder<core::Planar>;
extern template class BasicRunRecorder<core::Spatial>;

/// What a run's summary.json adds of its recorder, the same in tandem-sim, tandem-sweep's kept runs and the ground
/// station: a 3-D run's "saturation" (the steps the tool's thrust, torque and tilt were at their bounds) and, for a
/// dynamic base, "base_saturation"; nothing for a planar run.
template <class D>
nlohmann::json recorder_summary(const BasicRunRecorder<D>& rec, const core::Scenario& scenario);

/// The recorder of a planar run.
using RunRecorder = BasicRunRecorder<core::Planar>;
/// The recorder of a dimension: 3 run.
using SpaceRunRecorder = BasicRunRecorder<core::Spatial>;

}  // namespace tandem::io
