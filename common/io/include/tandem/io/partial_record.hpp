#pragma once
/// @file partial_record.hpp
/// One step of a run as far as its samples arrived, in either dimension: what the ground station's step assembly
/// releases and the recorder (recorder.hpp) and the live channels (live_channels.hpp) take.
#include <cstdint>
#include <optional>

#include "tandem/core/dimension.hpp"

namespace tandem::io {

/// The parts of one step of a run of dimension D (core::Planar, core::Spatial) that arrived; all belong to the
/// same step. base_telemetry is the base's hover law (D::BaseTelemetry): a 3-D run's fifth step stream; a planar
/// run has no such topic yet, so its records leave it empty.
template <class D>
struct BasicPartialRecord {
  std::optional<typename D::VehicleSample> tool, base;
  std::optional<typename D::CableSample> cable;
  std::optional<typename D::ToolTelemetry> telemetry;
  std::optional<typename D::BaseTelemetry> base_telemetry;
  /// The step of the parts present (they share it), -1 when none is.
  std::int64_t step() const {
    return tool ? tool->step : base ? base->step : cable ? cable->step : telemetry ? telemetry->step
           : base_telemetry ? base_telemetry->step : -1;
  }
};

using PartialRecord = BasicPartialRecord<core::Planar>;
using PartialRecord3 = BasicPartialRecord<core::Spatial>;

}  // namespace tandem::io
