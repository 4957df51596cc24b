#pragma once
/// @file recorder.hpp
/// Writes a run folder: tool.csv, base.csv, cable.csv (one row per control step, layout in csv_rows.hpp),
/// run.mcap (every live channel at the step rate and the events, live_recording.hpp), and computes the
/// tracking metrics (metrics.hpp). The same recorder serves tandem-sim and
/// tandem-ground-station, so that their files are byte-identical for identical samples. summary.json and
/// the figure of a run folder are in summary.hpp and plot.hpp, included here for the recorder's users.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tandem/core/samples.hpp"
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

class RunRecorder {
 public:
  /// Creates dir (and parents), the three CSV files with their headers and run.mcap (existing files are
  /// truncated; the run.<N>.mcap segments of an earlier resumed run are removed). Throws std::runtime_error. Claiming the folder (io::claim_run_folder) is the caller's business.
  RunRecorder(const std::filesystem::path& dir, const core::Scenario& scenario);

  /// Continues the run folder dir written by a recorder for the same scenario: checks the three headers,
  /// cuts off a partial last line (a process killed mid-write), rebuilds the tracking metrics from the rows
  /// of tool.csv (the base-position check from base.csv, matched by step) and opens the files for appending.
  /// *last_step (if not null) receives the largest step in tool.csv, -1 if it has no rows. Throws
  /// std::runtime_error naming the folder or file when it is missing, its header differs, or a row of
  /// tool.csv / base.csv cannot be parsed (with the line number); the files are unchanged then.
  /// gaps() of the result counts only this recorder's own record() calls. The MCAP recording goes on in a new
  /// segment, run.<N>.mcap (live::mcap_segment_path()): the earlier segments are left as they are.
  static std::unique_ptr<RunRecorder> resume(const std::filesystem::path& dir, const core::Scenario& scenario,
                                             std::int64_t* last_step);
  ~RunRecorder();
  RunRecorder(const RunRecorder&) = delete;
  RunRecorder& operator=(const RunRecorder&) = delete;

  /// Appends one row to each file. Rows reach the disk at least every flush_every steps.
  /// A failed write throws std::runtime_error naming the file and the OS error ("cannot write
  /// 'runs/x/tool.csv': No space left on device"); the files then hold complete lines only.
  void record(const core::StepRecord& r);
  /// Writes what the parts allow, byte-identical to record(StepRecord) when all are present:
  /// - tool.csv iff tool and telemetry are present; cable_f{x,y}_on_tool_n left empty without cable;
  /// - base.csv iff base is present; cable_f{x,y}_on_base_n left empty without cable;
  /// - cable.csv iff cable is present.
  /// The metrics take the step iff tool and telemetry are present. Each row not written counts in gaps().
  void record(const PartialRecord& r);
  /// An event of the run (alarm, command, acknowledgement) on run.mcap's "/events". Throws like record(), or
  /// std::invalid_argument for an event kind live::encode_event() does not know.
  void record_event(const live::Event& e);
  /// The scene in run.mcap draws this desired path from the next step on (the scenario's planned path until then).
  void set_desired_path(std::vector<core::Vec2> path);
  /// Writes the buffered rows and messages; throws like record().
  void flush();
  /// flush() and close the files, checked (run.mcap gets its index and summary); throws like record(). The
  /// destructor closes too, unchecked.
  void close();
  TrackingMetrics metrics() const { return metrics_.result(); }
  RowGaps gaps() const { return gaps_; }
  const std::filesystem::path& dir() const { return dir_; }
  /// The MCAP file of this recorder: dir/run.mcap, or the segment dir/run.<N>.mcap of a resumed folder.
  const std::filesystem::path& mcap_path() const;

 private:
  struct Resumed {};
  RunRecorder(Resumed, const std::filesystem::path& dir, const core::Scenario& scenario);
  void count_row();

  std::filesystem::path dir_;
  int segments_;
  OutFile tool_, base_, cable_;
  std::string buf_;
  std::unique_ptr<live::McapRecording> mcap_;
  MetricsAccumulator metrics_;
  RowGaps gaps_;
  std::int64_t since_flush_{0};
};

/// Steps of a 3-D run at which a bound acted (summary.json's "saturation").
struct SaturationCounts {
  std::int64_t thrust_steps{0}, torque_steps{0}, tilt_clamped_steps{0};
};

/// The run folder of a dimension: 3 run: tool.csv, base.csv and cable.csv (csv_rows.hpp's 3-D rows) and run.mcap
/// (the live channels' 3-D forms, live::space_channels(); the scene draws live::planned_path3()), written and
/// flushed as RunRecorder writes the planar ones (a row that does not reach the disk fails close(); what was
/// written before an error stays).
class SpaceRunRecorder {
 public:
  /// Creates dir and the files as RunRecorder does (the run.<N>.mcap segments of an earlier run are removed).
  SpaceRunRecorder(const std::filesystem::path& dir, const core::Scenario& scenario);
  /// Continues the 3-D run folder dir as RunRecorder::resume continues a planar one (headers checked, a partial
  /// last line cut off, the metrics and saturation counts rebuilt from the rows, the files opened for appending,
  /// run.mcap continued in a new segment); *last_step: the largest step in tool.csv, -1 without rows. Throws
  /// std::runtime_error naming the folder or file, the files unchanged then.
  static std::unique_ptr<SpaceRunRecorder> resume(const std::filesystem::path& dir, const core::Scenario& scenario,
                                                  std::int64_t* last_step);
  ~SpaceRunRecorder();
  SpaceRunRecorder(const SpaceRunRecorder&) = delete;
  SpaceRunRecorder& operator=(const SpaceRunRecorder&) = delete;
  void record(const core::StepRecord3& r);
  /// Real time: a step as far as it arrived (the parts not in `parts` hold defaults in r; r.step and r.t_s are
  /// those of the parts present). Each file's row as RunRecorder::record(PartialRecord) writes it: tool.csv iff
  /// tool and telemetry (cable_f*_on_tool_n empty without cable, base_*_m without base), base.csv iff base (and,
  /// base.mode: dynamic, its telemetry; cable_f*_on_base_n empty without cable), cable.csv iff cable; each row
  /// not written counts in gaps(). run.mcap takes complete steps only. All parts: record(r).
  struct Parts {
    bool tool{true}, base{true}, cable{true}, telemetry{true}, base_telemetry{true};
  };
  void record(const core::StepRecord3& r, const Parts& parts);
  RowGaps gaps() const { return gaps_; }
  /// Closes every file, checked (run.mcap gets its index and summary); throws the first error.
  void close();
  const std::filesystem::path& mcap_path() const;
  TrackingMetrics metrics() const { return metrics_.result(); }
  SaturationCounts saturation() const { return saturation_; }
  /// The dynamic base's (base.mode: dynamic; zero for the kinematic base).
  SaturationCounts base_saturation() const { return base_saturation_; }

 private:
  struct Resumed {};
  SpaceRunRecorder(Resumed, const std::filesystem::path& dir, const core::Scenario& scenario);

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

}  // namespace tandem::io
