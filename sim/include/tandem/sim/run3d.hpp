#pragma once
/// @file run3d.hpp
/// The in-process run of a dimension: 3 scenario: the three processes' 3-D logic (ToolUav3dLogic: the tool UAV as
/// a rigid body flown by the 3-D SF or EHGO controller; CableLogic<core::Spatial>: the 3-D lumped-mass cable;
/// BaseLogic<core::Spatial>: the 3-D base, kinematic or dynamic), wired by direct calls in the planar runner's order
/// (lockstep.hpp): the states of step k ->
/// cable.step -> the tool's control at k and its plant over the period under cable k's force -> the base to
/// k+1 (dynamic: its hover law at k against the catenary to the tool at k, its plant under cable k's force).
#include <functional>

#include "tandem/core/controller_kind.hpp"
#include "tandem/core/samples3d.hpp"
#include "tandem/core/scenario.hpp"
#include "tandem/sim/lockstep.hpp"

namespace tandem::sim {

/// Called once per completed step with everything about it. May be empty.
using StepSink3 = std::function<void(const core::StepRecord3&)>;

/// Runs a dimension: 3 scenario (validated) with the given controller. Throws std::invalid_argument for a
/// planar scenario, or when the cable has no static equilibrium between the initial ends.
RunResult run_in_process3d(const core::Scenario& scenario, core::ControllerKind kind, const StepSink3& sink);

}  // namespace tandem::sim
