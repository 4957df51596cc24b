#pragma once
/// @file convert.hpp
/// IDL <-> core conversions. Generated types stop here: the core and the logic never see them.
/// Doubles are copied unchanged (bit for bit). Writers fill a reused message object.
#include <string>

#include "tandem/core/plan3.hpp"
#include "tandem/core/samples.hpp"
#include "tandem/core/samples3d.hpp"
#include "tandem/core/wire_bounds.hpp"
#include "tandemPubSubTypes.h"

namespace tandem::dds {

// Each message kind has a planar and a 3-D form (dds::Wire<D> names them); one template in convert.cpp serves both.

/// The 3-D attitude travels as the sample's quaternion, unchanged.
void to_msg(const core::VehicleSample& in, msg::VehicleState& out);
void to_msg(const core::VehicleSample3& in, msg::VehicleState3& out);
core::VehicleSample from_msg(const msg::VehicleState& in);
core::VehicleSample3 from_msg(const msg::VehicleState3& in);

/// Node positions beyond the IDL bound (kMaxCableNodes) are not sent (the bound is checked at start-up).
void to_msg(const core::CableSample& in, msg::CableState& out);
void to_msg(const core::CableSample3& in, msg::CableState3& out);
void from_msg(const msg::CableState& in, core::CableSample& out);
void from_msg(const msg::CableState3& in, core::CableSample3& out);

void to_msg(const core::ToolTelemetry& in, msg::ToolTelemetry& out);
void to_msg(const core::ToolTelemetry3& in, msg::ToolTelemetry3& out);
core::ToolTelemetry from_msg(const msg::ToolTelemetry& in);
core::ToolTelemetry3 from_msg(const msg::ToolTelemetry3& in);

/// Waypoints beyond the IDL bound (kMaxWaypoints) are not sent; a 3-D waypoint without a yaw travels as has_yaw
/// false, yaw_rad 0.
void to_msg(const core::TrajectoryCommand& in, msg::TrajectoryCommand& out);
void to_msg(const core::TrajectoryCommand3& in, msg::TrajectoryCommand3& out);
core::TrajectoryCommand from_msg(const msg::TrajectoryCommand& in);
core::TrajectoryCommand3 from_msg(const msg::TrajectoryCommand3& in);

/// The base's telemetry (3-D only: the planar wire has none yet).
void to_msg(const core::BaseTelemetry3& in, msg::BaseTelemetry3& out);
core::BaseTelemetry3 from_msg(const msg::BaseTelemetry3& in);

/// One form for both dimensions. False (with the reason) when the message names an unknown kind, axis or target.
void to_msg(const core::DisturbanceCommand& in, msg::DisturbanceCommand& out);
bool from_msg(const msg::DisturbanceCommand& in, core::DisturbanceCommand& out, std::string* why);

/// The IDL's bounds (CableState nodes, TrajectoryCommand waypoints): the core's constants, taken from the IDL.
using core::wire::kMaxCableNodes;
using core::wire::kMaxWaypoints;

}  // namespace tandem::dds
