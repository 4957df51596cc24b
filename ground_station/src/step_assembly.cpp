#include "tandem/ground_station/step_assembly.hpp"

#include <algorithm>
#include <cmath>

namespace tandem::ground_station {

const char* stream_name(Stream s) {
  static const char* const names[] = {"VehicleState from tandem-base-uav", "VehicleState from tandem-tool-uav",
                                      "CableState from tandem-cable-sim", "ToolTelemetry from tandem-tool-uav"};
  return names[s];
}

const char* stream_participant(Stream s) {
  static const char* const names[] = {"tandem-base-uav", "tandem-tool-uav", "tandem-cable-sim", "tandem-tool-uav"};
  return names[s];
}

std::int64_t margin_steps(double duration_s, double control_period_s) {
  return std::max<std::int64_t>(1, std::llround(duration_s / control_period_s));
}

std::int64_t StepAssembler::newest() const { return *std::max_element(last_.begin(), last_.end()); }

std::vector<io::PartialRecord> StepAssembler::release(bool finished) {
  const std::int64_t n = p_.steps;
  // Real time: a step may be released incomplete once every stream has moved this far past it.
  const std::int64_t settled = finished ? n : newest() - p_.settle_steps;
  std::vector<io::PartialRecord> ready;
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
    const io::PartialRecord& r = ready.back();
    if (r.telemetry && r.telemetry->cable_estimated) ++estimated_;
    if (r.tool) latest_t_s_ = r.tool->t_s;
    ++next_;
  }
  return ready;
}

std::string StepAssembler::missing_for(std::int64_t step) const {
  auto it = held_.find(step);
  const io::PartialRecord empty;
  const io::PartialRecord& r = it == held_.end() ? empty : it->second;
  const bool have[kStreams] = {r.base.has_value(), r.tool.has_value(), r.cable.has_value(), r.telemetry.has_value()};
  std::string s;
  for (int st = 0; st < kStreams; ++st)
    if (!have[st]) s += (s.empty() ? "" : ", ") + std::string(stream_name(static_cast<Stream>(st)));
  return s;
}

}  // namespace tandem::ground_station
