#pragma once
/// @file guard3d.hpp
/// The domain guards of Section IV-A in 3-D: every new waypoint must lie closer than L* to the base, and
/// the predicted feed-forward tilt of the thrust axis from the vertical along every new segment (the
/// catenary for the base where it is) must stay below pi/2 - delta. At run time the controller clamps the
/// commanded tilt below the same bound (thrust_axis, controller3d.hpp).
#include <string>
#include <vector>

#include "tandem/core/catenary.hpp"
#include "tandem/core/trajectory.hpp"

namespace tandem::core {

struct GuardContext3 {
  Vec3 base_m{Vec3::Zero()};    ///< where the base is when the waypoints are appended
  CatenaryParams catenary{};
  double mass_kg{1.5};          ///< the tool's
  double g_mps2{9.81};
  double max_distance_m{9.5};   ///< L* < L
  double max_tilt_rad{1.37};    ///< pi/2 - delta
};

/// "" when the waypoints pass, and *appended is `current` with them appended at t_now_s; else the reason
/// ("waypoint 0 (9, 0, 4): distance to the base 9.85 m reaches L* = 9.5 m"). `current` is never changed.
std::string check_guard3d(const Trajectory3& current, const std::vector<Waypoint3>& waypoints, double t_now_s,
                          const GuardContext3& g, Trajectory3* appended);

}  // namespace tandem::core
