#pragma once
/// @file stream_alarms.hpp
/// Real time: the ground station's alarms on its input streams (docs/ARCHITECTURE.md, "Faults in real time").
/// A stream whose newest step is more than the stale margin behind the newest step of any stream, or whose
/// writer is lost, raises `ALARM at step K: no CableState from tandem-cable-sim since step N; the tool flies on
/// its catenary estimate`; the alarm clears once the stream is back. Relative to the other streams, not to a
/// clock, so a late ground station or transport raises nothing. Pure: no DDS, no threads, no clock.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tandem/ground_station/step_assembly.hpp"

namespace tandem::ground_station {

/// Whether the participant writing a stream is lost, and how ("lease expired").
struct StreamLoss {
  bool lost{false};
  std::string detail;
};

struct Alarm {
  Stream stream;
  std::int64_t raised_at_step;
  std::string detail;  ///< "no CableState from tandem-cable-sim since step 2011; the tool flies on ..."
  std::optional<std::int64_t> cleared_at_step;
};

/// One alarm raised or cleared by StreamAlarms::update(), with the line the operator is told.
struct AlarmChange {
  bool raised{false};
  std::int64_t step{0};
  Stream stream{kBaseState};
  std::string text;  ///< "ALARM at step 2062: no ..." or "alarm cleared at step 2100: CableState from ... again"
};

class StreamAlarms {
 public:
  /// stale_steps: a stream this many steps behind the newest (margin_steps(stale_after_s, T)) has stopped.
  /// spatial: a dimension: 3 run, whose streams are named by their 3-D types ("CableState3 from ..."; the first
  /// four of Stream3, in the order of Stream: its base telemetry raises no alarm of its own).
  explicit StreamAlarms(std::int64_t stale_steps, bool spatial = false)
      : stale_steps_(stale_steps), name_(spatial ? &name3 : &name2) {}
  /// The alarms of D's streams, named as StreamTable<D> names them (the first kStreams, in Stream's order).
  StreamAlarms(std::int64_t stale_steps, const char* (*stream_name_of)(int))
      : stale_steps_(stale_steps), name_(stream_name_of) {}

  /// A rejoining ground station: a stream that has not arrived since counts from this step, not from -1.
  void joined_at(std::int64_t step) { joined_at_ = step; }

  /// Raises or clears each stream's alarm at step now_step (the newest step of any stream); last_step: each
  /// stream's newest step (-1: none yet); loss: each stream's writer. Returns what changed, in stream order.
  std::vector<AlarmChange> update(std::int64_t now_step, const std::array<std::int64_t, kStreams>& last_step,
                                  const std::array<StreamLoss, kStreams>& loss);

  /// Every alarm raised, in the order raised (cleared ones included).
  const std::vector<Alarm>& alarms() const { return alarms_; }
  /// summary.json "alarms": [{"stream", "participant", "raised_at_step", "raised_at_s", "detail",
  /// "cleared_at_step" (null while raised)}]; control_period_s gives raised_at_s.
  nlohmann::json to_json(double control_period_s) const;
  /// The run's error when it completed with alarms ("" without): "completed with 1 alarm(s): step K: detail"; the
  /// first three named, then "; and N more (summary.json "alarms")".
  std::string completion_error() const;

 private:
  static const char* name2(int s) { return stream_name(static_cast<Stream>(s)); }
  static const char* name3(int s) { return stream_name(static_cast<Stream3>(s)); }
  const char* name(Stream s) const { return name_(s); }

  std::int64_t stale_steps_;
  const char* (*name_)(int);
  std::int64_t joined_at_{0};
  std::vector<Alarm> alarms_;
};

}  // namespace tandem::ground_station
