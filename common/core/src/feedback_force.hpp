#pragma once
// The feedback-linearising force of (3a)/(10a), shared by the planar and the 3-D controllers (no API).
#include "tandem/core/controller.hpp"

namespace tandem::core::detail {

/// M (q1d'' + K1 e1 + K2 e2) + T^c + M sigma + M g e_up, component by component (V = Vec2: y up; Vec3: z up).
template <class V>
V feedback_linearising_force(double mass_kg, double g_mps2, const TrackingGains& k, const V& a_desired,
                             const V& e1, const V& e2, const V& tension, const V& sigma) {
  V f = mass_kg * (a_desired + k.k1 * e1 + k.k2 * e2) + tension + mass_kg * sigma;
  f[V::RowsAtCompileTime - 1] += mass_kg * g_mps2;
  return f;
}

}  // namespace tandem::core::detail
