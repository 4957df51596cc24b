#pragma once
/// @file plan3.hpp
/// What the tool of a dimension: 3 run flies, and the command that extends it: the path (Trajectory3, the planar
/// rest-to-rest segments in space) and the yaw reference psi(t) that goes with it (controller3d.hpp: b1c =
/// (cos psi, sin psi, 0)). Each waypoint brings the yaw reached at its arrival, linearly in time over its segment
/// (scenario.tool.waypoints[i].yaw_rad, docs/MODEL.md); a commanded waypoint without a yaw keeps the yaw the plan
/// reaches before it. Between and after segments the yaw is held.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tandem/core/guard3d.hpp"
#include "tandem/core/trajectory.hpp"

namespace tandem::core {

/// A waypoint of a 3-D trajectory command (msg::Waypoint3): the point, its duration and, when given, the yaw
/// reference reached at the point [rad] (none: the yaw the plan reaches before it is kept).
struct CommandWaypoint3 {
  Waypoint3 waypoint{};
  std::optional<double> yaw_rad{};
};

/// New 3-D waypoints appended after the current plan (or, with hold, the pending segments dropped): the 3-D form
/// of TrajectoryCommand (samples.hpp), msg::TrajectoryCommand3 on the wire.
struct TrajectoryCommand3 {
  std::uint64_t command_id{0};
  bool hold{false};
  std::vector<CommandWaypoint3> waypoints;
};

/// The 3-D tool's plan: its path and its yaw reference, one segment of each per waypoint, on the same times.
class Plan3 {
 public:
  /// Holds start_m and yaw0_rad from t = 0 on.
  explicit Plan3(const Vec3& start_m = Vec3::Zero(), double yaw0_rad = 0.0) : path_(start_m), yaw0_rad_(yaw0_rad) {}

  /// Appends the waypoints at max(t_now_s, end_time_s()), as Trajectory3::append; each waypoint's yaw is the one
  /// it gives, else the previous one's. Preconditions: as Trajectory3::append, yaws finite.
  void append(const std::vector<CommandWaypoint3>& waypoints, double t_now_s);
  /// Drops every segment (path and yaw) that has not started at t_now_s.
  void drop_pending(double t_now_s);

  FlatOutput3 evaluate(double t_s) const { return path_.evaluate(t_s); }
  /// The yaw reference at t_s: from the yaw the plan holds before a segment towards its waypoint's, linearly in
  /// time over the segment (SpaceRunParams::yaw_at for the scenario's waypoints, bit for bit).
  double yaw_at(double t_s) const;

  const Trajectory3& path() const { return path_; }
  double end_time_s() const { return path_.end_time_s(); }
  const Vec3& final_point_m() const { return path_.final_point_m(); }
  /// The yaw held after the last segment.
  double final_yaw_rad() const { return yaws_.empty() ? yaw0_rad_ : yaws_.back(); }
  const std::vector<Trajectory3::Segment>& segments() const { return path_.segments(); }

 private:
  Trajectory3 path_;
  double yaw0_rad_;
  std::vector<double> yaws_;  ///< the yaw reached at the end of each of path_'s segments
};

/// The 3-D domain guard (check_guard3d) on the points of `waypoints`: "" when they pass, and *appended is `current`
/// with them appended at t_now_s (their yaws with them); else the reason. `current` is never changed.
std::string check_guard(const Plan3& current, const std::vector<CommandWaypoint3>& waypoints, double t_now_s,
                        const GuardContext3& g, Plan3* appended);

}  // namespace tandem::core
