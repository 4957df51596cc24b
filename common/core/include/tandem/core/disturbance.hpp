#pragma once
/// @file disturbance.hpp
/// Per-axis disturbance on the base UAV: off, a sinusoid A sin(w (t - t0) + phi) for t >= t0, or a step
/// A for t >= t0. The amplitude is a position [m] for the kinematic (paper) base and a force [N] for the
/// dynamic base.
#include <array>

#include "tandem/core/types.hpp"

namespace tandem::core {

enum class DisturbanceKind { kOff, kSinusoid, kStep };
const char* to_string(DisturbanceKind k);

struct AxisDisturbance {
  DisturbanceKind kind{DisturbanceKind::kOff};
  double amplitude{0.0};                ///< m (kinematic base) or N (dynamic base)
  double angular_frequency_radps{0.0};  ///< sinusoid only
  double phase_rad{0.0};                ///< sinusoid only
  double start_s{0.0};
};

/// Throws std::invalid_argument naming "<prefix>.<field> = <value>: ...". The context-free part only
/// (finite, non-negative frequency and start); scenarios and commands are checked against the physical
/// limits with check_disturbance (tandem/core/limits.hpp).
void validate(const AxisDisturbance& d, const char* prefix);

/// Value and time derivative of one axis at t_s.
struct DisturbanceValue {
  double value{0.0};
  double rate{0.0};
};
DisturbanceValue evaluate(const AxisDisturbance& d, double t_s);

/// Disturbances for x (index 0) and y (index 1).
struct PlanarDisturbance {
  std::array<AxisDisturbance, 2> axis{};
  Vec2 value(double t_s) const;
  Vec2 rate(double t_s) const;
};

}  // namespace tandem::core
