#include "tandem/dds/plan_wire.hpp"

#include <cmath>

namespace tandem::dds {

namespace {

msg::Vec2 v(const core::Vec2& a) {
  msg::Vec2 m;
  m.x(a.x());
  m.y(a.y());
  return m;
}
msg::Vec3 v(const core::Vec3& a) {
  msg::Vec3 m;
  m.x(a.x());
  m.y(a.y());
  m.z(a.z());
  return m;
}
core::Vec2 v(const msg::Vec2& m) { return core::Vec2(m.x(), m.y()); }
core::Vec3 v(const msg::Vec3& m) { return core::Vec3(m.x(), m.y(), m.z()); }

/// The fields both dimensions share (the segment's yaw and the start's are the 3-D message's own).
template <class Plan, class Msg>
void head_to_msg(const Plan& in, Msg& out) {
  out.step(in.step);
  out.t_s(in.t_s);
  out.command_id(in.command_id);
  out.start_m(v(in.start_m));
}

template <class Plan, class Msg>
Plan head_from_msg(const Msg& in) {
  Plan p;
  p.step = in.step();
  p.t_s = in.t_s();
  p.command_id = in.command_id();
  p.start_m = v(in.start_m());
  return p;
}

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

void to_msg(const core::ToolPlan& in, msg::ToolPlan& out) {
  head_to_msg(in, out);
  auto& segs = out.segments();
  segs.clear();
  for (std::size_t i = 0; i < in.segments.size() && i < core::wire::kMaxPlanSegments; ++i) {
    msg::PlanSegment m;
    m.to_m(v(in.segments[i].to_m));
    m.t0_s(in.segments[i].t0_s);
    m.duration_s(in.segments[i].duration_s);
    segs.push_back(m);
  }
}

core::ToolPlan from_msg(const msg::ToolPlan& in) {
  core::ToolPlan p = head_from_msg<core::ToolPlan>(in);
  for (const msg::PlanSegment& m : in.segments()) p.segments.push_back({v(m.to_m()), m.t0_s(), m.duration_s(), 0.0});
  return p;
}

void to_msg(const core::ToolPlan3& in, msg::ToolPlan3& out) {
  head_to_msg(in, out);
  out.start_yaw_rad(in.start_yaw_rad);
  auto& segs = out.segments();
  segs.clear();
  for (std::size_t i = 0; i < in.segments.size() && i < core::wire::kMaxPlanSegments; ++i) {
    msg::PlanSegment3 m;
    m.to_m(v(in.segments[i].to_m));
    m.t0_s(in.segments[i].t0_s);
    m.duration_s(in.segments[i].duration_s);
    m.yaw_rad(in.segments[i].yaw_rad);
    segs.push_back(m);
  }
}

core::ToolPlan3 from_msg(const msg::ToolPlan3& in) {
  core::ToolPlan3 p = head_from_msg<core::ToolPlan3>(in);
  p.start_yaw_rad = in.start_yaw_rad();
  for (const msg::PlanSegment3& m : in.segments())
    p.segments.push_back({v(m.to_m()), m.t0_s(), m.duration_s(), m.yaw_rad()});
  return p;
}

std::string check(const core::ToolPlan& p, std::int64_t steps) { return check_plan(p, steps); }
std::string check(const core::ToolPlan3& p, std::int64_t steps) { return check_plan(p, steps); }

}  // namespace tandem::dds
