#pragma once
/// @file samples.hpp
/// What the components exchange at each step, in core types. The DDS layer converts these to and from
/// the IDL topics (idl/); the in-process runner passes them directly. Every sample carries the step
/// number k and the simulation time t_k = k * control_period.
#include <cstdint>
#include <string>
#include <vector>

#include "tandem/core/cable.hpp"
#include "tandem/core/catenary.hpp"
#include "tandem/core/disturbance.hpp"
#include "tandem/core/trajectory.hpp"
#include "tandem/core/types.hpp"
#include "tandem/core/uav.hpp"

namespace tandem::core {

enum class VehicleId : std::uint8_t { kBase = 0, kTool = 1 };

/// Rigid-body state of one vehicle at step k.
struct VehicleSample {
  std::int64_t step{0};
  double t_s{0.0};
  VehicleId vehicle{VehicleId::kTool};
  Vec2 p_m{Vec2::Zero()};
  Vec2 v_mps{Vec2::Zero()};
  double beta_rad{0.0};
  double omega_radps{0.0};
};

/// The sample of a vehicle in state x at step k, time t_s.
inline VehicleSample sample_of(std::int64_t step, double t_s, VehicleId vehicle, const PlanarUavState& x) {
  return VehicleSample{step, t_s, vehicle, x.p_m, x.v_mps, x.beta_rad, x.omega_radps};
}

/// The cable's forces at step k (held by the vehicles over [t_k, t_k+1)) and its node positions, once for both
/// dimensions (V = Vec2, Vec3; the same fields, as the cable itself is one LumpedMassCableT<V>).
template <class V>
struct CableSampleT {
  std::int64_t step{0};
  double t_s{0.0};
  V force_on_base_n{V::Zero()};
  V force_on_tool_n{V::Zero()};
  CableStatus status{CableStatus::kOk};
  /// N+1 nodes, base first: planar at t_k, before the step; 3-D after the step (what the 3-D recorder writes for
  /// k; cable_sim::CableDimension<D>::kNodesBeforeStep).
  std::vector<V> nodes_m;
};
/// The planar cable's sample (msg::CableState).
using CableSample = CableSampleT<Vec2>;

/// What the tool's controller computed at step k.
struct ToolTelemetry {
  std::int64_t step{0};
  double t_s{0.0};
  Vec2 p_desired_m{Vec2::Zero()};
  double beta_c_rad{0.0};
  double thrust_n{0.0};
  double torque_nm{0.0};
  /// The lumped residual the EHGO estimates, against the true cable force: the believed model's acceleration for
  /// the applied thrust minus the plant's ((T - T^c)/M when the model is exact; docs/MODEL.md, "Model error").
  Vec2 sigma_true_mps2{Vec2::Zero()};
  Vec2 sigma_hat_mps2{Vec2::Zero()};    ///< estimate used by the law (0 for SF)
  double sigma_beta_hat_radps2{0.0};
  Vec2 velocity_error_hat_mps{Vec2::Zero()};
  Vec2 catenary_tension_n{Vec2::Zero()};  ///< T^c (paper convention: -catenary force on the tool)
  CatenaryStatus catenary_status{CatenaryStatus::kOk};
  Vec2 base_position_used_m{Vec2::Zero()};  ///< base position the controller received for step k
  /// Real time only: the cable stream was stale, so the plant held the quasi-static catenary force at the tool.
  bool cable_estimated{false};
  std::int64_t base_sample_step{0};  ///< step of the base sample the controller used (k in lockstep)
};

/// Per-axis disturbance command for the base UAV (replaces what that axis was doing).
struct DisturbanceCommand {
  std::uint64_t command_id{0};
  int axis{0};  ///< 0 = x, 1 = y, 2 = z (a dimension: 3 run's)
  AxisDisturbance disturbance{};
};

/// New waypoints appended after the current plan (or, with hold, the pending segments dropped).
struct TrajectoryCommand {
  std::uint64_t command_id{0};
  bool hold{false};
  std::vector<Waypoint> waypoints;
};

/// Answer to a command: accepted, or refused with a reason.
struct CommandResult {
  bool accepted{false};
  std::string reason;
};

/// Everything about one step, as recorded.
struct StepRecord {
  VehicleSample tool;
  VehicleSample base;
  CableSample cable;
  ToolTelemetry telemetry;
};

}  // namespace tandem::core
