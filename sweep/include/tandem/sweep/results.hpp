#pragma once
/// @file results.hpp
/// results.csv: one row per run, in run order, every number in shortest round-trip form, so that the same sweep
/// gives the same bytes however it ran (threads, shards merged, interrupted and resumed). Columns:
///   run, <each swept key path>, status, event_step, steps, rms_error_m, max_error_m, <window RMS>,
///   final_error_m, peak_tension_n, peak_thrust_n, peak_tilt_rad, reason
/// The same columns in both dimensions: the errors are of ||q1^d - q1|| (in 3-D, in space), peak_tilt_rad is
/// max |beta| in the plane and in 3-D the largest angle of the tool's thrust axis from the vertical.
/// status: ok; saturated (ran to the end, but an estimate or the commanded tilt reached its limit: event_step is
/// the first such step, the metrics are the run's); diverged (the tracking error left limits.max_error_m, a state
/// went non-finite or the cable failed: event_step is that step, no metrics); refused (the scenario checks
/// refused this combination of values: nothing ran); error (the run threw). reason says why in words.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tandem/io/metrics.hpp"

namespace tandem::sweep {

enum class RunStatus { kOk, kSaturated, kDiverged, kRefused, kError };
const char* to_string(RunStatus s);  ///< "ok", "saturated", "diverged", "refused", "error"
std::optional<RunStatus> parse_status(std::string_view s);
/// diverged, refused and error: the run has no metrics (a failed run is never a large number).
inline bool is_failure(RunStatus s) { return s == RunStatus::kDiverged || s == RunStatus::kRefused || s == RunStatus::kError; }

struct RunOutcome {
  RunStatus status{RunStatus::kOk};
  std::optional<std::int64_t> event_step;
  std::int64_t steps{0};            ///< steps run
  io::TrackingMetrics metrics{};    ///< written for ok and saturated only
  double peak_tension_n{0.0};       ///< max ||cable force on the tool||
  double peak_thrust_n{0.0};        ///< max thrust f
  double peak_tilt_rad{0.0};        ///< max |beta| of the tool (3-D: of its thrust axis from the vertical)
  std::string reason;
};

/// The header line (no '\n').
std::string results_header(const std::vector<std::string>& value_columns, const std::string& window_column);
/// One row, ending in '\n'. value_texts: one per value column.
std::string results_row(std::int64_t run, const std::vector<std::string>& value_texts, const RunOutcome& r);

/// The fields of one CSV line (RFC 4180: a field in double quotes may hold commas and doubled quotes).
/// Throws std::invalid_argument on an unterminated quote.
std::vector<std::string> split_csv(std::string_view line);
/// A field quoted when it needs to be; line breaks become spaces.
std::string csv_field(std::string_view text);

/// The rows of a results.csv, by run id, each line as written (with its '\n').
struct ResultsTable {
  std::string header;
  std::map<std::int64_t, std::string> rows;
};

/// Reads path. The header must equal `header` (else: another sweep's results). A last line without its '\n'
/// (a process killed while writing it) is dropped when allow_partial_tail, an error otherwise; so is a row whose
/// field count differs from the header's, or a run id that is not a number or appears twice.
/// *dropped (if not null) tells what was dropped. Throws std::runtime_error naming the file and the line.
ResultsTable read_results(const std::filesystem::path& path, const std::string& header, bool allow_partial_tail,
                          std::string* dropped = nullptr);

/// The file's content: header, then the rows in run order.
std::string results_text(const ResultsTable& t);

/// Joins tables of one sweep (shards) into one. Throws std::invalid_argument when a run appears in two of them,
/// or, with total >= 0, when runs 0..total-1 are not all present (naming the first missing ones).
ResultsTable merge_results(const std::vector<ResultsTable>& parts, std::int64_t total);

/// Shortest round-trip text of a double.
std::string format_number(double v);

}  // namespace tandem::sweep
