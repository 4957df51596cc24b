#pragma once
/// @file convert.hpp
/// IDL <-> core conversions. Generated types stop here: the core and the logic never see them.
/// Doubles are copied unchanged (bit for bit). Writers fill a reused message object.
#include <string>

#include "tandem/core/samples.hpp"
#include "tandem/core/wire_bounds.hpp"
#include "tandemPubSubTypes.h"

namespace tandem::dds {

void to_msg(const core::VehicleSample& in, msg::VehicleState& out);
core::VehicleSample from_msg(const msg::VehicleState& in);

/// Node positions beyond the IDL bound (kMaxCableNodes) are not sent (the bound is checked at start-up).
void to_msg(const core::CableSample& in, msg::CableState& out);
void from_msg(const msg::CableState& in, core::CableSample& out);

void to_msg(const core::ToolTelemetry& in, msg::ToolTelemetry& out);
core::ToolTelemetry from_msg(const msg::ToolTelemetry& in);

void to_msg(const core::TrajectoryCommand& in, msg::TrajectoryCommand& out);
core::TrajectoryCommand from_msg(const msg::TrajectoryCommand& in);

void to_msg(const core::DisturbanceCommand& in, msg::DisturbanceCommand& out);
/// False (with the reason) when the message names an unknown kind, axis or target.
bool from_msg(const msg::DisturbanceCommand& in, core::DisturbanceCommand& out, std::string* why);

/// The IDL's bounds (CableState nodes, TrajectoryCommand waypoints): the core's constants, taken from the IDL.
using core::wire::kMaxCableNodes;
using core::wire::kMaxWaypoints;

}  // namespace tandem::dds
