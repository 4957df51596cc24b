#pragma once
/// @file step_assembly.hpp
/// The ground station's step assembly: the samples of the four step streams (base state, tool state, cable
/// state, tool telemetry) are filed by step, and each step is released, in step order, as one record for the
/// run folder. Lockstep: a step is released once complete. Real time (docs/ARCHITECTURE.md, "Faults in real
/// time"): also with what arrived once every stream is the settle margin (2 x stale-after) past it, the missing
/// part's columns then empty (io::RowGaps); a step of which nothing arrived is skipped and counted in
/// steps_missing(). Pure: no DDS, no threads, no clock; the caller serialises the calls.
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "tandem/core/samples.hpp"
#include "tandem/io/recorder.hpp"

namespace tandem::ground_station {

/// One input stream of the recorder, in the order of the alarms and of missing_for().
enum Stream { kBaseState = 0, kToolState, kCableState, kTelemetry, kStreams };
/// "VehicleState from tandem-base-uav", "VehicleState from tandem-tool-uav", "CableState from tandem-cable-sim",
/// "ToolTelemetry from tandem-tool-uav".
const char* stream_name(Stream s);
/// The participant that writes the stream: "tandem-base-uav", "tandem-tool-uav" or "tandem-cable-sim".
const char* stream_participant(Stream s);

/// Whole control periods in duration_s, at least 1 (the stale and settle margins, in steps).
std::int64_t margin_steps(double duration_s, double control_period_s);

struct AssemblyParams {
  std::int64_t steps{0};         ///< steps of the run; a sample of a later step is dropped (kAhead)
  bool realtime{false};          ///< lockstep: complete steps only
  std::int64_t settle_steps{1};  ///< real time: released incomplete once every stream is this many steps past it
};

/// What became of a sample offered to the assembly.
enum class Filed {
  kStored,         ///< kept for its step
  kCompletesNext,  ///< kept, and the next step to release is now complete
  kDuplicate,      ///< its step is already released, or this stream's part of it is already held (a resend)
  kAhead,          ///< beyond the run's last step
};

class StepAssembler {
 public:
  explicit StepAssembler(const AssemblyParams& p) : p_(p) {}

  Filed file_base(const core::VehicleSample& s) { return file(kBaseState, s.step, &io::PartialRecord::base, s); }
  Filed file_tool(const core::VehicleSample& s) { return file(kToolState, s.step, &io::PartialRecord::tool, s); }
  Filed file_cable(const core::CableSample& s) { return file(kCableState, s.step, &io::PartialRecord::cable, s); }
  Filed file_telemetry(const core::ToolTelemetry& t) {
    return file(kTelemetry, t.step, &io::PartialRecord::telemetry, t);
  }

  /// The records ready now, in step order (next() advances past them): the next step once complete; in real
  /// time also every step that every stream is settle_steps past, as far as it arrived — or, once `finished`
  /// (no peer left that may send), every step up to the last one held. Steps of which nothing arrived are
  /// skipped and counted in steps_missing().
  std::vector<io::PartialRecord> release(bool finished);

  /// Continue after rows already on disk (a rejoin): the next step released is at least `step`.
  void continue_from(std::int64_t step) { next_ = std::max(next_, step); }

  std::int64_t next() const { return next_; }  ///< the next step to release = steps released or skipped
  /// Newest step seen on each stream (-1: none), ahead samples included.
  const std::array<std::int64_t, kStreams>& last_steps() const { return last_; }
  std::int64_t newest() const;  ///< the newest step of any stream, -1 before any sample
  bool holding() const { return !held_.empty(); }  ///< parts of unreleased steps are held
  std::int64_t steps_missing() const { return missing_; }
  /// Released steps whose telemetry says the tool flew on its catenary estimate (no CableState).
  std::int64_t estimated_steps() const { return estimated_; }
  /// t_s of the newest released tool state (0 before any).
  double latest_t_s() const { return latest_t_s_; }
  /// What step `step` still lacks: "VehicleState from tandem-base-uav, CableState from tandem-cable-sim".
  std::string missing_for(std::int64_t step) const;

 private:
  static bool complete(const io::PartialRecord& r) { return r.tool && r.base && r.cable && r.telemetry; }
  template <class T>
  Filed file(Stream stream, std::int64_t step, std::optional<T> io::PartialRecord::*part, const T& value);

  AssemblyParams p_;
  std::map<std::int64_t, io::PartialRecord> held_;
  std::array<std::int64_t, kStreams> last_{-1, -1, -1, -1};
  std::int64_t next_{0};
  std::int64_t missing_{0};
  std::int64_t estimated_{0};
  double latest_t_s_{0.0};
};

template <class T>
Filed StepAssembler::file(Stream stream, std::int64_t step, std::optional<T> io::PartialRecord::*part, const T& value) {
  if (step > last_[stream]) last_[stream] = step;
  if (step < next_) return Filed::kDuplicate;  // already released (a lockstep resend)
  if (step >= p_.steps) return Filed::kAhead;
  io::PartialRecord& r = held_[step];
  auto& slot = r.*part;
  if (slot) return Filed::kDuplicate;
  slot = value;
  return step == next_ && complete(r) ? Filed::kCompletesNext : Filed::kStored;
}

}  // namespace tandem::ground_station
