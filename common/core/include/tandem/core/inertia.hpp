#pragma once
/// @file inertia.hpp
/// The one rule of an inertia, whatever holds it: the tool's and the base's plants, what the tool's controller
/// believes (tool.controller_model.inertia_kgm2), the controllers' own params; planar and 3-D. Every validate()
/// that meets an inertia calls these, so a value is refused alike, with one message, in every program.
#include <string>

#include "tandem/core/types.hpp"

namespace tandem::core {

/// Planar: the moment about the plane's normal, > 0 and finite. Throws std::invalid_argument
/// "<key> = -1: must be > 0 and finite".
void require_inertia(const std::string& key, double inertia_kgm2);

/// 3-D: the principal moments [Jxx, Jyy, Jzz] (body axes), each > 0 and finite ("<key>[i] = -1: must be > 0 and
/// finite"), and each at most the sum of the other two, the triangle inequality every rigid body's moments obey
/// ("<key>[2] = 0.07: must not exceed the sum of the other two principal moments").
void require_inertia(const std::string& key, const Vec3& inertia_kgm2);

}  // namespace tandem::core
