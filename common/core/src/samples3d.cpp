#include "tandem/core/samples3d.hpp"

#include <utility>

namespace tandem::core {

StepRecord3 record_of(const VehicleSample3& tool, const VehicleSample3& base, CableSample3 cable,
                      const ToolTelemetry3& telemetry, const BaseTelemetry3& base_telemetry, bool dynamic_base) {
  StepRecord3 r;
  r.step = tool.step;
  r.t_s = tool.t_s;
  r.tool = tool;
  r.base = base;
  r.telemetry = telemetry;
  if (dynamic_base) r.base_telemetry = base_telemetry;
  else r.base_telemetry = BaseTelemetry3{base_telemetry.step, base_telemetry.t_s, Actuation3{}};
  r.cable = std::move(cable);
  return r;
}

}  // namespace tandem::core
