#pragma once
/// @file limits.hpp
/// Input limits: the one set of rules that every scenario value and every operator command is checked
/// against, wherever it comes from (scenario file, ground-station terminal, command port, commands file,
/// or a command received over DDS). tandem-sim and the four participants call the same functions, so
/// they accept and refuse exactly the same inputs. docs/MODEL.md, "Input limits", gives the reasons.
///
/// Messages name the key, the value (at most 6 significant digits) and the limit:
///   "disturbance.x.amplitude_m = 50: |A| must be < cable.length_m = 10 (peak displacement)".
#include <cstddef>
#include <string>

#include <vector>

#include "tandem/core/cable.hpp"
#include "tandem/core/catenary.hpp"
#include "tandem/core/disturbance.hpp"
#include "tandem/core/samples.hpp"
#include "tandem/core/samples3d.hpp"
#include "tandem/core/trajectory.hpp"
// The IDL's bounds (idl/tandem.idl, "const unsigned long MAX_..."), generated into the build tree by
// common/core/CMakeLists.txt: tandem::core::wire::kMaxCableNodes, kMaxWaypoints, kMaxReasonChars, ...
#include "tandem/core/wire_bounds.hpp"

namespace tandem::core {

struct Scenario;
struct TrajectoryCommand3;

namespace limits {

/// Segments of the lumped-mass cable: CableState carries N + 1 <= wire::kMaxCableNodes nodes.
inline constexpr int kMaxCableSegments = static_cast<int>(wire::kMaxCableNodes) - 1;
/// RK4 sub-steps of the cable per control step (LumpedMassCable::substeps); the paper's plant needs 1.
inline constexpr int kMaxCableSubsteps = 10000;
/// Control steps of a run.
inline constexpr double kMaxSteps = 1e9;
/// Any time given in a scenario or a command (waypoint durations, disturbance start times) [s].
inline constexpr double kMaxTimeS = 1e6;
/// |x|, |y| of any position given in a scenario or a command [m] (also the network samples' bound).
inline constexpr double kMaxAbsPositionM = 1e4;
/// |phase| of a sinusoidal disturbance [rad].
inline constexpr double kMaxPhaseRad = 6.283185307179586;
/// Dynamic base: |disturbance force| < this many times the base's weight M g.
inline constexpr double kMaxDisturbanceForceWeights = 1.0;
/// Waypoints in one command or scenario: the IDL's TrajectoryCommand sequence bound (the same constant).
using wire::kMaxWaypoints;
/// g_mps2 [m/s^2]: about 10 g. No body a multirotor could fly on comes near (Jupiter's cloud tops: 24.8); beyond,
/// a file's gravity is a typo (1e300 left the cable without a static equilibrium).
inline constexpr double kMaxGravityMps2 = 100.0;
/// A vehicle's mass, tool or base, true or believed [kg]: from 10 g (the lightest multirotors, a Crazyflie, weigh
/// 27 g) to 10 t (cargo multirotors lift a few hundred kilograms). 1e-300 kg started and left the states' ranges.
inline constexpr double kMinVehicleMassKg = 0.01;
inline constexpr double kMaxVehicleMassKg = 1e4;
/// |v| of a vehicle's state, each component [m/s]: no multirotor flies at a third of the speed of sound.
inline constexpr double kMaxAbsVelocityMps = 1e3;
/// |beta| of a planar vehicle's attitude [rad] (a vehicle that has turned over 150 times has lost control).
inline constexpr double kMaxAbsAngleRad = 1e3;
/// |omega| of a vehicle's body rate, each component [rad/s] (about 1 600 turns per second).
inline constexpr double kMaxAbsRateRadps = 1e4;
/// |F| of the cable's force on either end, each component [N] (a thousand tonnes-force).
inline constexpr double kMaxAbsForceN = 1e7;
/// | |q| - 1 | of a 3-D vehicle's attitude quaternion.
inline constexpr double kUnitQuaternionTolerance = 1e-9;

}  // namespace limits

/// The ranges every vehicle's and the cable's state stays in, in every run: the one rule of which states are valid,
/// applied by the in-process runners to each step's samples and by the network validator (dds::check) to each
/// sample received, so that a run that leaves them stops at the same step with the same reason in process and
/// distributed. Beyond them a state is not a flight any longer (docs/MODEL.md, "Input limits").
struct StateLimits {
  double max_abs_position_m{limits::kMaxAbsPositionM};
  double max_abs_velocity_mps{limits::kMaxAbsVelocityMps};
  double max_abs_angle_rad{limits::kMaxAbsAngleRad};
  double max_abs_rate_radps{limits::kMaxAbsRateRadps};
  double max_abs_force_n{limits::kMaxAbsForceN};
  std::size_t max_cable_nodes{limits::kMaxCableSegments + 1};
  double unit_quaternion_tolerance{limits::kUnitQuaternionTolerance};  ///< 3-D attitude: | |q| - 1 | at most this
};

/// A state's verdict under StateLimits: the first field that is not finite, else the first out of its range.
struct StateCheck {
  enum class Fault { kNone, kNonFinite, kOutOfRange };
  Fault fault{Fault::kNone};
  /// The field as the sample (and the IDL) names it, its value and the rule: "v_mps.x = 3001: beyond +-1000".
  std::string why;
  bool ok() const { return fault == Fault::kNone; }
};
StateCheck check_state(const VehicleSample& s, const StateLimits& lim);
StateCheck check_state(const CableSample& s, const StateLimits& lim);
StateCheck check_state(const VehicleSample3& s, const StateLimits& lim);
StateCheck check_state(const CableSample3& s, const StateLimits& lim);

/// What a command is checked against: the parts of the scenario the rules depend on.
struct CommandLimits {
  bool dynamic_base{false};       ///< disturbance amplitudes are forces [N] (else displacements [m])
  double cable_length_m{10.0};    ///< kinematic base: peak displacement must stay below it
  double base_weight_n{4.0 * 9.81};  ///< dynamic base: force bound = kMaxDisturbanceForceWeights * M g
  double control_period_s{0.001};    ///< sinusoid frequency must not exceed pi / control_period_s
  int dimension{2};                  ///< the run's: its base's disturbance axes are x, y (2) or x, y, z (3)
};
/// The limits of a run of scenario `s`: base_uav_params(s).command_limits(), of the scenario's dimension.
CommandLimits command_limits(const Scenario& s);

/// Value with at most 6 significant digits ("1e+300", not 300 digits).
std::string fmt_limited(double v);

/// Checks one axis's disturbance. `prefix` is the key path of the axis ("scenario.base.disturbance.x");
/// the amplitude is reported as amplitude_m or amplitude_n, as the file writes it. Returns "" when fine,
/// else "<prefix>.<key> = <value>: <rule with the limit>".
std::string check_disturbance(const AxisDisturbance& d, const std::string& prefix, const CommandLimits& lim);

/// Checks one waypoint: position finite and within kMaxAbsPositionM, duration in
/// [control_period_s, kMaxTimeS]. `prefix` like "scenario.tool.waypoints[0]". Returns "" when fine.
std::string check_waypoint(const Waypoint& w, const std::string& prefix, double control_period_s);

/// RK4 sub-steps per control step the cable needs (as LumpedMassCable::substeps), as a double so that
/// absurd parameters give a large number instead of overflowing. +inf for non-finite parameters.
double cable_substeps_needed(const CableParams& p, double control_period_s);

/// Checks the cable's parameters against the sub-step bound. Returns "" when fine, else names
/// axial_stiffness_n (or damping_ratio when the over-damped mode is what needs the sub-steps).
std::string check_cable_substeps(const CableParams& p, double control_period_s, const std::string& prefix);

/// The one check of a TrajectoryCommand, wherever it comes from: the tool's DDS node (dds::check) and the tool's
/// logic (ToolLogic<D>::apply) both call it. command_id > 0; waypoints given unless hold; at most kMaxWaypoints;
/// each waypoint as check_waypoint ("waypoints[i]"). Returns "" when fine, else the reason. The domain guard,
/// which needs the base's position, is the tool's (check_guard).
std::string check_command(const TrajectoryCommand& c, double control_period_s);
/// The same for a 3-D command (tandem/core/plan3.hpp): each waypoint as check_waypoint with "position_m[2]" too, and
/// each yaw given finite with |yaw| <= kMaxAbsAngleRad ("waypoints[i].yaw_rad"). The 3-D domain guard is the tool's
/// (check_guard on its Plan3).
std::string check_command(const TrajectoryCommand3& c, double control_period_s);

/// The one check of a DisturbanceCommand (the base's DDS node and BaseModel<D>::apply): command_id > 0, an axis of
/// the run's dimension (0 x, 1 y; 2 z in 3-D), and the axis's disturbance as check_disturbance ("disturbance.x" /
/// ".y" / ".z").
std::string check_command(const DisturbanceCommand& c, const CommandLimits& lim);

/// What the tool's domain guard (Section IV-A) checks new waypoints against.
struct GuardContext {
  Vec2 base_m{Vec2::Zero()};       ///< where the base is when the waypoints are appended
  CatenaryParams catenary{};
  double mass_kg{1.5};             ///< the tool's
  double g_mps2{9.81};
  double max_distance_m{9.5};      ///< L*
  double max_tilt_rad{1.37};       ///< pi/2 - delta
};

/// The domain guard: each waypoint's distance to the base must stay below L*, and the predicted
/// feed-forward |beta^c| along each new segment (64 samples, the base where it is) below pi/2 - delta.
/// "" when fine, and *appended is `current` with the waypoints appended at t_now_s; else the reason.
/// The tool applies it to every command; the scenario's validate() to the scenario's waypoints.
std::string check_guard(const Trajectory& current, const std::vector<Waypoint>& waypoints, double t_now_s,
                        const GuardContext& g, Trajectory* appended);

}  // namespace tandem::core
