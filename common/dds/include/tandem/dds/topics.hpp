#pragma once
/// @file topics.hpp
/// The manifest of the topics: the ONE list of every DDS topic of Tandem, with its IDL type, who writes and who
/// reads it, its QoS kind, the live channel that shows it and that channel's JSON schema, and the CSV file its
/// samples are recorded in. The topic constants of participant.hpp (kCableStateTopic, ...) are read from it, and
/// tests/dds/test_topic_manifest.cpp checks deploy/security/policy.conf (every grant, per role, both ways) and the
/// live channels (common/io/src/live_channels*.cpp) against it. docs/ARCHITECTURE.md, "Adding a topic", says what
/// a new row needs.
///
/// No Fast DDS here: a constexpr table that a test (or a script) can read without a participant.
#include <cstddef>
#include <string_view>

namespace tandem::dds {

/// The four participant roles, as security_role() and policy.conf spell them, as bits of a role set.
enum RoleBit : unsigned {
  kRoleBaseUav = 1u << 0,        ///< "base_uav", tandem-base-uav
  kRoleToolUav = 1u << 1,        ///< "tool_uav", tandem-tool-uav
  kRoleCableSim = 1u << 2,       ///< "cable_sim", tandem-cable-sim
  kRoleGroundStation = 1u << 3,  ///< "ground_station", tandem-ground-station
};
inline constexpr unsigned kAllRoles = kRoleBaseUav | kRoleToolUav | kRoleCableSim | kRoleGroundStation;
inline constexpr std::size_t kRoleCount = 4;
/// The roles in bit order: kRoleNames[i] is the role of bit 1 << i.
inline constexpr const char* kRoleNames[kRoleCount] = {"base_uav", "tool_uav", "cable_sim", "ground_station"};

/// Which QoS family a topic's writers and readers use (qos.hpp): the lockstep step streams (reliable, keep all),
/// the operator's commands and their acknowledgements, the run-control session, the tool's plan (reliable,
/// transient local: plan_writer_qos).
enum class TopicQos { kStep, kCommand, kRunControl, kPlan };

/// One row of the manifest.
struct TopicSpec {
  const char* name;          ///< the DDS topic name (what DDS-Security grants act on)
  const char* idl_type;      ///< the IDL struct of idl/tandem.idl it carries (module tandem::msg)
  unsigned writers;          ///< RoleBit set: who may publish it (policy.conf's PUBLISHERS)
  unsigned readers;          ///< RoleBit set: who may subscribe to it (policy.conf's SUBSCRIBERS)
  TopicQos qos;
  const char* live_channel;  ///< the live channel (Foxglove / run.mcap topic) whose message it feeds, "" none
  const char* schema;        ///< that channel's JSON schema (common/io/schemas/<ns>/<Name>.json), "" none
  const char* csv;           ///< the CSV file its samples are recorded in, without ".csv" ("" not recorded)
};

/// Row ids, in table order (kTopics[id].name is topic id's name).
enum class TopicId : std::size_t {
  kVehicleStateBase,
  kVehicleStateTool,
  kCableState,
  kToolTelemetry,
  kVehicleState3Base,
  kVehicleState3Tool,
  kCableState3,
  kToolTelemetry3,
  kBaseTelemetry3,
  kTrajectoryCommand,
  kTrajectoryCommand3,
  kDisturbanceCommand,
  kCommandAck,
  kToolPlan,
  kToolPlan3,
  kRunControlGroundStation,
  kRunControlBaseUav,
  kRunControlToolUav,
  kRunControlCableSim,
  kCount
};

/// Base of the per-role run-control topics: "tandem/run_control/<role>" (role as in kRoleNames).
inline constexpr const char* kRunControlTopicBase = "tandem/run_control";

// clang-format off
inline constexpr TopicSpec kTopics[] = {
  // ---- per-step streams (planar). A type more than one role writes has one topic per writer: <topic>/<role> ----
  {"tandem/vehicle_state/base_uav",  "VehicleState",      kRoleBaseUav, kRoleToolUav | kRoleCableSim | kRoleGroundStation,
   TopicQos::kStep, "/base/state", "tandem.BaseState", "base"},
  {"tandem/vehicle_state/tool_uav",  "VehicleState",      kRoleToolUav, kRoleBaseUav | kRoleCableSim | kRoleGroundStation,
   TopicQos::kStep, "/tool/state", "tandem.ToolState", "tool"},
  {"tandem/cable_state",             "CableState",        kRoleCableSim, kRoleBaseUav | kRoleToolUav | kRoleGroundStation,
   TopicQos::kStep, "/cable", "tandem.CableState", "cable"},
  {"tandem/tool_telemetry",          "ToolTelemetry",     kRoleToolUav, kRoleGroundStation,
   TopicQos::kStep, "/tool/telemetry", "tandem.ToolTelemetry", "tool"},
  // ---- per-step streams of a dimension: 3 run ----
  {"tandem/vehicle_state3/base_uav", "VehicleState3",     kRoleBaseUav, kRoleToolUav | kRoleCableSim | kRoleGroundStation,
   TopicQos::kStep, "/base/state", "tandem.BaseState3", "base"},
  {"tandem/vehicle_state3/tool_uav", "VehicleState3",     kRoleToolUav, kRoleBaseUav | kRoleCableSim | kRoleGroundStation,
   TopicQos::kStep, "/tool/state", "tandem.ToolState3", "tool"},
  {"tandem/cable_state3",            "CableState3",       kRoleCableSim, kRoleBaseUav | kRoleToolUav | kRoleGroundStation,
   TopicQos::kStep, "/cable", "tandem.CableState3", "cable"},
  {"tandem/tool_telemetry3",         "ToolTelemetry3",    kRoleToolUav, kRoleGroundStation,
   TopicQos::kStep, "/tool/telemetry", "tandem.ToolTelemetry3", "tool"},
  {"tandem/base_telemetry3",         "BaseTelemetry3",    kRoleBaseUav, kRoleGroundStation,
   TopicQos::kStep, "", "", "base"},
  // ---- commands: the ground station only; the vehicles acknowledge on one shared topic ----
  {"tandem/trajectory_command",      "TrajectoryCommand", kRoleGroundStation, kRoleBaseUav | kRoleToolUav,
   TopicQos::kCommand, "", "", ""},
  {"tandem/trajectory_command3",     "TrajectoryCommand3", kRoleGroundStation, kRoleToolUav,
   TopicQos::kCommand, "", "", ""},
  {"tandem/disturbance_command",     "DisturbanceCommand", kRoleGroundStation, kRoleBaseUav | kRoleToolUav,
   TopicQos::kCommand, "", "", ""},
  {"tandem/command_ack",             "CommandAck",        kRoleBaseUav | kRoleToolUav, kRoleGroundStation,
   TopicQos::kCommand, "", "", ""},
  // ---- the plan the tool flies (the scenario's, then each accepted trajectory command's), one per dimension ----
  {"tandem/tool_plan",               "ToolPlan",          kRoleToolUav, kRoleGroundStation,
   TopicQos::kPlan, "", "", ""},
  {"tandem/tool_plan3",              "ToolPlan3",         kRoleToolUav, kRoleGroundStation,
   TopicQos::kPlan, "", "", ""},
  // ---- run control: START/STOP by the ground station; every role reports its own state ----
  {"tandem/run_control/ground_station", "RunControl",     kRoleGroundStation, kRoleBaseUav | kRoleToolUav | kRoleCableSim,
   TopicQos::kRunControl, "", "", ""},
  {"tandem/run_control/base_uav",    "RunControl",        kRoleBaseUav, kAllRoles, TopicQos::kRunControl, "", "", ""},
  {"tandem/run_control/tool_uav",    "RunControl",        kRoleToolUav, kAllRoles, TopicQos::kRunControl, "", "", ""},
  {"tandem/run_control/cable_sim",   "RunControl",        kRoleCableSim, kAllRoles, TopicQos::kRunControl, "", "", ""},
};
// clang-format on
static_assert(sizeof(kTopics) / sizeof(kTopics[0]) == static_cast<std::size_t>(TopicId::kCount),
              "kTopics has one row per TopicId");

/// The row of topic `id`.
constexpr const TopicSpec& topic_spec(TopicId id) { return kTopics[static_cast<std::size_t>(id)]; }
/// The name of topic `id`.
constexpr const char* topic_name(TopicId id) { return topic_spec(id).name; }

/// The row named `name`, or nullptr.
constexpr const TopicSpec* find_topic(std::string_view name) {
  for (const TopicSpec& t : kTopics)
    if (name == t.name) return &t;
  return nullptr;
}

namespace detail {
constexpr bool names_distinct() {
  for (std::size_t i = 0; i < static_cast<std::size_t>(TopicId::kCount); ++i)
    for (std::size_t j = i + 1; j < static_cast<std::size_t>(TopicId::kCount); ++j)
      if (std::string_view(kTopics[i].name) == kTopics[j].name) return false;
  return true;
}
constexpr bool every_topic_has_a_writer_and_a_reader() {
  for (const TopicSpec& t : kTopics)
    if (t.writers == 0 || t.readers == 0 || (t.writers | t.readers) & ~kAllRoles) return false;
  return true;
}
}  // namespace detail
static_assert(detail::names_distinct(), "two rows of kTopics have one name");
static_assert(detail::every_topic_has_a_writer_and_a_reader(), "a row of kTopics has no writer or no reader");

}  // namespace tandem::dds
