#pragma once
/// @file validate.hpp
/// Validation of network input (house style, error layer 2): every sample is checked for finiteness,
/// ranges, identity and time stamp before it can reach the logic; a bad one is dropped and counted, never
/// thrown on a DDS thread. Pure functions on core types (testable, fuzzable without DDS).
#include <cstdint>
#include <string>

#include "tandem/core/limits.hpp"
#include "tandem/core/plan3.hpp"
#include "tandem/core/samples.hpp"
#include "tandem/core/samples3d.hpp"
#include "tandem/core/scenario.hpp"

namespace tandem::dds {

enum class Verdict {
  kOk,
  kNonFinite,   ///< NaN or Inf in a field
  kOutOfRange,  ///< finite but beyond a physical bound
  kBadTime,     ///< negative step, or t_s != step * period
  kBadId,       ///< wrong vehicle id for the stream
};
const char* to_string(Verdict v);

/// What received samples are checked against: the states' ranges are core's (core::StateLimits, the rule the
/// in-process runners apply to every step too), the time stamps the run's period, the commands the scenario's.
struct SampleLimits : core::StateLimits {
  double period_s{0.001};
  core::CommandLimits commands{};  ///< what received commands are checked against (the scenario's)
};

/// The limits of a run of scenario `s` (its control period, its command limits).
SampleLimits sample_limits(const core::Scenario& s);

/// Planar samples: the id, then core::check_state's finiteness, the time stamp, core::check_state's ranges. A refusal
/// writes to `why` (when not null) the field as the IDL names it and its value ("VehicleState.v_mps.x = 3001: beyond
/// +-1000").
Verdict check(const core::VehicleSample& s, core::VehicleId expected, const SampleLimits& lim,
              std::string* why = nullptr);
Verdict check(const core::CableSample& s, const SampleLimits& lim, std::string* why = nullptr);
Verdict check(const core::ToolTelemetry& s, const SampleLimits& lim);

/// 3-D samples, by the planar rules (finite, time stamp, ranges; the cable's node count within the IDL's bound)
/// and the attitude a unit quaternion within lim.unit_quaternion_tolerance (core::check_state). A refusal writes to `why` (when not
/// null) the field as the IDL names it and its value ("VehicleState3.p_m.z = nan: not finite").
Verdict check(const core::VehicleSample3& s, core::VehicleId expected, const SampleLimits& lim,
              std::string* why = nullptr);
Verdict check(const core::CableSample3& s, const SampleLimits& lim, std::string* why = nullptr);
Verdict check(const core::ToolTelemetry3& s, const SampleLimits& lim, std::string* why = nullptr);
Verdict check(const core::BaseTelemetry3& s, const SampleLimits& lim, std::string* why = nullptr);

/// Commands are not dropped silently: a problem comes back as a reason for the refusal ("" = fine).
/// The rules are core's (tandem/core/limits.hpp), the same as for the scenario file and the operator's
/// lines, so a command is refused the same way wherever it comes from.
std::string check(const core::TrajectoryCommand& c, const SampleLimits& lim);
std::string check(const core::TrajectoryCommand3& c, const SampleLimits& lim);
std::string check(const core::DisturbanceCommand& c, const SampleLimits& lim);

/// What the validators and the step bookkeeping dropped, per node.
struct DropCounts {
  std::uint64_t non_finite{0}, out_of_range{0}, bad_time{0}, bad_id{0};
  std::uint64_t stale{0};      ///< lockstep: of a step already used (a late resend): ignored, not an error
  std::uint64_t ahead{0};      ///< too far ahead of the step being waited for
  std::uint64_t out_of_order{0};  ///< real time: older than the latest sample held
  std::uint64_t duplicate{0};  ///< same step seen before (resends): ignored, not an error
  void count(Verdict v);
  /// Samples refused (duplicates and stale ones are ignored, not refused).
  std::uint64_t dropped() const { return non_finite + out_of_range + bad_time + bad_id + ahead + out_of_order; }
};

}  // namespace tandem::dds
