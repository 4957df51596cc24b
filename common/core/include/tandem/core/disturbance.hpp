#pragma once
/// @file disturbance.hpp
/// Per-axis disturbance on the base UAV (planar: x, y; 3-D: x, y, z): off, a sinusoid A sin(w (t - t0) + phi) for t >= t0, or a step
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

/// Independent disturbances of N axes: x (index 0), y (1) and, in 3-D, z (2).
template <int N>
struct AxisDisturbances {
  std::array<AxisDisturbance, N> axis{};
  Eigen::Matrix<double, N, 1> value(double t_s) const {
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) v[i] = evaluate(axis[i], t_s).value;
    return v;
  }
  Eigen::Matrix<double, N, 1> rate(double t_s) const {
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) v[i] = evaluate(axis[i], t_s).rate;
    return v;
  }
};
using PlanarDisturbance = AxisDisturbances<2>;   ///< x, y (y up)
using SpatialDisturbance = AxisDisturbances<3>;  ///< x, y, z (z up)

}  // namespace tandem::core
