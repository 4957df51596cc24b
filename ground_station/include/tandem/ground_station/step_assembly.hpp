#pragma once
/// @file step_assembly.hpp
/// The ground station's step assembly: the samples of the step streams are filed by step, and each step is
/// released, in step order, as one record for the run folder: one assembly over the dimension D, StepAssemblerT<D>
/// of io::BasicPartialRecord<D>, with one streams table (StreamTable<D>, RecordStreams). A planar run has four
/// streams (base state, tool state, cable state, tool telemetry: StepAssembler); a dimension: 3 run five (the 3-D
/// ones and the base's telemetry: StepAssembler3). Lockstep: a step is released once complete. Real time (both
/// dimensions; docs/ARCHITECTURE.md, "Faults in real time"): also with what
/// arrived once every stream is the settle margin (2 x stale-after) past it, the missing part's columns then
/// empty (io::RowGaps); a step of which nothing arrived is skipped and counted in steps_missing(). Pure: no DDS,
/// no threads, no clock; the caller serialises the calls.
#include <algorithm>
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "tandem/core/samples.hpp"
#include "tandem/core/samples3d.hpp"
#include "tandem/io/recorder.hpp"

namespace tandem::ground_station {

/// One input stream of the planar recorder, in the order of the alarms and of missing_for().
enum Stream { kBaseState = 0, kToolState, kCableState, kTelemetry, kStreams };
/// "VehicleState from tandem-base-uav", "VehicleState from tandem-tool-uav", "CableState from tandem-cable-sim",
/// "ToolTelemetry from tandem-tool-uav".
const char* stream_name(Stream s);
/// The participant that writes the stream: "tandem-base-uav", "tandem-tool-uav" or "tandem-cable-sim".
const char* stream_participant(Stream s);

/// One input stream of the 3-D recorder, in the order of missing_for().
enum Stream3 { kBaseState3 = 0, kToolState3, kCableState3, kToolTelemetry3, kBaseTelemetry3, kStreams3 };
/// "VehicleState3 from tandem-base-uav", ..., "BaseTelemetry3 from tandem-base-uav".
const char* stream_name(Stream3 s);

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

/// The parts of one step of a dimension: 3 run that arrived so far (the five 3-D step topics; io::PartialRecord3).
using io::PartialRecord3;

/// The record of a complete 3-D step (core::record_of of its five samples; its cable's nodes move).
/// Precondition: every part present.
core::StepRecord3 record_of(PartialRecord3&& r, bool dynamic_base);

/// The step streams of dimension D, one table for both (Stream's order; D's base telemetry, where D's wire has that
/// stream, the fifth): how many, their IDL types' names, their writers. A planar run has no base telemetry topic yet.
template <class D>
struct StreamTable;

template <>
struct StreamTable<core::Planar> {
  static constexpr int kCount = kStreams;
  static const char* name(int s) { return stream_name(static_cast<Stream>(s)); }
};

template <>
struct StreamTable<core::Spatial> {
  static constexpr int kCount = kStreams3;
  static const char* name(int s) { return stream_name(static_cast<Stream3>(s)); }
};

/// What the assembly knows of the step records it files: their streams, which parts are held, and what a released
/// record tells (the tool's time, whether the tool flew on its catenary estimate). One over D.
template <class Record>
struct RecordStreams;

template <class D>
struct RecordStreams<io::BasicPartialRecord<D>> {
  using Record = io::BasicPartialRecord<D>;
  static constexpr int kCount = StreamTable<D>::kCount;
  static std::array<bool, kCount> have(const Record& r) {
    std::array<bool, kCount> h{r.base.has_value(), r.tool.has_value(), r.cable.has_value(), r.telemetry.has_value()};
    if constexpr (kCount > kStreams) h[kStreams] = r.base_telemetry.has_value();
    return h;
  }
  static const char* name(int s) { return StreamTable<D>::name(s); }
  static bool estimated(const Record& r) { return r.telemetry && r.telemetry->cable_estimated; }
  static const std::optional<typename D::VehicleSample>& tool(const Record& r) { return r.tool; }
};

/// What the run thread reads of either assembly (the step to release next and the counts of the summary).
class StepProgress {
 public:
  virtual ~StepProgress() = default;
  std::int64_t next() const { return next_; }  ///< the next step to release = steps released or skipped
  std::int64_t newest() const { return newest_; }  ///< the newest step of any stream, -1 before any sample
  std::int64_t steps_missing() const { return missing_; }
  /// Released steps whose telemetry says the tool flew on its catenary estimate (no CableState).
  std::int64_t estimated_steps() const { return estimated_; }
  /// t_s of the newest released tool state (0 before any).
  double latest_t_s() const { return latest_t_s_; }
  /// Continue after rows already on disk (a rejoin): the next step released is at least `step`.
  void continue_from(std::int64_t step) { next_ = std::max(next_, step); }
  virtual bool holding() const = 0;  ///< parts of unreleased steps are held
  /// What step `step` still lacks: "VehicleState from tandem-base-uav, CableState from tandem-cable-sim".
  virtual std::string missing_for(std::int64_t step) const = 0;

 protected:
  std::int64_t next_{0};
  std::int64_t newest_{-1};
  std::int64_t missing_{0};
  std::int64_t estimated_{0};
  double latest_t_s_{0.0};
};

/// The assembly of the step records of type Record (io::PartialRecord or PartialRecord3).
template <class Record>
class BasicStepAssembler : public StepProgress {
 public:
  using Streams = RecordStreams<Record>;
  static constexpr int kCount = Streams::kCount;

  explicit BasicStepAssembler(const AssemblyParams& p) : p_(p) { last_.fill(-1); }

  /// The records ready now, in step order (next() advances past them): the next step once complete; in real
  /// time also every step that every stream is settle_steps past, as far as it arrived — or, once `finished`
  /// (no peer left that may send), every step up to the last one held. Steps of which nothing arrived are
  /// skipped and counted in steps_missing().
  std::vector<Record> release(bool finished);

  /// Newest step seen on each stream (-1: none), ahead samples included.
  const std::array<std::int64_t, kCount>& last_steps() const { return last_; }
  bool holding() const override { return !held_.empty(); }
  std::string missing_for(std::int64_t step) const override;

 protected:
  /// Files the sample `value` of stream `stream` at `step` as the record's `part`.
  template <class T>
  Filed file(int stream, std::int64_t step, std::optional<T> Record::*part, const T& value);

 private:
  static bool complete(const Record& r) {
    const auto h = Streams::have(r);
    return std::all_of(h.begin(), h.end(), [](bool b) { return b; });
  }

  AssemblyParams p_;
  std::map<std::int64_t, Record> held_;
  std::array<std::int64_t, kCount> last_{};
};

/// The assembly of a run of dimension D: its streams filed by part (StreamTable<D>'s order).
template <class D>
class StepAssemblerT : public BasicStepAssembler<io::BasicPartialRecord<D>> {
 public:
  using Record = io::BasicPartialRecord<D>;
  using BasicStepAssembler<Record>::BasicStepAssembler;
  Filed file_base(const typename D::VehicleSample& s) { return this->file(kBaseState, s.step, &Record::base, s); }
  Filed file_tool(const typename D::VehicleSample& s) { return this->file(kToolState, s.step, &Record::tool, s); }
  Filed file_cable(const typename D::CableSample& s) { return this->file(kCableState, s.step, &Record::cable, s); }
  Filed file_telemetry(const typename D::ToolTelemetry& t) {
    return this->file(kTelemetry, t.step, &Record::telemetry, t);
  }
  /// Where D has the base's telemetry stream (3-D).
  Filed file_base_telemetry(const typename D::BaseTelemetry& t)
    requires(StreamTable<D>::kCount > kStreams)
  {
    return this->file(kStreams, t.step, &Record::base_telemetry, t);
  }
};

/// The planar run's assembly (four streams).
using StepAssembler = StepAssemblerT<core::Planar>;
/// A dimension: 3 run's assembly (five streams).
using StepAssembler3 = StepAssemblerT<core::Spatial>;

template <class Record>
template <class T>
Filed BasicStepAssembler<Record>::file(int stream, std::int64_t step, std::optional<T> Record::*part, const T& value) {
  auto& last = last_[static_cast<std::size_t>(stream)];
  if (step > last) last = step;
  if (step > newest_) newest_ = step;
  if (step < next_) return Filed::kDuplicate;  // already released (a lockstep resend)
  if (step >= p_.steps) return Filed::kAhead;
  Record& r = held_[step];
  auto& slot = r.*part;
  if (slot) return Filed::kDuplicate;
  slot = value;
  return step == next_ && complete(r) ? Filed::kCompletesNext : Filed::kStored;
}

template <class Record>
std::vector<Record> BasicStepAssembler<Record>::release(bool finished) {
  const std::int64_t n = p_.steps;
  // Real time: a step may be released incomplete once every stream has moved this far past it.
  const std::int64_t settled = finished ? n : newest() - p_.settle_steps;
  std::vector<Record> ready;
  while (next_ < n) {
    auto it = held_.find(next_);
    const bool whole = it != held_.end() && complete(it->second);
    if (!whole && !(p_.realtime && next_ < settled)) break;
    if (it == held_.end()) {
      // Nothing at all of this step (the ground station was not there): skip to the next step held.
      const auto later = held_.lower_bound(next_);
      const std::int64_t to = std::min({later == held_.end() ? settled : later->first, settled, n});
      if (to <= next_) break;
      missing_ += to - next_;
      next_ = to;
      continue;
    }
    ready.push_back(std::move(it->second));
    held_.erase(it);
    const Record& r = ready.back();
    if (Streams::estimated(r)) ++estimated_;
    if (const auto& tool = Streams::tool(r)) latest_t_s_ = tool->t_s;
    ++next_;
  }
  return ready;
}

template <class Record>
std::string BasicStepAssembler<Record>::missing_for(std::int64_t step) const {
  auto it = held_.find(step);
  const Record empty;
  const auto have = Streams::have(it == held_.end() ? empty : it->second);
  std::string s;
  for (int st = 0; st < kCount; ++st)
    if (!have[static_cast<std::size_t>(st)]) s += (s.empty() ? "" : ", ") + std::string(Streams::name(st));
  return s;
}

}  // namespace tandem::ground_station
