#include "tandem/dds/validate.hpp"

#include <charconv>
#include <cmath>
#include <string>
#include <vector>

#include "tandem/core/sim_clock.hpp"
#include "tandem/dds/convert.hpp"

namespace tandem::dds {

// The core's bounds are generated from the IDL's constants by CMake; fastddsgen read the same file. Both
// readings must agree.
static_assert(core::wire::kMaxCableNodes == msg::MAX_CABLE_NODES, "MAX_CABLE_NODES read differently");
static_assert(core::wire::kMaxWaypoints == msg::MAX_WAYPOINTS, "MAX_WAYPOINTS read differently");
static_assert(core::wire::kMaxReasonChars == msg::MAX_REASON_CHARS, "MAX_REASON_CHARS read differently");
static_assert(core::wire::kMaxRunIdChars == msg::MAX_RUN_ID_CHARS, "MAX_RUN_ID_CHARS read differently");
static_assert(core::wire::kMaxHashChars == msg::MAX_HASH_CHARS, "MAX_HASH_CHARS read differently");
static_assert(core::wire::kMaxModeChars == msg::MAX_MODE_CHARS, "MAX_MODE_CHARS read differently");
static_assert(core::wire::kMaxControllerChars == msg::MAX_CONTROLLER_CHARS, "MAX_CONTROLLER_CHARS read differently");
static_assert(core::wire::kMaxMessageChars == msg::MAX_MESSAGE_CHARS, "MAX_MESSAGE_CHARS read differently");
static_assert(static_cast<std::size_t>(core::limits::kMaxCableSegments) + 1 == core::wire::kMaxCableNodes,
              "the core's segment limit must be what CableState carries");

SampleLimits sample_limits(const core::Scenario& s) {
  SampleLimits l;
  l.period_s = s.control_period_s;
  l.commands = core::command_limits(s);
  return l;
}

namespace {

bool finite(const core::Vec2& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }
bool within(const core::Vec2& v, double lim) { return std::abs(v.x()) <= lim && std::abs(v.y()) <= lim; }

Verdict check_time(std::int64_t step, double t_s, const SampleLimits& lim) {
  if (step < 0) return Verdict::kBadTime;
  if (!std::isfinite(t_s)) return Verdict::kNonFinite;
  const double expected = core::SimClock{lim.period_s}.t_of(step);
  if (std::abs(t_s - expected) > 1e-9 * (1.0 + std::abs(expected))) return Verdict::kBadTime;
  return Verdict::kOk;
}

}  // namespace

const char* to_string(Verdict v) {
  switch (v) {
    case Verdict::kOk: return "ok";
    case Verdict::kNonFinite: return "non-finite";
    case Verdict::kOutOfRange: return "out of range";
    case Verdict::kBadTime: return "bad time stamp";
    case Verdict::kBadId: return "wrong vehicle id";
  }
  return "?";
}

void DropCounts::count(Verdict v) {
  switch (v) {
    case Verdict::kOk: break;
    case Verdict::kNonFinite: ++non_finite; break;
    case Verdict::kOutOfRange: ++out_of_range; break;
    case Verdict::kBadTime: ++bad_time; break;
    case Verdict::kBadId: ++bad_id; break;
  }
}

Verdict check(const core::VehicleSample& s, core::VehicleId expected, const SampleLimits& lim) {
  if (s.vehicle != expected) return Verdict::kBadId;
  if (!finite(s.p_m) || !finite(s.v_mps) || !std::isfinite(s.beta_rad) || !std::isfinite(s.omega_radps))
    return Verdict::kNonFinite;
  if (const Verdict t = check_time(s.step, s.t_s, lim); t != Verdict::kOk) return t;
  if (!within(s.p_m, lim.max_abs_position_m) || !within(s.v_mps, lim.max_abs_velocity_mps) ||
      std::abs(s.beta_rad) > lim.max_abs_angle_rad || std::abs(s.omega_radps) > lim.max_abs_rate_radps)
    return Verdict::kOutOfRange;
  return Verdict::kOk;
}

Verdict check(const core::CableSample& s, const SampleLimits& lim) {
  if (!finite(s.force_on_base_n) || !finite(s.force_on_tool_n)) return Verdict::kNonFinite;
  for (const auto& n : s.nodes_m)
    if (!finite(n)) return Verdict::kNonFinite;
  if (const Verdict t = check_time(s.step, s.t_s, lim); t != Verdict::kOk) return t;
  if (!within(s.force_on_base_n, lim.max_abs_force_n) || !within(s.force_on_tool_n, lim.max_abs_force_n) ||
      s.nodes_m.size() > lim.max_cable_nodes)
    return Verdict::kOutOfRange;
  for (const auto& n : s.nodes_m)
    if (!within(n, lim.max_abs_position_m)) return Verdict::kOutOfRange;
  return Verdict::kOk;
}

Verdict check(const core::ToolTelemetry& s, const SampleLimits& lim) {
  // Telemetry is recorded, not fed to physics: non-finite estimates are worth recording (and are counted by
  // the metrics), so only the identity and the time stamp are checked.
  return check_time(s.step, s.t_s, lim);
}

// ---- 3-D samples: the planar rules, each refusal naming its field ----

namespace {

// The shortest text that reads back as x.
std::string num(double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

Verdict refuse(Verdict v, std::string* why, const std::string& text) {
  if (why) *why = text;
  return v;
}

/// A Vec3 field of a 3-D sample, named as the IDL writes it ("VehicleState3.p_m"), and its bound.
struct Field3 {
  std::string name;
  const core::Vec3* value;
  double limit;
};

constexpr const char* kAxis[] = {"x", "y", "z"};

Verdict check_finite(const std::vector<Field3>& fields, std::string* why) {
  for (const Field3& f : fields)
    for (int i = 0; i < 3; ++i)
      if (!std::isfinite((*f.value)[i]))
        return refuse(Verdict::kNonFinite, why, f.name + "." + kAxis[i] + " = " + num((*f.value)[i]) + ": not finite");
  return Verdict::kOk;
}

Verdict check_range(const std::vector<Field3>& fields, std::string* why) {
  for (const Field3& f : fields)
    for (int i = 0; i < 3; ++i)
      if (std::abs((*f.value)[i]) > f.limit)
        return refuse(Verdict::kOutOfRange, why,
                      f.name + "." + kAxis[i] + " = " + num((*f.value)[i]) + ": beyond +-" + num(f.limit));
  return Verdict::kOk;
}

Verdict check_time3(const char* type, std::int64_t step, double t_s, const SampleLimits& lim, std::string* why) {
  switch (check_time(step, t_s, lim)) {
    case Verdict::kOk: return Verdict::kOk;
    case Verdict::kNonFinite:
      return refuse(Verdict::kNonFinite, why, std::string(type) + ".t_s = " + num(t_s) + ": not finite");
    default:
      if (step < 0)
        return refuse(Verdict::kBadTime, why, std::string(type) + ".step = " + std::to_string(step) + ": must be >= 0");
      return refuse(Verdict::kBadTime, why,
                    std::string(type) + ".t_s = " + num(t_s) + ": step " + std::to_string(step) + " is at " +
                        num(core::SimClock{lim.period_s}.t_of(step)) + " s");
  }
}

/// Finite fields first, then the time stamp, then the ranges: the planar checks' order.
Verdict check_fields(const char* type, std::int64_t step, double t_s, const std::vector<Field3>& fields,
                     const SampleLimits& lim, std::string* why) {
  if (const Verdict f = check_finite(fields, why); f != Verdict::kOk) return f;
  if (const Verdict t = check_time3(type, step, t_s, lim, why); t != Verdict::kOk) return t;
  return check_range(fields, why);
}

}  // namespace

Verdict check(const core::VehicleSample3& s, core::VehicleId expected, const SampleLimits& lim, std::string* why) {
  if (s.vehicle != expected)
    return refuse(Verdict::kBadId, why,
                  "VehicleState3.vehicle_id = " + std::to_string(static_cast<int>(s.vehicle)) + ": this stream is " +
                      std::to_string(static_cast<int>(expected)));
  const Eigen::Vector4d q = s.q_wb.coeffs();
  static constexpr const char* kQ[] = {"x", "y", "z", "w"};  // Eigen's coefficient order
  for (int i = 0; i < 4; ++i)
    if (!std::isfinite(q[i]))
      return refuse(Verdict::kNonFinite, why, std::string("VehicleState3.q_wb.") + kQ[i] + " = " + num(q[i]) + ": not finite");
  const std::vector<Field3> fields{{"VehicleState3.p_m", &s.p_m, lim.max_abs_position_m},
                                   {"VehicleState3.v_mps", &s.v_mps, lim.max_abs_velocity_mps},
                                   {"VehicleState3.omega_radps", &s.omega_radps, lim.max_abs_rate_radps}};
  if (const Verdict v = check_fields("VehicleState3", s.step, s.t_s, fields, lim, why); v != Verdict::kOk) return v;
  if (const double norm = q.norm(); !(std::abs(norm - 1.0) <= lim.unit_quaternion_tolerance))
    return refuse(Verdict::kOutOfRange, why,
                  "VehicleState3.q_wb: |q| = " + num(norm) + ": not a unit quaternion (tolerance " +
                      num(lim.unit_quaternion_tolerance) + ")");
  return Verdict::kOk;
}

Verdict check(const core::CableSample3& s, const SampleLimits& lim, std::string* why) {
  if (s.nodes_m.size() > lim.max_cable_nodes)
    return refuse(Verdict::kOutOfRange, why,
                  "CableState3.nodes_m: " + std::to_string(s.nodes_m.size()) + " nodes: at most " +
                      std::to_string(lim.max_cable_nodes));
  std::vector<Field3> fields{{"CableState3.force_on_base_n", &s.force_on_base_n, lim.max_abs_force_n},
                             {"CableState3.force_on_tool_n", &s.force_on_tool_n, lim.max_abs_force_n}};
  for (std::size_t i = 0; i < s.nodes_m.size(); ++i)
    fields.push_back({"CableState3.nodes_m[" + std::to_string(i) + "]", &s.nodes_m[i], lim.max_abs_position_m});
  return check_fields("CableState3", s.step, s.t_s, fields, lim, why);
}

Verdict check(const core::ToolTelemetry3& s, const SampleLimits& lim, std::string* why) {
  // Recorded, not fed to physics (as the planar telemetry): the time stamp only.
  return check_time3("ToolTelemetry3", s.step, s.t_s, lim, why);
}

Verdict check(const core::BaseTelemetry3& s, const SampleLimits& lim, std::string* why) {
  return check_time3("BaseTelemetry3", s.step, s.t_s, lim, why);
}

// The rules are core's, one function per command kind, which the logic's apply() calls too.
std::string check(const core::TrajectoryCommand& c, const SampleLimits& lim) {
  return core::check_command(c, lim.period_s);
}

std::string check(const core::DisturbanceCommand& c, const SampleLimits& lim) {
  return core::check_command(c, lim.commands);
}

}  // namespace tandem::dds
