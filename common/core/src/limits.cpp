#include "tandem/core/limits.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>
#include <string>

#include "tandem/core/component_params.hpp"
#include "tandem/core/controller.hpp"
#include "tandem/core/plan3.hpp"
#include "tandem/core/scenario.hpp"
#include "validate_util.hpp"

namespace tandem::core {

CommandLimits command_limits(const Scenario& s) {
  // The rules' values are the same keys in both dimensions (the base's mass and mode, the cable's length, the period).
  CommandLimits l = base_uav_params(s).command_limits();
  l.dimension = s.dimension;
  return l;
}

std::string fmt_limited(double v) { return detail::fmt_value(v); }

namespace {
std::string said(const std::string& path, double v, const std::string& rule) {
  return path + " = " + fmt_limited(v) + ": " + rule;
}
}  // namespace

// ---- the states' ranges ----

namespace {

// The shortest text that reads back as x (a refused state is shown exactly, as the network validator always has).
std::string exact(double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

/// One component of a state's field, named without building a string (the name is needed only for a refusal):
/// the field ("nodes_m"), the node's index (-1: none) and the axis (-1: a scalar field).
struct FieldRef {
  const char* field;
  int node;
  int axis;
};

constexpr const char* kAxis[] = {"x", "y", "z"};

std::string name_of(const FieldRef& f) {
  std::string n = f.field;
  if (f.node >= 0) ((n += '[') += std::to_string(f.node)) += ']';
  if (f.axis >= 0) (n += ".") += kAxis[f.axis];
  return n;
}

// Visits every component in the order the network validator reports them in; `visit(field, value, limit)` returns
// true to stop. Returns true if it stopped.
template <class V, class Visit>
bool visit_vector(const char* field, int node, const V& v, double limit, Visit& visit) {
  for (int i = 0; i < v.size(); ++i)
    if (visit(FieldRef{field, node, i}, v[i], limit)) return true;
  return false;
}

template <class Visit>
void visit_values(const VehicleSample& s, const StateLimits& lim, Visit& visit) {
  visit_vector("p_m", -1, s.p_m, lim.max_abs_position_m, visit) ||
      visit_vector("v_mps", -1, s.v_mps, lim.max_abs_velocity_mps, visit) ||
      visit(FieldRef{"beta_rad", -1, -1}, s.beta_rad, lim.max_abs_angle_rad) ||
      visit(FieldRef{"omega_radps", -1, -1}, s.omega_radps, lim.max_abs_rate_radps);
}

template <class Visit>
void visit_values(const VehicleSample3& s, const StateLimits& lim, Visit& visit) {
  visit_vector("p_m", -1, s.p_m, lim.max_abs_position_m, visit) ||
      visit_vector("v_mps", -1, s.v_mps, lim.max_abs_velocity_mps, visit) ||
      visit_vector("omega_radps", -1, s.omega_radps, lim.max_abs_rate_radps, visit);
}

// CableSample and CableSample3.
template <class Cable, class Visit>
void visit_cable_values(const Cable& s, const StateLimits& lim, Visit& visit) {
  if (visit_vector("force_on_base_n", -1, s.force_on_base_n, lim.max_abs_force_n, visit) ||
      visit_vector("force_on_tool_n", -1, s.force_on_tool_n, lim.max_abs_force_n, visit))
    return;
  for (std::size_t i = 0; i < s.nodes_m.size(); ++i)
    if (visit_vector("nodes_m", static_cast<int>(i), s.nodes_m[i], lim.max_abs_position_m, visit)) return;
}
template <class Visit>
void visit_values(const CableSample& s, const StateLimits& lim, Visit& visit) { visit_cable_values(s, lim, visit); }
template <class Visit>
void visit_values(const CableSample3& s, const StateLimits& lim, Visit& visit) { visit_cable_values(s, lim, visit); }

// Finite values first, then the ranges (the order the network validator reports them in).
template <class Sample>
StateCheck check_values(const Sample& s, const StateLimits& lim) {
  StateCheck out;
  auto finite = [&out](const FieldRef& f, double x, double) {
    if (std::isfinite(x)) return false;
    out = {StateCheck::Fault::kNonFinite, name_of(f) + " = " + exact(x) + ": not finite"};
    return true;
  };
  visit_values(s, lim, finite);
  if (!out.ok()) return out;
  auto in_range = [&out](const FieldRef& f, double x, double limit) {
    if (std::abs(x) <= limit) return false;
    out = {StateCheck::Fault::kOutOfRange, name_of(f) + " = " + exact(x) + ": beyond +-" + exact(limit)};
    return true;
  };
  visit_values(s, lim, in_range);
  return out;
}

StateCheck too_many_nodes(std::size_t n, const StateLimits& lim) {
  return {StateCheck::Fault::kOutOfRange,
          "nodes_m: " + std::to_string(n) + " nodes: at most " + std::to_string(lim.max_cable_nodes)};
}

}  // namespace

StateCheck check_state(const VehicleSample& s, const StateLimits& lim) { return check_values(s, lim); }

StateCheck check_state(const CableSample& s, const StateLimits& lim) {
  StateCheck c = check_values(s, lim);
  if (c.fault != StateCheck::Fault::kNonFinite && s.nodes_m.size() > lim.max_cable_nodes)
    return too_many_nodes(s.nodes_m.size(), lim);
  return c;
}

StateCheck check_state(const VehicleSample3& s, const StateLimits& lim) {
  const Eigen::Vector4d q = s.q_wb.coeffs();
  static constexpr const char* kQ[] = {"x", "y", "z", "w"};  // Eigen's coefficient order
  for (int i = 0; i < 4; ++i)
    if (!std::isfinite(q[i]))
      return {StateCheck::Fault::kNonFinite, std::string("q_wb.") + kQ[i] + " = " + exact(q[i]) + ": not finite"};
  if (StateCheck c = check_values(s, lim); !c.ok()) return c;
  if (const double norm = q.norm(); !(std::abs(norm - 1.0) <= lim.unit_quaternion_tolerance))
    return {StateCheck::Fault::kOutOfRange, "q_wb: |q| = " + exact(norm) + ": not a unit quaternion (tolerance " +
                                                exact(lim.unit_quaternion_tolerance) + ")"};
  return {};
}

StateCheck check_state(const CableSample3& s, const StateLimits& lim) {
  // The node count first: a sequence beyond the IDL's bound is not looked into.
  if (s.nodes_m.size() > lim.max_cable_nodes) return too_many_nodes(s.nodes_m.size(), lim);
  return check_values(s, lim);
}

// ---- commands ----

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

namespace {
// One waypoint's rules in either dimension: position_m[i] finite and within kMaxAbsPositionM, then the duration.
template <class V>
std::string check_waypoint_of(const WaypointT<V>& w, const std::string& prefix, double control_period_s) {
  const char* axis[] = {"[0]", "[1]", "[2]"};
  for (int i = 0; i < V::RowsAtCompileTime; ++i) {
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

// A trajectory command's rules in either dimension; check(w, prefix) is one waypoint's.
template <class Command, class CheckWaypoint>
std::string check_trajectory_command(const Command& c, CheckWaypoint&& check) {
  if (c.command_id == 0) return "command_id = 0: must be > 0";
  if (!c.hold && c.waypoints.empty()) return "no waypoint given";
  if (c.waypoints.size() > limits::kMaxWaypoints)
    return "waypoints: " + std::to_string(c.waypoints.size()) + " given, at most " +
           std::to_string(limits::kMaxWaypoints);
  for (std::size_t i = 0; i < c.waypoints.size(); ++i) {
    const std::string why = check(c.waypoints[i], "waypoints[" + std::to_string(i) + "]");
    if (!why.empty()) return why;
  }
  return "";
}
// A yaw reference (3-D): finite, and within the states' angle bound (as scenario.tool.waypoints[i].yaw_rad).
std::string check_yaw(double yaw_rad, const std::string& key) {
  if (!std::isfinite(yaw_rad)) return said(key, yaw_rad, "must be finite");
  if (!(std::abs(yaw_rad) <= limits::kMaxAbsAngleRad))
    return said(key, yaw_rad, "|yaw| must be <= " + fmt_limited(limits::kMaxAbsAngleRad) + " rad");
  return "";
}
}  // namespace

std::string check_waypoint(const Waypoint& w, const std::string& prefix, double control_period_s) {
  return check_waypoint_of(w, prefix, control_period_s);
}

std::string check_command(const TrajectoryCommand& c, double control_period_s) {
  return check_trajectory_command(c, [&](const Waypoint& w, const std::string& prefix) {
    return check_waypoint(w, prefix, control_period_s);
  });
}

std::string check_command(const TrajectoryCommand3& c, double control_period_s) {
  return check_trajectory_command(c, [&](const CommandWaypoint3& w, const std::string& prefix) {
    std::string why = check_waypoint_of(w.waypoint, prefix, control_period_s);
    if (why.empty() && w.yaw_rad) why = check_yaw(*w.yaw_rad, prefix + ".yaw_rad");
    return why;
  });
}

std::string check_command(const DisturbanceCommand& c, const CommandLimits& lim) {
  if (c.command_id == 0) return "command_id = 0: must be > 0";
  static const char* const kAxis[] = {"disturbance.x", "disturbance.y", "disturbance.z"};
  if (lim.dimension == 3) {
    if (c.axis < 0 || c.axis > 2) return "axis = " + std::to_string(c.axis) + ": must be 0 (x), 1 (y) or 2 (z)";
  } else if (c.axis != 0 && c.axis != 1) {
    return "axis = " + std::to_string(c.axis) + ": must be 0 (x) or 1 (y) in a dimension: 2 run" +
           (c.axis == 2 ? " (2 is z, a dimension: 3 axis)" : "");
  }
  return check_disturbance(c.disturbance, kAxis[c.axis], lim);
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

namespace {
std::string fmt_point(const Vec2& p) {
  std::ostringstream os;
  os << "(" << p.x() << ", " << p.y() << ")";
  return os.str();
}
}  // namespace

std::string check_guard(const Trajectory& current, const std::vector<Waypoint>& waypoints, double t_now_s,
                        const GuardContext& g, Trajectory* appended) {
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    const Waypoint& w = waypoints[i];
    const double d = (w.p_m - g.base_m).norm();
    // Segments are straight lines: the distance to the base is largest at an end point.
    if (!(d < g.max_distance_m)) {
      std::ostringstream os;
      os << "waypoint " << i << " " << fmt_point(w.p_m) << ": distance to the base " << d << " m reaches L* = "
         << g.max_distance_m << " m";
      return os.str();
    }
  }
  Trajectory candidate = current;
  const std::size_t first_new = candidate.segments().size();
  candidate.append(waypoints, t_now_s);
  // Predicted feed-forward tilt along each new segment, with the base where it is now.
  for (std::size_t i = first_new; i < candidate.segments().size(); ++i) {
    const auto& seg = candidate.segments()[i];
    constexpr int kSamples = 64;
    for (int j = 0; j <= kSamples; ++j) {
      const double t = seg.t0_s + seg.duration_s * j / kSamples;
      const FlatOutput d = candidate.evaluate(t);
      const auto cat = solve_catenary(g.base_m, d.p_m, g.catenary);
      if (cat.status != CatenaryStatus::kOk) return "segment to " + fmt_point(seg.to_m) + ": cable taut";
      Vec2 f = g.mass_kg * d.a_mps2 - cat.force_on_tool_n;
      f.y() += g.mass_kg * g.g_mps2;
      const double tilt = commanded_tilt(f);
      if (!(std::abs(tilt) < g.max_tilt_rad)) {
        std::ostringstream os;
        os << "segment to " << fmt_point(seg.to_m) << ": commanded |beta^c| = " << std::abs(tilt)
           << " rad reaches pi/2 - delta = " << g.max_tilt_rad << " rad";
        return os.str();
      }
    }
  }
  if (appended) *appended = std::move(candidate);
  return "";
}

}  // namespace tandem::core
