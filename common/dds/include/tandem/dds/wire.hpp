#pragma once
/// @file wire.hpp
/// The wire of a dimension (core::Planar, core::Spatial; tandem/core/dimension.hpp): the IDL types and the topics
/// its step streams travel on. A node, a reader or a recorder written once over D asks Wire<D> which message and
/// which topic; nothing above this header names a planar or a 3-D topic by hand.
#include "tandem/core/dimension.hpp"
#include "tandem/core/samples.hpp"
#include "tandem/dds/participant.hpp"
#include "tandem/dds/topics.hpp"
#include "tandemPubSubTypes.h"

namespace tandem::dds {

template <class D>
struct Wire;

template <>
struct Wire<core::Planar> {
  using VehicleMsg = msg::VehicleStatePubSubType;
  using CableMsg = msg::CableStatePubSubType;
  using ToolTelemetryMsg = msg::ToolTelemetryPubSubType;
  /// The IDL type names, as the log names the streams.
  static constexpr const char* kVehicleType = "VehicleState";
  static constexpr const char* kCableType = "CableState";
  static constexpr const char* kToolTelemetryType = "ToolTelemetry";
  static constexpr const char* kCableTopic = kCableStateTopic;
  static constexpr const char* kToolTelemetry = kToolTelemetryTopic;
  /// The tool's trajectory commands (core::TrajectoryCommand), written by the ground station.
  using TrajectoryCommandMsg = msg::TrajectoryCommandPubSubType;
  static constexpr const char* kTrajectoryCommand = kTrajectoryCommandTopic;
  /// The plan the tool flies (core::ToolPlan), written by the tool, read by the ground station (plan_wire.hpp).
  using ToolPlanMsg = msg::ToolPlanPubSubType;
  static constexpr const char* kToolPlan = topic_name(TopicId::kToolPlan);
  /// The VehicleState topic `vehicle` writes (one topic per writer: security grants are per topic).
  static constexpr const char* vehicle_topic(core::VehicleId vehicle) {
    return vehicle == core::VehicleId::kBase ? kVehicleStateBaseTopic : kVehicleStateToolTopic;
  }
};

template <>
struct Wire<core::Spatial> {
  using VehicleMsg = msg::VehicleState3PubSubType;
  using CableMsg = msg::CableState3PubSubType;
  using ToolTelemetryMsg = msg::ToolTelemetry3PubSubType;
  static constexpr const char* kVehicleType = "VehicleState3";
  static constexpr const char* kCableType = "CableState3";
  static constexpr const char* kToolTelemetryType = "ToolTelemetry3";
  static constexpr const char* kCableTopic = kCableState3Topic;
  static constexpr const char* kToolTelemetry = kToolTelemetry3Topic;
  /// The base's telemetry (the dynamic base's hover law, every step; the planar wire has none yet).
  using BaseTelemetryMsg = msg::BaseTelemetry3PubSubType;
  static constexpr const char* kBaseTelemetryType = "BaseTelemetry3";
  static constexpr const char* kBaseTelemetry = kBaseTelemetry3Topic;
  using TrajectoryCommandMsg = msg::TrajectoryCommand3PubSubType;
  static constexpr const char* kTrajectoryCommand = kTrajectoryCommand3Topic;
  using ToolPlanMsg = msg::ToolPlan3PubSubType;
  static constexpr const char* kToolPlan = topic_name(TopicId::kToolPlan3);
  static constexpr const char* vehicle_topic(core::VehicleId vehicle) {
    return vehicle == core::VehicleId::kBase ? kVehicleState3BaseTopic : kVehicleState3ToolTopic;
  }
};

}  // namespace tandem::dds
