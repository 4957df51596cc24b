#pragma once
/// @file dimension.hpp
/// The run's dimension as a type: everything above the leaf models is written once, as a template over D, and
/// the dimension is chosen once per process at start-up (app::stepping_main, sim's main). Only the leaf models
/// differ: the planar UAV of eq. 2 against the rigid body on SO(3), the paper's law against the geometric one,
/// planar against spatial samples. D names those leaf types; the code above them asks D, never `dimension == 3`.
#include "tandem/core/base_telemetry.hpp"
#include "tandem/core/plan3.hpp"
#include "tandem/core/samples.hpp"
#include "tandem/core/samples3d.hpp"
#include "tandem/core/trajectory.hpp"
#include "tandem/core/types.hpp"

namespace tandem::core {

/// The planar system of the paper (x horizontal, y up; attitude beta).
struct Planar {
  static constexpr int kDimension = 2;
  static constexpr const char* kName = "planar";
  using Vec = Vec2;
  using VehicleSample = core::VehicleSample;
  using CableSample = core::CableSample;
  using ToolTelemetry = core::ToolTelemetry;
  using BaseTelemetry = core::BaseTelemetry;  ///< the base's hover law (not on the wire yet: empty in a record)
  using StepRecord = core::StepRecord;
  using Waypoint = core::Waypoint;
  using Trajectory = core::Trajectory;
  using TrajectoryCommand = core::TrajectoryCommand;  ///< the tool's plan: a Trajectory
};

/// The spatial system (x, y horizontal, z up; attitude a unit quaternion).
struct Spatial {
  static constexpr int kDimension = 3;
  static constexpr const char* kName = "3-D";
  using Vec = Vec3;
  using VehicleSample = VehicleSample3;
  using CableSample = CableSample3;
  using ToolTelemetry = ToolTelemetry3;
  using BaseTelemetry = BaseTelemetry3;
  using StepRecord = StepRecord3;
  using Waypoint = Waypoint3;
  using Trajectory = Trajectory3;
  using TrajectoryCommand = TrajectoryCommand3;  ///< the tool's plan: a Plan3 (path and yaw reference)
};

/// Calls f(Planar{}) or f(Spatial{}) for a scenario's `dimension` (2 or 3; validate() refuses any other value):
/// the one place a process turns the run's dimension into a type.
template <class F>
decltype(auto) with_dimension(int dimension, F&& f) {
  if (dimension == Spatial::kDimension) return f(Spatial{});
  return f(Planar{});
}

}  // namespace tandem::core
