#pragma once
// Shared by cable.cpp, cable_statics*.cpp and cable_dynamics.cpp (not installed: no API).
#include <cmath>

#include "tandem/core/limits.hpp"
#include "tandem/core/types.hpp"

namespace tandem::core::cable_detail {

inline constexpr int kMaxSegments = limits::kMaxCableSegments;

inline bool finite(const Vec2& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }
inline bool finite(const Vec3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

}  // namespace tandem::core::cable_detail
