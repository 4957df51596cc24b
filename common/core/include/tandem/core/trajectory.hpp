#pragma once
/// @file trajectory.hpp
/// Rest-to-rest trajectories: straight segments between waypoints, each timed by the 9th-order
/// polynomial s(u) = 126u^5 - 420u^6 + 540u^7 - 315u^8 + 70u^9 (u = (t - t0)/T), whose derivatives up to
/// 4th order vanish at both ends (ERRATA: 4th, not 5th); after the last waypoint the goal is held.
#include <vector>

#include "tandem/core/types.hpp"

namespace tandem::core {

/// Desired position and its derivatives at one time. V is Vec2 (planar) or Vec3.
template <class V>
struct FlatOutputT {
  V p_m{V::Zero()};
  V v_mps{V::Zero()};
  V a_mps2{V::Zero()};
  V j_mps3{V::Zero()};
  V s_mps4{V::Zero()};
};

template <class V>
struct WaypointT {
  V p_m{V::Zero()};
  double duration_s{1.0};  ///< time to travel from the previous point to this one, > 0
};

/// The normalised 9th-order profile and its derivatives w.r.t. u: out[0..4] = s, s', s'', s''', s''''.
void rest_to_rest_profile(double u, double out[5]);

/// One implementation for the plane and for space: the planar instantiation computes what the planar
/// trajectory always did, component by component.
template <class V>
class TrajectoryT {
 public:
  using Flat = FlatOutputT<V>;
  using Wp = WaypointT<V>;

  /// Holds `start` from t = 0 on.
  explicit TrajectoryT(const V& start_m = V::Zero());

  /// Appends segments starting where the plan ends (at max(t_now_s, end_time_s())), so that every
  /// segment starts and ends at rest. Preconditions: durations > 0 and finite (checked by the caller).
  void append(const std::vector<Wp>& waypoints, double t_now_s);

  /// Drops every segment that has not started at t_now_s (the current one finishes, then hold).
  void drop_pending(double t_now_s);

  Flat evaluate(double t_s) const;

  /// Time at which the last segment ends (0 for a pure hold).
  double end_time_s() const;
  /// Position held after the last segment.
  const V& final_point_m() const;

  struct Segment {
    double t0_s;
    double duration_s;
    V from_m;
    V to_m;
  };
  const std::vector<Segment>& segments() const { return segments_; }

 private:
  V start_m_;
  std::vector<Segment> segments_;
};

// Both instantiations are compiled once, in trajectory.cpp.
extern template class TrajectoryT<Vec2>;
extern template class TrajectoryT<Vec3>;

using FlatOutput = FlatOutputT<Vec2>;
using Waypoint = WaypointT<Vec2>;
using Trajectory = TrajectoryT<Vec2>;
using FlatOutput3 = FlatOutputT<Vec3>;
using Waypoint3 = WaypointT<Vec3>;
using Trajectory3 = TrajectoryT<Vec3>;

}  // namespace tandem::core
