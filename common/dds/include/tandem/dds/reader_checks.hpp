#pragma once
/// @file reader_checks.hpp
/// What every reader of a vehicle's state shares (the stepping nodes and the ground station, planar and 3-D): the
/// verdict on a received VehicleState(3), its wire id checked against the stream before the validators of
/// validate.hpp; and, for the stepping nodes of both dimensions, the log of the first refusal of a stream.
#include <atomic>
#include <cstdint>
#include <string>

#include <spdlog/logger.h>

#include "tandem/dds/convert.hpp"
#include "tandem/dds/validate.hpp"

namespace tandem::dds {

/// The verdict on VehicleState3 `m` received on the stream of vehicle `expected`, `s` = from_msg(m): the id as it
/// came on the wire (from_msg reads any non-zero id as the tool's), then check(). A refusal writes the field and
/// its value to `why`.
inline Verdict check_received(const msg::VehicleState3& m, const core::VehicleSample3& s, core::VehicleId expected,
                              const SampleLimits& lim, std::string* why) {
  if (m.vehicle_id() != static_cast<std::uint8_t>(expected)) {
    if (why)
      *why = "VehicleState3.vehicle_id = " + std::to_string(static_cast<int>(m.vehicle_id())) + ": this stream is " +
             std::to_string(static_cast<int>(expected));
    return Verdict::kBadId;
  }
  return check(s, expected, lim, why);
}

/// The planar form: the id as it came on the wire, then check().
inline Verdict check_received(const msg::VehicleState& m, const core::VehicleSample& s, core::VehicleId expected,
                              const SampleLimits& lim, std::string* why = nullptr) {
  if (m.vehicle_id() != static_cast<std::uint8_t>(expected)) {
    if (why)
      *why = "VehicleState.vehicle_id = " + std::to_string(static_cast<int>(m.vehicle_id())) + ": this stream is " +
             std::to_string(static_cast<int>(expected));
    return Verdict::kBadId;
  }
  return check(s, expected, lim, why);
}

/// A stream's refusals: the first is logged with its reason (a warning, once: a peer sending bad samples would
/// otherwise flood the log from a DDS thread); all are counted by the shell (DropCounts) and reported at the end.
/// Thread-safe.
class FirstRefusal {
 public:
  explicit FirstRefusal(std::string stream) : stream_(std::move(stream)) {}
  /// After a verdict v with its reason why (from a reader callback).
  void note(Verdict v, const std::string& why, spdlog::logger& log) {
    if (v == Verdict::kOk || logged_.exchange(true)) return;
    log.warn("{} refused ({}): {}; further refusals are counted", stream_, to_string(v), why);
  }

 private:
  std::string stream_;
  std::atomic<bool> logged_{false};
};

}  // namespace tandem::dds
