#pragma once
/// @file axis_disturbances.hpp
/// The tests' one way to write an axis's disturbance: a sinusoid A sin(w (t - start) + phase) from start on, or
/// a step of A from start on (core::AxisDisturbance; A in m for a kinematic base, N for a dynamic one).
#include "tandem/core/disturbance.hpp"

namespace tandem_test {

inline tandem::core::AxisDisturbance sinusoid(double a, double w, double phase = 0.0, double start = 0.0) {
  tandem::core::AxisDisturbance d;
  d.kind = tandem::core::DisturbanceKind::kSinusoid;
  d.amplitude = a;
  d.angular_frequency_radps = w;
  d.phase_rad = phase;
  d.start_s = start;
  return d;
}

inline tandem::core::AxisDisturbance step(double a, double start = 0.0) {
  tandem::core::AxisDisturbance d;
  d.kind = tandem::core::DisturbanceKind::kStep;
  d.amplitude = a;
  d.start_s = start;
  return d;
}

}  // namespace tandem_test
