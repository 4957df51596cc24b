#pragma once
/// @file commands.hpp
/// The ground station's operator commands (terminal, command port, commands file), parsed into core
/// commands. Pure: no DDS, no I/O.
///
///   waypoint X Y DURATION [X Y DURATION ...]   append waypoints (world frame [m], durations [s])
///   waypoint X Y Z DURATION [YAW]              a dimension: 3 run: one waypoint, the yaw reference YAW [rad]
///                                              reached at it (none: the plan's yaw is kept)
///   hold                                       drop the pending segments, hold
///   disturb AXIS sin AMP FREQ_RADPS PHASE [START]   AXIS x|y (a dimension: 3 run: x|y|z); A sin(w (t - t0) + phi)
///                                              from t0 = START
///   disturb AXIS step AMP [START]              A from START on
///   disturb AXIS off [START]                   that axis undisturbed
///   status | stop | help
/// START is simulation time [s]; without it, the command starts at the latest recorded time.
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <variant>

#include "tandem/core/limits.hpp"
#include "tandem/core/plan3.hpp"
#include "tandem/core/samples.hpp"

namespace tandem::ground_station {

struct StopCommand {};
struct HelpCommand {};
struct StatusCommand {};
struct DisturbanceRequest {
  core::DisturbanceCommand cmd;
  bool start_given{false};  ///< false: start_s is filled in with the latest recorded time when sent
};
using Command = std::variant<core::TrajectoryCommand, core::TrajectoryCommand3, DisturbanceRequest, StopCommand,
                             HelpCommand, StatusCommand>;

struct ParseResult {
  std::optional<Command> command;  ///< empty for a blank/comment line or an error
  std::string error;               ///< non-empty: what is wrong, naming the word
};

/// Longest operator line [bytes], newline excluded (terminal, command port, commands file).
inline constexpr std::size_t kMaxLineBytes = 4096;
/// Longest part of an input quoted back in an error message [bytes]; longer ones end in "…".
inline constexpr std::size_t kMaxQuoteBytes = 40;

/// 'text' cut to kMaxQuoteBytes (at a UTF-8 boundary) with "…" when cut; control bytes shown as \xHH.
std::string bounded_quote(const std::string& text, std::size_t max_bytes = kMaxQuoteBytes);

/// "" when every byte of `line` is printable or a tab and it is at most kMaxLineBytes long; else the
/// reason, naming the byte and its column: "control byte 0x00 at column 11".
std::string check_line_bytes(const std::string& line);

/// Parses one line and checks its values against `lim` (the scenario's: the same rules as for the scenario
/// file and for commands received over DDS, tandem/core/limits.hpp). `dimension` is the run's (2 or 3): in 3-D a
/// waypoint or hold is a core::TrajectoryCommand3, and disturb takes the axis z too (refused in a planar run,
/// naming the axis and the dimension). Never throws.
ParseResult parse_command(const std::string& line, const core::CommandLimits& lim = {}, int dimension = 2);

/// Splits a byte stream into lines with bounded memory: a line longer than max_line_bytes is refused as soon
/// as it passes the limit (on_error with a bounded quote of its start) and discarded up to its newline
/// without being buffered. "\r\n" ends a line as "\n" does.
class LineReader {
 public:
  using OnLine = std::function<void(const std::string& line)>;
  using OnError = std::function<void(const std::string& message)>;
  LineReader(OnLine on_line, OnError on_error, std::size_t max_line_bytes = kMaxLineBytes);
  void feed(const char* data, std::size_t n);
  /// End of input: a last line without a newline is delivered.
  void finish();
  /// Bytes held for the line in progress (never more than max_line_bytes).
  std::size_t buffered() const { return buf_.size(); }

 private:
  OnLine on_line_;
  OnError on_error_;
  std::size_t max_;
  std::string buf_;
  bool discarding_{false};
};

/// One-line description of a parsed command, e.g. "waypoint (7, 2) in 5 s".
std::string describe(const Command& c);

extern const char* const kCommandHelp;

}  // namespace tandem::ground_station
