#pragma once
// The step's parts as the live channels encode them, and the foxglove.* messages of a step (live_scene.cpp), for
// live_channels.cpp (the one encoding, over the dimension) and live_channels3d.cpp (the 3-D tandem.* JSON).
#include <cstdint>
#include <string>
#include <vector>

#include "tandem/core/dimension.hpp"

#include "tandem/io/live_channels.hpp"

namespace tandem::io::live::detail {

/// The JSON schema text of "namespace.Name" compiled in from common/io/schemas/ (empty if there is none).
std::string_view schema_text(std::string_view name);

/// The parts of one step of dimension D that arrived (null: missing), whether they come from a partial record or a
/// whole one; t_s: the step's time (the messages' stamps), step: the step. A 3-D run's tandem.* messages carry
/// these; a planar run's each part's own (the same values: all parts belong to the step).
template <class D>
struct Parts {
  const typename D::VehicleSample* tool{nullptr};
  const typename D::VehicleSample* base{nullptr};
  const typename D::CableSample* cable{nullptr};
  const typename D::ToolTelemetry* telemetry{nullptr};
  std::int64_t step{0};
  double t_s{0.0};
};

/// The tandem.* messages of a step's parts: ToolState and ToolTelemetry (tool and telemetry present), BaseState
/// (base), CableState (cable), in their planar (live_channels.cpp) or 3-D (live_channels3d.cpp) form.
std::string tool_state_json(const Parts<core::Planar>& r);
std::string tool_telemetry_json(const Parts<core::Planar>& r);
std::string base_state_json(const Parts<core::Planar>& r);
std::string cable_state_json(const Parts<core::Planar>& r);
std::string tool_state_json(const Parts<core::Spatial>& r);
std::string tool_telemetry_json(const Parts<core::Spatial>& r);
std::string base_state_json(const Parts<core::Spatial>& r);
std::string cable_state_json(const Parts<core::Spatial>& r);

/// tandem.CableState (V = core::Vec2) or tandem.CableState3 (core::Vec3): the end forces, their norms, the status
/// and the nodes (live_channels.cpp).
template <class V>
std::string cable_json(std::int64_t step, double t_s, const V& force_on_base_n, const V& force_on_tool_n,
                       const char* status, const std::vector<V>& nodes_m);

/// foxglove.SceneUpdate of the parts present: base and tool bodies, the cable, the desired point and path (planar: in
/// the scene's x-z plane; 3-D: in its own x, y, z, the bodies turned by their attitudes).
template <class D>
std::string scene_json(const Parts<D>& r, const std::vector<typename D::Vec>* desired_path, std::uint64_t t_ns);
/// foxglove.FrameTransform world → child ("base" or "tool") at the vehicle's pose.
std::string frame_json(const core::VehicleSample& v, const char* child, std::uint64_t t_ns);
std::string frame_json(const core::VehicleSample3& v, const char* child, std::uint64_t t_ns);
/// The scene's quaternion of an attitude q_WB (a VehicleSample3's), (x, y, z, w).
Quat scene_attitude(const Eigen::Quaterniond& q_wb);

}  // namespace tandem::io::live::detail
