#pragma once
/// @file sim_clock.hpp
/// Simulation time, written once. A run advances in control steps k = 0, 1, ... of length dt_s (the
/// scenario's control_period_s); step k starts at t_k = t_of(k). Every time a component derives from a step
/// number (sample time stamps, the trajectory's and the disturbances' evaluation times, the time a command
/// takes effect) comes from t_of, so the in-process run, the participants and the validators of network
/// samples compute the same double for the same step.
#include <cstdint>

namespace tandem::core {

struct SimClock {
  double dt_s{0.001};  ///< control period [s], > 0

  /// t_k = k * dt_s [s]: k converted to double (exact for |k| < 2^53), then one rounded product.
  double t_of(std::int64_t k) const { return static_cast<double>(k) * dt_s; }
};

}  // namespace tandem::core
