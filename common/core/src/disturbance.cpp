#include "tandem/core/disturbance.hpp"

#include <algorithm>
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
  const double w = d.angular_frequency_radps;
  const double arg = w * (t_s - d.start_s) + d.phase_rad;
  const double s = std::sin(arg);
  return {d.amplitude * s, d.amplitude * w * std::cos(arg), -d.amplitude * w * w * s};
}

const SwitchedAxis::Segment& SwitchedAxis::segment_at(double t_s) const {
  return (count_ == 2 && t_s >= segments_[1].begin_s) ? segments_[1] : segments_[0];
}

DisturbanceValue SwitchedAxis::at(double t_s) const {
  const Segment& g = segment_at(t_s);
  DisturbanceValue v = evaluate(g.d, t_s);
  if (!g.blended || t_s >= g.begin_s + g.blend_s) return v;
  // Quintic Hermite basis on u in [0, 1]: H0 carries the value, H1 the slope, H2 the curvature at u = 0; all three
  // and their first two derivatives vanish at u = 1.
  const double T = g.blend_s;
  const double u = (t_s - g.begin_s) / T;
  const double u2 = u * u, u3 = u2 * u, u4 = u3 * u, u5 = u4 * u;
  const double h0 = 1.0 - 10.0 * u3 + 15.0 * u4 - 6.0 * u5;
  const double h1 = u - 6.0 * u3 + 8.0 * u4 - 3.0 * u5;
  const double h2 = 0.5 * (u2 - 3.0 * u3 + 3.0 * u4 - u5);
  const double dh0 = -30.0 * u2 + 60.0 * u3 - 30.0 * u4;
  const double dh1 = 1.0 - 18.0 * u2 + 32.0 * u3 - 15.0 * u4;
  const double dh2 = 0.5 * (2.0 * u - 9.0 * u2 + 12.0 * u3 - 5.0 * u4);
  const double ddh0 = -60.0 * u + 180.0 * u2 - 120.0 * u3;
  const double ddh1 = -36.0 * u + 96.0 * u2 - 60.0 * u3;
  const double ddh2 = 0.5 * (2.0 - 18.0 * u + 36.0 * u2 - 20.0 * u3);
  const double b0 = g.c0, b1 = g.c1 * T, b2 = g.c2 * T * T;  // the mismatch in u's units
  v.value += b0 * h0 + b1 * h1 + b2 * h2;
  v.rate += (b0 * dh0 + b1 * dh1 + b2 * dh2) / T;
  v.accel += (b0 * ddh0 + b1 * ddh1 + b2 * ddh2) / (T * T);
  return v;
}

void SwitchedAxis::replace(const AxisDisturbance& next, double now_s, double blend_s) {
  // A replacement whose time has not come is superseded; the segment in effect now stays the first.
  if (count_ == 2 && segments_[1].begin_s > now_s) count_ = 1;
  if (count_ == 2) {
    segments_[0] = segments_[1];
    count_ = 1;
  }
  Segment n;
  n.d = next;
  n.begin_s = std::max(now_s, next.start_s);
  n.blend_s = blend_s;
  if (blend_s > 0.0) {
    const DisturbanceValue was = at(n.begin_s);
    const DisturbanceValue will = evaluate(next, n.begin_s);
    n.c0 = was.value - will.value;
    n.c1 = was.rate - will.rate;
    n.c2 = was.accel - will.accel;
    n.blended = n.c0 != 0.0 || n.c1 != 0.0 || n.c2 != 0.0;
  }
  segments_[1] = n;
  count_ = 2;
}

}  // namespace tandem::core
