/// @file cable.cpp
/// The cable's shared contract: parameter validation and status names. The statics solver is in
/// cable_statics.cpp, the dynamics in cable_dynamics.cpp.
#include "tandem/core/cable.hpp"

#include "cable_internal.hpp"
#include "validate_util.hpp"

namespace tandem::core {

using cable_detail::kMaxSegments;

void validate(const CableParams& p, const char* prefix) {
  using detail::fail;
  using detail::join;
  detail::require_positive(prefix, "length_m", p.length_m);
  detail::require_positive(prefix, "lambda_kgpm", p.lambda_kgpm);
  if (p.segments < 1) fail(join(prefix, "segments"), p.segments, "must be an integer >= 1");
  if (p.segments > kMaxSegments)
    fail(join(prefix, "segments"), p.segments,
         "must be <= " + std::to_string(kMaxSegments) + " (CableState carries at most " +
             std::to_string(kMaxSegments + 1) + " nodes)");
  // +inf is the inextensible chain (statics only); NaN fails the comparison.
  if (!(p.axial_stiffness_n > 0.0))
    fail(join(prefix, "axial_stiffness_n"), p.axial_stiffness_n, "must be > 0 (may be +inf)");
  detail::require_non_negative(prefix, "damping_ratio", p.damping_ratio);
  detail::require_positive(prefix, "g_mps2", p.g_mps2);
}

const char* to_string(CableStatus s) {
  switch (s) {
    case CableStatus::kOk: return "ok";
    case CableStatus::kTaut: return "taut";
    case CableStatus::kNotConverged: return "not_converged";
    case CableStatus::kInvalidInput: return "invalid";
    case CableStatus::kNonFinite: return "non_finite";
  }
  return "unknown";
}

}  // namespace tandem::core
