#include "tandem/core/disturbance.hpp"

#include <cmath>

#include "validate_util.hpp"

namespace tandem::core {

const char* to_string(DisturbanceKind k) {
  switch (k) {
    case DisturbanceKind::kOff: return "off";
    case DisturbanceKind::kSinusoid: return "sinusoid";
    case DisturbanceKind::kStep: return "step";
  }
  return "?";
}

void validate(const AxisDisturbance& d, const char* prefix) {
  detail::require_finite(prefix, "amplitude", d.amplitude);
  detail::require_non_negative(prefix, "angular_frequency_radps", d.angular_frequency_radps);
  detail::require_finite(prefix, "phase_rad", d.phase_rad);
  detail::require_non_negative(prefix, "start_s", d.start_s);
}

DisturbanceValue evaluate(const AxisDisturbance& d, double t_s) {
  if (d.kind == DisturbanceKind::kOff || t_s < d.start_s) return {};
  if (d.kind == DisturbanceKind::kStep) return {d.amplitude, 0.0};
  const double arg = d.angular_frequency_radps * (t_s - d.start_s) + d.phase_rad;
  return {d.amplitude * std::sin(arg), d.amplitude * d.angular_frequency_radps * std::cos(arg)};
}

}  // namespace tandem::core
