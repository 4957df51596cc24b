#pragma once
/// @file step_end.hpp
/// The one rule by which a vehicle's step ends the run on its own state, for the steps of both vehicles (the base's
/// and the tool's, each written once over the dimension).
#include <cstdint>
#include <string>

namespace tandem::core {

/// After step k: "" or why the run must end, the vehicle's state k + 1 (`next`, whose p_m and v_mps are Eigen
/// vectors of either dimension) not being finite ("non-finite WHO state at step K+1"). The run's last step's
/// successor (k + 1 == steps) is not published, so it is not checked.
template <class State>
std::string non_finite_successor(const State& next, std::int64_t k, std::int64_t steps, const char* who) {
  if (k + 1 < steps && (!next.p_m.allFinite() || !next.v_mps.allFinite()))
    return std::string("non-finite ") + who + " state at step " + std::to_string(k + 1);
  return "";
}

}  // namespace tandem::core
