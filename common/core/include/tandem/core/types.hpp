#pragma once
/// @file types.hpp
/// Shared vector types and conventions of the Tandem core.
///
/// Conventions (used everywhere in the core):
/// - World frame W: x horizontal, y vertical **up** (planar); in 3-D, z is up.
/// - "force_on_X" is always the force exerted **by the cable on body X**, in the world frame.
/// - The paper's tension T (eq. 2) is the opposite of the force on the tool: T = -force_on_tool.
/// - Units are in the names: _m, _mps, _mps2, _n, _nm, _rad, _radps, _s, _kg, _kgpm.
#include <Eigen/Core>

namespace tandem::core {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

}  // namespace tandem::core
