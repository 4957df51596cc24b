#include "tandem/core/limits.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "tandem/core/scenario.hpp"
#include "validate_util.hpp"

namespace tandem::core {

CommandLimits command_limits(const Scenario& s) {
  CommandLimits l;
  l.dynamic_base = s.base.mode == BaseMode::kDynamic;
  l.cable_length_m = s.cable.length_m;
  l.base_weight_n = s.base.body.mass_kg * s.g_mps2;
  l.control_period_s = s.control_period_s;
  return l;
}

std::string fmt_limited(double v) { return detail::fmt_value(v); }

namespace {
std::string said(const std::string& path, double v, const std::string& rule) {
  return path + " = " + fmt_limited(v) + ": " + rule;
}
}  // namespace

std::string check_disturbance(const AxisDisturbance& d, const std::string& prefix, const CommandLimits& lim) {
  const std::string amp = prefix + (lim.dynamic_base ? ".amplitude_n" : ".amplitude_m");
  const std::string freq = prefix + ".angular_frequency_radps";
  const std::string phase = prefix + ".phase_rad";
  const std::string start = prefix + ".start_s";
  if (!std::isfinite(d.amplitude)) return said(amp, d.amplitude, "must be finite");
  if (!std::isfinite(d.angular_frequency_radps) || d.angular_frequency_radps < 0.0)
    return said(freq, d.angular_frequency_radps, "must be >= 0 and finite");
  if (!std::isfinite(d.phase_rad)) return said(phase, d.phase_rad, "must be finite");
  if (!std::isfinite(d.start_s) || d.start_s < 0.0) return said(start, d.start_s, "must be >= 0 and finite");
  if (d.start_s > limits::kMaxTimeS) return said(start, d.start_s, "must be <= " + fmt_limited(limits::kMaxTimeS) + " s");
  if (d.kind == DisturbanceKind::kOff) return "";
  // Peak of A sin(.) and of the step A is |A|.
  if (lim.dynamic_base) {
    const double max_n = limits::kMaxDisturbanceForceWeights * lim.base_weight_n;
    if (!(std::abs(d.amplitude) < max_n))
      return said(amp, d.amplitude, "|A| must be < the base's weight M g = " + fmt_limited(max_n) + " N");
  } else if (!(std::abs(d.amplitude) < lim.cable_length_m)) {
    return said(amp, d.amplitude,
                "|A| must be < cable.length_m = " + fmt_limited(lim.cable_length_m) + " m (peak displacement)");
  }
  if (d.kind == DisturbanceKind::kSinusoid) {
    const double nyquist = M_PI / lim.control_period_s;
    if (!(d.angular_frequency_radps <= nyquist))
      return said(freq, d.angular_frequency_radps,
                  "must be <= pi / control_period_s = " + fmt_limited(nyquist) + " rad/s (Nyquist)");
    if (!(std::abs(d.phase_rad) <= limits::kMaxPhaseRad))
      return said(phase, d.phase_rad, "|phase| must be <= 2 pi");
  }
  return "";
}

std::string check_waypoint(const Waypoint& w, const std::string& prefix, double control_period_s) {
  const char* axis[] = {"[0]", "[1]"};
  for (int i = 0; i < 2; ++i) {
    const double v = w.p_m[i];
    const std::string path = prefix + ".position_m" + axis[i];
    if (!std::isfinite(v)) return said(path, v, "must be finite");
    if (!(std::abs(v) <= limits::kMaxAbsPositionM))
      return said(path, v, "|x| must be <= " + fmt_limited(limits::kMaxAbsPositionM) + " m");
  }
  const std::string path = prefix + ".duration_s";
  if (!std::isfinite(w.duration_s) || !(w.duration_s > 0.0)) return said(path, w.duration_s, "must be > 0 and finite");
  if (!(w.duration_s >= control_period_s))
    return said(path, w.duration_s, "must be >= control_period_s = " + fmt_limited(control_period_s) + " s");
  if (!(w.duration_s <= limits::kMaxTimeS))
    return said(path, w.duration_s, "must be <= " + fmt_limited(limits::kMaxTimeS) + " s");
  return "";
}

double cable_substeps_needed(const CableParams& p, double control_period_s) {
  const double h = cable_rk4_max_substep_s(p);
  if (!(h > 0.0) || !std::isfinite(h)) return HUGE_VAL;
  return std::max(1.0, std::ceil(control_period_s / h));
}

std::string check_cable_substeps(const CableParams& p, double control_period_s, const std::string& prefix) {
  const double m = cable_substeps_needed(p, control_period_s);
  if (m <= limits::kMaxCableSubsteps) return "";
  // Which key needs them: the stiffness alone (damping up to critical adds nothing), or the damping.
  CableParams undamped = p;
  undamped.damping_ratio = std::min(p.damping_ratio, 0.5);
  const bool stiffness = cable_substeps_needed(undamped, control_period_s) > limits::kMaxCableSubsteps;
  const std::string key = stiffness ? ".axial_stiffness_n" : ".damping_ratio";
  const double value = stiffness ? p.axial_stiffness_n : p.damping_ratio;
  return said(prefix + key, value,
              "needs " + fmt_limited(m) + " RK4 sub-steps per control step (segments = " + std::to_string(p.segments) +
                  ", control_period_s = " + fmt_limited(control_period_s) + "); the limit is " +
                  std::to_string(limits::kMaxCableSubsteps));
}

}  // namespace tandem::core
