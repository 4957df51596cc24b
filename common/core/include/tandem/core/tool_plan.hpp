#pragma once
/// @file tool_plan.hpp
/// The plan the tool flies, as it tells the others (msg::ToolPlan / ToolPlan3, topic tandem/tool_plan(3)): its
/// segments from the step it holds, and the command that set it. The tool writes one before the run (the
/// scenario's waypoints) and one each time it applies an accepted trajectory command, a hold included; the ground
/// station draws it (run.mcap's scene, the live view) instead of guessing the plan from the commands it sent.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "tandem/core/plan3.hpp"
#include "tandem/core/trajectory.hpp"
#include "tandem/core/types.hpp"
#include "tandem/core/wire_bounds.hpp"

namespace tandem::core {

/// The tool's plan from step `step` on, in the space of V (Vec2, Vec3).
template <class V>
struct ToolPlanT {
  struct Segment {
    V to_m{V::Zero()};        ///< the waypoint it ends at, W [m]
    double t0_s{0.0};         ///< simulation time it starts [s]
    double duration_s{1.0};   ///< [s], > 0
    double yaw_rad{0.0};      ///< 3-D: the yaw reference reached at to_m [rad] (planar: 0)
  };
  std::int64_t step{0};          ///< the step from which the tool flies it
  double t_s{0.0};               ///< simulation time of that step [s]
  std::uint64_t command_id{0};   ///< the trajectory command that set it (0: the scenario's waypoints)
  V start_m{V::Zero()};          ///< where the first segment starts (the hold point when there is none), W [m]
  double start_yaw_rad{0.0};     ///< 3-D: the yaw reference held at start_m [rad]
  std::vector<Segment> segments;  ///< in time order, past ones included (at most wire::kMaxPlanSegments)

  /// The path the scene draws: start_m, then each segment's end.
  std::vector<V> path_m() const {
    std::vector<V> p{start_m};
    for (const Segment& s : segments) p.push_back(s.to_m);
    return p;
  }
};

using ToolPlan = ToolPlanT<Vec2>;
using ToolPlan3 = ToolPlanT<Vec3>;

namespace detail {
/// The newest wire::kMaxPlanSegments segments of `segs` (a longer plan's oldest ones are left out: the path then
/// starts where the first one kept does).
template <class V, class Seg>
std::size_t first_kept(const std::vector<Seg>& segs) {
  return segs.size() > wire::kMaxPlanSegments ? segs.size() - wire::kMaxPlanSegments : 0;
}
}  // namespace detail

/// The planar tool's plan `plan` (its Trajectory) from step `step` at t_s, set by command `command_id`.
inline ToolPlan plan_of(const Trajectory& plan, std::int64_t step, double t_s, std::uint64_t command_id) {
  ToolPlan out{step, t_s, command_id, plan.final_point_m(), 0.0, {}};
  const auto& segs = plan.segments();
  const std::size_t first = detail::first_kept<Vec2>(segs);
  if (first < segs.size()) out.start_m = segs[first].from_m;
  for (std::size_t i = first; i < segs.size(); ++i) out.segments.push_back({segs[i].to_m, segs[i].t0_s, segs[i].duration_s, 0.0});
  return out;
}

/// The 3-D tool's plan (its Plan3: path and yaw reference); each segment's yaw is the reference at its end.
inline ToolPlan3 plan_of(const Plan3& plan, std::int64_t step, double t_s, std::uint64_t command_id) {
  ToolPlan3 out{step, t_s, command_id, plan.final_point_m(), plan.final_yaw_rad(), {}};
  const auto& segs = plan.segments();
  const std::size_t first = detail::first_kept<Vec3>(segs);
  if (first < segs.size()) {
    out.start_m = segs[first].from_m;
    out.start_yaw_rad = plan.yaw_at(segs[first].t0_s);
  }
  for (std::size_t i = first; i < segs.size(); ++i)
    out.segments.push_back({segs[i].to_m, segs[i].t0_s, segs[i].duration_s,
                            plan.yaw_at(segs[i].t0_s + segs[i].duration_s)});
  return out;
}

}  // namespace tandem::core
