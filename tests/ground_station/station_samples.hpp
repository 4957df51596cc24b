#pragma once
// Samples of one step for the station logic's tests: every value exactly representable; segments 2 (3 nodes).
#include <cstdint>

#include "tandem/core/samples.hpp"
#include "tandem/io/recorder.hpp"

namespace tandem::ground_station::test {

inline core::StepRecord step_samples(std::int64_t k, double err_x_m = 0.0, double control_period_s = 0.001) {
  const double t = static_cast<double>(k) * control_period_s;
  core::StepRecord r;
  r.tool.step = r.base.step = r.cable.step = r.telemetry.step = k;
  r.tool.t_s = r.base.t_s = r.cable.t_s = r.telemetry.t_s = t;
  r.tool.vehicle = core::VehicleId::kTool;
  r.tool.p_m = core::Vec2(1.0, 2.0);
  r.base.vehicle = core::VehicleId::kBase;
  r.base.p_m = core::Vec2(-7.0, 0.5);
  r.cable.force_on_base_n = core::Vec2(10.5, -20.25);
  r.cable.force_on_tool_n = core::Vec2(-11.5, 21.75);
  r.cable.nodes_m = {core::Vec2(-7.0, 0.5), core::Vec2(-3.0, -1.0), core::Vec2(1.0, 2.0)};
  r.telemetry.p_desired_m = r.tool.p_m + core::Vec2(err_x_m, 0.0);
  r.telemetry.thrust_n = 39.25;
  r.telemetry.base_position_used_m = r.base.p_m;
  r.telemetry.base_sample_step = k;
  return r;
}

}  // namespace tandem::ground_station::test
