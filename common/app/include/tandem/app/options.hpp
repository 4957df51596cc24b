#pragma once
/// @file options.hpp
/// The command line of the four participants: the options they share, each role's own, and the stepping
/// participants' --help text.
#include <optional>
#include <string>

#include "tandem/dds/node.hpp"

namespace tandem::app {

/// Command line shared by the four executables (each accepts the subset its usage lists). The transport's part
/// (dds::NodeConfig) is what the participant and its session get; scenario_hash is filled once the scenario is
/// loaded (load_scenario).
struct NodeOptions : dds::NodeConfig {
  std::string scenario_path;
  std::string controller;   ///< tool: "sf" / "ehgo" / "" (scenario's)
  std::string log_dir;      ///< "" = console only
  // ground station only
  std::string out_dir;
  int command_port{0};
  std::string commands_file;
  bool read_stdin{true};
};

/// Parses argv. Returns std::nullopt after printing help (exit 0) or an error naming the problem
/// (*exit_code = 2). Which options beyond the common ones are accepted depends on `role`.
std::optional<NodeOptions> parse_node_options(int argc, char** argv, dds::Role role, const std::string& usage,
                                              int* exit_code);

/// What differs between the three stepping participants' --help texts.
struct SteppingUsage {
  std::string about{};        ///< what the executable does (lines ending in '\n')
  std::string own_options{};  ///< its own option lines ("  --name ARG  help\n"), listed after --mode
  std::string resent{"the latest state"};  ///< what --resend-interval-s re-publishes
  /// The help of --stale-after-s after "real time: " (continuation lines indented to the help column).
  std::string stale_after{"an input older than S s has stopped (logged; the latest is used) (0.05)\n"};
};

/// The --help text of tandem-base-uav, tandem-tool-uav or tandem-cable-sim: the options all three accept, with
/// what `u` says of this one.
std::string stepping_usage(dds::Role role, const SteppingUsage& u);

}  // namespace tandem::app
