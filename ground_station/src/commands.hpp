#pragma once
/// @file commands.hpp
/// The ground station's operator commands (terminal, command port, commands file), parsed into core
/// commands. Pure: no DDS, no I/O.
///
///   waypoint X Y DURATION [X Y DURATION ...]   append waypoints (world frame [m], durations [s])
///   hold                                       drop the pending segments, hold
///   disturb AXIS sin AMP FREQ_RADPS PHASE [START]   AXIS x|y; A sin(w (t - t0) + phi) from t0 = START
///   disturb AXIS step AMP [START]              A from START on
///   disturb AXIS off [START]                   that axis undisturbed
///   status | stop | help
/// START is simulation time [s]; without it, the command starts at the latest recorded time.
#include <optional>
#include <string>
#include <variant>

#include "tandem/core/samples.hpp"

namespace tandem::ground_station {

struct StopCommand {};
struct HelpCommand {};
struct StatusCommand {};
struct DisturbanceRequest {
  core::DisturbanceCommand cmd;
  bool start_given{false};  ///< false: start_s is filled in with the latest recorded time when sent
};
using Command = std::variant<core::TrajectoryCommand, DisturbanceRequest, StopCommand, HelpCommand, StatusCommand>;

struct ParseResult {
  std::optional<Command> command;  ///< empty for a blank/comment line or an error
  std::string error;               ///< non-empty: what is wrong, naming the word
};

/// Parses one line. Never throws.
ParseResult parse_command(const std::string& line);

/// One-line description of a parsed command, e.g. "waypoint (7, 2) in 5 s".
std::string describe(const Command& c);

extern const char* const kCommandHelp;

}  // namespace tandem::ground_station
