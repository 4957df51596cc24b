/// @file guard3d.cpp
/// The 3-D domain guard: distance to the base at the waypoints, predicted tilt along the new segments.
#include "tandem/core/guard3d.hpp"

#include <cmath>
#include <sstream>

#include "tandem/core/controller3d.hpp"

namespace tandem::core {

namespace {

std::string point(const Vec3& p) {
  std::ostringstream os;
  os << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return os.str();
}

// Samples per segment for the predicted tilt (the planar guard's density).
constexpr int kTiltSamples = 64;

}  // namespace

std::string check_guard3d(const Trajectory3& current, const std::vector<Waypoint3>& waypoints, double t_now_s,
                          const GuardContext3& g, Trajectory3* appended) {
  std::ostringstream why;
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    // Segments are straight, so the distance to a fixed base peaks at an end point.
    const double d = (waypoints[i].p_m - g.base_m).norm();
    if (d < g.max_distance_m) continue;
    why << "waypoint " << i << " " << point(waypoints[i].p_m) << ": distance to the base " << d
        << " m reaches L* = " << g.max_distance_m << " m";
    return why.str();
  }
  Trajectory3 plan = current;
  const std::size_t old_segments = plan.segments().size();
  plan.append(waypoints, t_now_s);
  const auto& segs = plan.segments();
  for (std::size_t s = old_segments; s < segs.size(); ++s) {
    for (int j = 0; j <= kTiltSamples; ++j) {
      const FlatOutput3 ref = plan.evaluate(segs[s].t0_s + segs[s].duration_s * j / kTiltSamples);
      const CatenaryResult3 cat = solve_catenary(g.base_m, ref.p_m, g.catenary);
      if (cat.status != CatenaryStatus::kOk) return "segment to " + point(segs[s].to_m) + ": cable taut";
      // The feed-forward force of (3a) on the reference: M a_d + T^c + M g e3.
      Vec3 force = g.mass_kg * ref.a_mps2 - cat.force_on_tool_n;
      force.z() += g.mass_kg * g.g_mps2;
      const double tilt = tilt_from_vertical(force);
      if (tilt < g.max_tilt_rad) continue;
      why << "segment to " << point(segs[s].to_m) << ": commanded tilt " << tilt << " rad reaches pi/2 - delta = "
          << g.max_tilt_rad << " rad";
      return why.str();
    }
  }
  if (appended) *appended = std::move(plan);
  return "";
}

}  // namespace tandem::core
