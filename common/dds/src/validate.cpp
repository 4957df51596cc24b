#include "tandem/dds/validate.hpp"

#include <charconv>
#include <cmath>
#include <string>
#include <vector>

#include "tandem/core/sim_clock.hpp"
#include "tandem/dds/convert.hpp"
#include "tandem/dds/wire.hpp"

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

namespace {

Verdict refuse(Verdict v, std::string* why, const std::string& text) {
  if (why) *why = text;
  return v;
}

// core::check_state's verdict on a sample of IDL type `type`, around the time stamp's check: a non-finite field
// first, then the time stamp, then a field out of its range.
Verdict check_state_and_time(const char* type, const core::StateCheck& c, Verdict time, const std::string& time_why,
                             std::string* why) {
  if (c.fault == core::StateCheck::Fault::kNonFinite)
    return refuse(Verdict::kNonFinite, why, std::string(type) + "." + c.why);
  if (time != Verdict::kOk) return refuse(time, why, time_why);
  if (c.fault == core::StateCheck::Fault::kOutOfRange)
    return refuse(Verdict::kOutOfRange, why, std::string(type) + "." + c.why);
  return Verdict::kOk;
}

// The shortest text that reads back as x.
std::string num(double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

std::string time_reason(const char* type, std::int64_t step, double t_s, const SampleLimits& lim) {
  if (step < 0) return std::string(type) + ".step = " + std::to_string(step) + ": must be >= 0";
  if (!std::isfinite(t_s)) return std::string(type) + ".t_s = " + num(t_s) + ": not finite";
  return std::string(type) + ".t_s = " + num(t_s) + ": step " + std::to_string(step) + " is at " +
         num(core::SimClock{lim.period_s}.t_of(step)) + " s";
}

Verdict check_time3(const char* type, std::int64_t step, double t_s, const SampleLimits& lim, std::string* why) {
  const Verdict t = check_time(step, t_s, lim);
  return t == Verdict::kOk ? t : refuse(t, why, time_reason(type, step, t_s, lim));
}

// A vehicle's or the cable's sample of either dimension, the IDL type (Wire<D>'s name) leading each refusal.
template <class Sample>
Verdict check_sample(const char* type, const Sample& s, const SampleLimits& lim, std::string* why) {
  const Verdict t = check_time(s.step, s.t_s, lim);
  return check_state_and_time(type, core::check_state(s, lim), t,
                              t == Verdict::kOk ? "" : time_reason(type, s.step, s.t_s, lim), why);
}

template <class Sample>
Verdict check_vehicle(const char* type, const Sample& s, core::VehicleId expected, const SampleLimits& lim,
                      std::string* why) {
  if (s.vehicle != expected)
    return refuse(Verdict::kBadId, why,
                  std::string(type) + ".vehicle_id = " + std::to_string(static_cast<int>(s.vehicle)) +
                      ": this stream is " + std::to_string(static_cast<int>(expected)));
  return check_sample(type, s, lim, why);
}

}  // namespace

Verdict check(const core::VehicleSample& s, core::VehicleId expected, const SampleLimits& lim, std::string* why) {
  return check_vehicle(Wire<core::Planar>::kVehicleType, s, expected, lim, why);
}

Verdict check(const core::VehicleSample3& s, core::VehicleId expected, const SampleLimits& lim, std::string* why) {
  return check_vehicle(Wire<core::Spatial>::kVehicleType, s, expected, lim, why);
}

Verdict check(const core::CableSample& s, const SampleLimits& lim, std::string* why) {
  return check_sample(Wire<core::Planar>::kCableType, s, lim, why);
}

Verdict check(const core::CableSample3& s, const SampleLimits& lim, std::string* why) {
  return check_sample(Wire<core::Spatial>::kCableType, s, lim, why);
}

Verdict check(const core::ToolTelemetry& s, const SampleLimits& lim) {
  // Telemetry is recorded, not fed to physics: non-finite estimates are worth recording (and are counted by
  // the metrics), so only the identity and the time stamp are checked.
  return check_time(s.step, s.t_s, lim);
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

std::string check(const core::TrajectoryCommand3& c, const SampleLimits& lim) {
  return core::check_command(c, lim.period_s);
}

std::string check(const core::DisturbanceCommand& c, const SampleLimits& lim) {
  return core::check_command(c, lim.commands);
}

}  // namespace tandem::dds
