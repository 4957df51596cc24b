#include "tandem/ground_station/step_assembly.hpp"

#include <cmath>
#include <utility>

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

const char* stream_name(Stream3 s) {
  static const char* const names[] = {"VehicleState3 from tandem-base-uav", "VehicleState3 from tandem-tool-uav",
                                      "CableState3 from tandem-cable-sim", "ToolTelemetry3 from tandem-tool-uav",
                                      "BaseTelemetry3 from tandem-base-uav"};
  return names[s];
}

std::int64_t margin_steps(double duration_s, double control_period_s) {
  return std::max<std::int64_t>(1, std::llround(duration_s / control_period_s));
}

core::StepRecord3 record_of(PartialRecord3&& r, bool dynamic_base) {
  return core::record_of(*r.tool, *r.base, std::move(*r.cable), *r.telemetry, *r.base_telemetry, dynamic_base);
}

}  // namespace tandem::ground_station
