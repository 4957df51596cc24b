#pragma once
/// @file trajectory.hpp
/// Rest-to-rest trajectories: straight segments between waypoints, each timed by the 9th-order
/// polynomial s(u) = 126u^5 - 420u^6 + 540u^7 - 315u^8 + 70u^9 (u = (t - t0)/T), whose derivatives up to
/// 4th order vanish at both ends (ERRATA: 4th, not 5th); after the last waypoint the goal is held.
#include <vector>

#include "tandem/core/types.hpp"

namespace tandem::core {

/// Desired position and its derivatives at one time.
struct FlatOutput {
  Vec2 p_m{Vec2::Zero()};
  Vec2 v_mps{Vec2::Zero()};
  Vec2 a_mps2{Vec2::Zero()};
  Vec2 j_mps3{Vec2::Zero()};
  Vec2 s_mps4{Vec2::Zero()};
};

struct Waypoint {
  Vec2 p_m{Vec2::Zero()};
  double duration_s{1.0};  ///< time to travel from the previous point to this one, > 0
};

/// The normalised 9th-order profile and its derivatives w.r.t. u: out[0..4] = s, s', s'', s''', s''''.
void rest_to_rest_profile(double u, double out[5]);

class Trajectory {
 public:
  /// Holds `start` from t = 0 on.
  explicit Trajectory(const Vec2& start_m = Vec2::Zero());

  /// Appends segments starting where the plan ends (at max(t_now_s, end_time_s())), so that every
  /// segment starts and ends at rest. Preconditions: durations > 0 and finite (checked by the caller).
  void append(const std::vector<Waypoint>& waypoints, double t_now_s);

  /// Drops every segment that has not started at t_now_s (the current one finishes, then hold).
  void drop_pending(double t_now_s);

  FlatOutput evaluate(double t_s) const;

  /// Time at which the last segment ends (0 for a pure hold).
  double end_time_s() const;
  /// Position held after the last segment.
  const Vec2& final_point_m() const;

  struct Segment {
    double t0_s;
    double duration_s;
    Vec2 from_m;
    Vec2 to_m;
  };
  const std::vector<Segment>& segments() const { return segments_; }

 private:
  Vec2 start_m_;
  std::vector<Segment> segments_;
};

}  // namespace tandem::core
