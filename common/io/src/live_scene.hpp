#pragma once
// The foxglove.* messages of a step (live_scene.cpp), for live_channels.cpp and live_channels3d.cpp.
#include <cstdint>
#include <string>

#include "tandem/io/live_channels.hpp"

namespace tandem::io::live::detail {

/// The JSON schema text of "namespace.Name" compiled in from common/io/schemas/ (empty if there is none).
std::string_view schema_text(std::string_view name);

/// The parts of one step that arrived (null: missing), whether they come from a PartialRecord or a StepRecord.
struct Parts {
  const core::VehicleSample* tool{nullptr};
  const core::VehicleSample* base{nullptr};
  const core::CableSample* cable{nullptr};
  const core::ToolTelemetry* telemetry{nullptr};
};

/// tandem.CableState (V = core::Vec2) or tandem.CableState3 (core::Vec3): the end forces, their norms, the status
/// and the nodes (live_channels.cpp).
template <class V>
std::string cable_json(std::int64_t step, double t_s, const V& force_on_base_n, const V& force_on_tool_n,
                       const char* status, const std::vector<V>& nodes_m);

/// foxglove.SceneUpdate of the parts present: base and tool bodies, the cable, the desired point and path.
std::string scene_json(const Parts& r, const Path* desired_path, std::uint64_t t_ns);
/// foxglove.FrameTransform world → child ("base" or "tool") at the vehicle's pose.
std::string frame_json(const core::VehicleSample& v, const char* child, std::uint64_t t_ns);

/// The same for a step of a dimension: 3 run, in its own x, y, z, the bodies turned by their attitudes.
std::string scene_json(const core::StepRecord3& r, const Path3* desired_path, std::uint64_t t_ns);
std::string frame_json(const core::VehicleSample3& v, const char* child, std::uint64_t t_ns);
/// The scene's quaternion of an attitude q_WB (a VehicleSample3's), (x, y, z, w).
Quat scene_attitude(const Eigen::Quaterniond& q_wb);

}  // namespace tandem::io::live::detail
