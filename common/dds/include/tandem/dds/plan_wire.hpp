#pragma once
/// @file plan_wire.hpp
/// The tool's plan on the wire (msg::ToolPlan / ToolPlan3, topics tandem/tool_plan(3)): its conversions, bit for
/// bit, and the check a reader applies before it draws one. Written by tandem-tool-uav (before the run, and at
/// each step it applies an accepted trajectory command), read by tandem-ground-station.
#include <string>

#include "tandem/core/tool_plan.hpp"
#include "tandemPubSubTypes.h"

namespace tandem::dds {

/// A plan of more than kMaxPlanSegments segments travels with its newest ones (core::plan_of keeps those).
void to_msg(const core::ToolPlan& in, msg::ToolPlan& out);
core::ToolPlan from_msg(const msg::ToolPlan& in);
void to_msg(const core::ToolPlan3& in, msg::ToolPlan3& out);
core::ToolPlan3 from_msg(const msg::ToolPlan3& in);

/// "" or why the plan is not drawn: step < 0 or beyond `steps`, a non-finite point, time or yaw, a duration <= 0,
/// or segments out of time order.
std::string check(const core::ToolPlan& p, std::int64_t steps);
std::string check(const core::ToolPlan3& p, std::int64_t steps);

}  // namespace tandem::dds
