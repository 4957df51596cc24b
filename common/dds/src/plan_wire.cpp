#include "tandem/dds/plan_wire.hpp"

#include <cmath>

namespace tandem::dds {

namespace {

template <class Plan>
std::string check_plan(const Plan& p, std::int64_t steps) {
  if (p.step < 0 || p.step >= steps)
    return "step = " + std::to_string(p.step) + ": must be in [0, " + std::to_string(steps) + ")";
  if (!std::isfinite(p.t_s) || !p.start_m.allFinite() || !std::isfinite(p.start_yaw_rad))
    return "step " + std::to_string(p.step) + ": non-finite time, start or yaw";
  double end_s = -INFINITY;
  for (std::size_t i = 0; i < p.segments.size(); ++i) {
    const auto& s = p.segments[i];
    const std::string at = "segments[" + std::to_string(i) + "]";
    if (!s.to_m.allFinite() || !std::isfinite(s.t0_s) || !std::isfinite(s.yaw_rad)) return at + ": not finite";
    if (!(s.duration_s > 0.0) || !std::isfinite(s.duration_s))
      return at + ".duration_s = " + std::to_string(s.duration_s) + ": must be > 0";
    if (s.t0_s < end_s) return at + ".t0_s = " + std::to_string(s.t0_s) + ": before the previous segment's end";
    end_s = s.t0_s + s.duration_s;
  }
  return "";
}

}  // namespace

// The conversions are convert.cpp's, beside the other messages'.

std::string check(const core::ToolPlan& p, std::int64_t steps) { return check_plan(p, steps); }
std::string check(const core::ToolPlan3& p, std::int64_t steps) { return check_plan(p, steps); }

}  // namespace tandem::dds
