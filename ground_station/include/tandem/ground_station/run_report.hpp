#pragma once
/// @file run_report.hpp
/// The ground station's account of a run: the distributed extras of summary.json (io::write_summary adds the
/// scenario, its parameters and the tracking metrics) and the summary printed on the console, both built from
/// the station's counters, its alarms, the participants' RUN_DONE reports and the CommandLog. Pure: no DDS, no
/// threads, no clock, no output.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "command_log.hpp"
#include "tandem/ground_station/stream_alarms.hpp"
#include "tandem/io/recorder.hpp"

namespace tandem::ground_station {

/// A participant's counters from its latest run-control sample (final with RUN_DONE / RUN_ABORT).
struct PeerCounters {
  bool ok{false};
  std::string message;
  std::int64_t steps{0};
  std::uint64_t dropped_samples{0}, duplicate_samples{0}, resends{0}, deadline_misses{0}, ticks{0};
  double max_overrun_s{0.0}, max_sample_age_s{0.0}, mean_sample_age_s{0.0}, wall_time_s{0.0};
  std::uint64_t stale_samples{0};  ///< lockstep: late resends of steps already used (ignored, no drop)
};

/// What the ground station knows of one peer at the end of the run.
struct PeerReport {
  std::string name;                     ///< "tandem-base-uav"
  bool reported{false};                 ///< its last sample is RUN_DONE or RUN_ABORT
  std::optional<PeerCounters> counters;  ///< absent: never heard from
  std::optional<std::string> lost;      ///< how it was lost, if it was
};

/// Samples the ground station dropped, by reason (dropped: every reason but duplicates).
struct StationDrops {
  std::uint64_t dropped{0}, duplicate{0}, non_finite{0}, out_of_range{0}, bad_time{0}, bad_id{0};
};

struct ReportInputs {
  std::string mode;        ///< "lockstep" or "realtime"
  std::string run_id;
  int domain{0};
  std::string controller;  ///< the tool's, as it announced it
  bool ok{false};
  std::string error;       ///< why the run failed ("" when ok)
  bool operator_stop{false};
  std::int64_t steps{0};           ///< the scenario's
  std::int64_t steps_recorded{0};  ///< steps released (recorded or skipped as missing: summary.json's steps_released)
  double wall_time_s{0.0};
  double control_period_s{0.0};
  StationDrops drops;
  std::vector<PeerReport> peers;
  std::int64_t steps_missing{0};
  io::RowGaps row_gaps;
  std::int64_t estimated_steps{0};  ///< tool_on_catenary_estimate_steps
  /// Rejoined: the step joined at and the rows found on disk.
  std::optional<std::int64_t> rejoined_at_step;
  std::int64_t rows_on_disk_before{0};
};

/// summary.json's extras: runner, mode, run_id, domain, controller, ok, error, completed, stopped_by_operator,
/// steps_recorded (released minus missing), steps_released, wall_time_s, steps_per_s, real_time_factor, ground_station (drops), participants (by name),
/// commands, alarms, steps_missing, row_gaps, tool_on_catenary_estimate_steps, rejoined (null unless rejoined).
nlohmann::json report_extras(const ReportInputs& in, const StreamAlarms& alarms, const CommandLog& commands);

/// What the console summary needs beside the extras.
struct ConsoleInputs {
  std::string scenario, scenario_hash;
  std::int64_t steps{0};       ///< the scenario's
  std::string controller;      ///< metrics label ("unknown" if the tool never said)
  io::TrackingMetrics metrics;
  std::string failure;         ///< "" when the run and its outputs succeeded
  std::string results_dir;     ///< absolute
};

/// The lines printed at the end of a run, from report_extras()' result `extras`: the throughput, the tracking
/// metrics, each participant's counters, the station's drops, then "run complete; results in DIR" (or "stopped
/// by the operator; ...", or "RUN FAILED: why (partial results in DIR)"). Every line ends in '\n'.
std::string console_summary(const ConsoleInputs& in, const nlohmann::json& extras);

}  // namespace tandem::ground_station
