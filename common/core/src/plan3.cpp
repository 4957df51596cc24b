#include "tandem/core/plan3.hpp"

#include <algorithm>

namespace tandem::core {

namespace {
std::vector<Waypoint3> points_of(const std::vector<CommandWaypoint3>& waypoints) {
  std::vector<Waypoint3> points;
  points.reserve(waypoints.size());
  for (const CommandWaypoint3& w : waypoints) points.push_back(w.waypoint);
  return points;
}
}  // namespace

void Plan3::append(const std::vector<CommandWaypoint3>& waypoints, double t_now_s) {
  double yaw = final_yaw_rad();
  for (const CommandWaypoint3& w : waypoints) {
    yaw = w.yaw_rad.value_or(yaw);
    yaws_.push_back(yaw);
  }
  path_.append(points_of(waypoints), t_now_s);
}

void Plan3::drop_pending(double t_now_s) {
  // Segments start in time order, so the dropped ones are the last ones: their yaws go with them.
  path_.drop_pending(t_now_s);
  yaws_.resize(path_.segments().size());
}

double Plan3::yaw_at(double t_s) const {
  // The operations of SpaceRunParams::yaw_at: a segment's start is the previous one's t0 + duration, as
  // Trajectory3::append accumulates it, so that the scenario's waypoints give the yaw they always gave.
  double yaw = yaw0_rad_;
  const auto& segs = path_.segments();
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const double t1 = segs[i].t0_s + segs[i].duration_s;
    if (t_s < t1) return yaw + (yaws_[i] - yaw) * std::max(0.0, t_s - segs[i].t0_s) / segs[i].duration_s;
    yaw = yaws_[i];
  }
  return yaw;
}

std::string check_guard(const Plan3& current, const std::vector<CommandWaypoint3>& waypoints, double t_now_s,
                        const GuardContext3& g, Plan3* appended) {
  // The yaw does not enter the guard: the tilt of the thrust axis does not depend on it.
  std::string why = check_guard3d(current.path(), points_of(waypoints), t_now_s, g, nullptr);
  if (!why.empty()) return why;
  if (appended) {
    Plan3 next = current;
    next.append(waypoints, t_now_s);
    *appended = std::move(next);
  }
  return "";
}

}  // namespace tandem::core
