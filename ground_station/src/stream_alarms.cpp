#include "tandem/ground_station/stream_alarms.hpp"

#include <algorithm>

namespace tandem::ground_station {

std::vector<AlarmChange> StreamAlarms::update(std::int64_t now_step, const std::array<std::int64_t, kStreams>& last_step,
                                              const std::array<StreamLoss, kStreams>& loss) {
  std::vector<AlarmChange> changes;
  for (int i = 0; i < kStreams; ++i) {
    const auto st = static_cast<Stream>(i);
    Alarm* open = nullptr;
    for (auto& a : alarms_)
      if (a.stream == st && !a.cleared_at_step) open = &a;
    // Fresh: its newest step is within the margin of the newest step of any stream. When this process or the
    // transport is late, every stream is late together and none has stopped (all stopping at once is the
    // recorder's stall backstop). A stream that never arrived since a rejoin counts from the join.
    const std::int64_t newest = std::max(last_step[i], joined_at_);
    const bool stale = now_step - newest > stale_steps_ || loss[i].lost;
    if (stale && !open) {
      std::string detail = std::string("no ") + name(st) + " since step " + std::to_string(last_step[i]);
      if (loss[i].lost) detail += " (" + std::string(stream_participant(st)) + " lost: " + loss[i].detail + ")";
      if (st == kCableState) detail += "; the tool flies on its catenary estimate";
      alarms_.push_back({st, now_step, detail, std::nullopt});
      changes.push_back({true, now_step, st, "ALARM at step " + std::to_string(now_step) + ": " + detail});
    } else if (!stale && open) {
      open->cleared_at_step = now_step;
      changes.push_back({false, now_step, st,
                         "alarm cleared at step " + std::to_string(now_step) + ": " + name(st) + " again"});
    }
  }
  return changes;
}

nlohmann::json StreamAlarms::to_json(double control_period_s) const {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& a : alarms_) {
    out.push_back({{"stream", name(a.stream)},
                   {"participant", stream_participant(a.stream)},
                   {"raised_at_step", a.raised_at_step},
                   {"raised_at_s", static_cast<double>(a.raised_at_step) * control_period_s},
                   {"detail", a.detail},
                   {"cleared_at_step", a.cleared_at_step ? nlohmann::json(*a.cleared_at_step) : nlohmann::json(nullptr)}});
  }
  return out;
}

std::string StreamAlarms::completion_error() const {
  if (alarms_.empty()) return "";
  // The first few, then a count: the error is printed (log, RUN FAILED, stderr) and sent in RUN_STOP; every alarm
  // is in summary.json. 32 alarms written out made one 3 KB line.
  constexpr std::size_t kNamed = 3;
  std::string error = "completed with " + std::to_string(alarms_.size()) + " alarm(s): ";
  for (std::size_t i = 0; i < alarms_.size() && i < kNamed; ++i)
    error += (i ? "; " : "") + std::string("step ") + std::to_string(alarms_[i].raised_at_step) + ": " + alarms_[i].detail;
  if (alarms_.size() > kNamed)
    error += "; and " + std::to_string(alarms_.size() - kNamed) + " more (summary.json \"alarms\")";
  return error;
}

}  // namespace tandem::ground_station
