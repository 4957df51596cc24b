#include "tandem/dds/validate.hpp"

#include <cmath>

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

// The rules are core's, one function per command kind, which the logic's apply() calls too.
std::string check(const core::TrajectoryCommand& c, const SampleLimits& lim) {
  return core::check_command(c, lim.period_s);
}

std::string check(const core::DisturbanceCommand& c, const SampleLimits& lim) {
  return core::check_command(c, lim.commands);
}

}  // namespace tandem::dds
