// The scenario's keys, one row each (scenario_keys.hpp). Each row's field is written as one expression on the
// Scenario (KEY_FIELD), from which both of its references (the loader's and the JSON's) are made.
#include "tandem/core/scenario_keys.hpp"

#include <array>

#include "tandem/core/controller_kind.hpp"

namespace tandem::core {

namespace {

template <class T, class L>
constexpr Ref<T> ref(L l) {
  return Ref<T>{l, l};
}
#define KEY_FIELD(T, expr) ref<T>([](auto& s) -> auto& { return s.expr; })

constexpr Dims P = Dims::kPlanar, S = Dims::kSpatial, B = Dims::kBoth;
constexpr Matters kDyn = Matters::kDynamicBase, kGiven = Matters::kSectionGiven;

constexpr auto kControllerNames = [] {
  std::array<std::string_view, kControllerKinds.size()> names{};
  for (std::size_t i = 0; i < names.size(); ++i) names[i] = kControllerKinds[i].name;
  return names;
}();
constexpr std::array<std::string_view, 2> kBaseModeNames{"kinematic", "dynamic"};

Choice controller_choice() {
  return {kControllerNames, [](const Scenario& s) { return static_cast<int>(s.tool.controller); },
          [](Scenario& s, int i) { s.tool.controller = static_cast<ControllerKind>(i); }};
}
Choice base_mode_choice() {
  return {kBaseModeNames, [](const Scenario& s) { return static_cast<int>(s.base.mode); },
          [](Scenario& s, int i) { s.base.mode = static_cast<BaseMode>(i); }};
}

// Four gains under `prefix` (tool.gains, base.gains): k1..k4.
#define GAIN_ROWS(prefix, dims, member, matters, printed, whose)                                                    \
  {prefix ".k1_per_s2", dims, "1/s^2", Number{KEY_FIELD(double, member.k1)}, matters, printed, whose " K1"},      \
      {prefix ".k2_per_s", dims, "1/s", Number{KEY_FIELD(double, member.k2)}, matters, printed, whose " K2"},     \
      {prefix ".k3_per_s2", dims, "1/s^2", Number{KEY_FIELD(double, member.k3)}, matters, printed, whose " K3"},  \
      {prefix ".k4_per_s", dims, "1/s", Number{KEY_FIELD(double, member.k4)}, matters, printed, whose " K4"}

std::vector<KeyRow> make_rows() {
  return {
      {"name", B, "", Text{KEY_FIELD(std::string, name)}, Matters::kAlways, B, "the run's name"},
      {"dimension", B, "", Integer{KEY_FIELD(int, dimension)}, Matters::kNever, S,
       "2 (the paper's plane, x horizontal, y up) or 3 (space, z up)"},
      {"duration_s", B, "s", Number{KEY_FIELD(double, duration_s)}, Matters::kAlways, B, "simulated time"},
      {"control_period_s", B, "s", Number{KEY_FIELD(double, control_period_s)}, Matters::kAlways, B,
       "the control step, every participant's"},
      {"g_mps2", B, "m/s^2", Number{KEY_FIELD(double, gravity_mps2)}, Matters::kAlways, B, "the run's one gravity"},
      {"cable.length_m", B, "m", Number{KEY_FIELD(double, cable.length_m)}, Matters::kAlways, B, "L"},
      {"cable.lambda_kgpm", B, "kg/m", Number{KEY_FIELD(double, cable.lambda_kgpm)}, Matters::kAlways, B,
       "the cable's mass per length"},
      {"cable.segments", B, "", Integer{KEY_FIELD(int, cable.segments)}, Matters::kAlways, B,
       "the lumped-mass cable's links"},
      {"cable.axial_stiffness_n", B, "N", Number{KEY_FIELD(double, cable.axial_stiffness_n)}, Matters::kAlways, B,
       "EA"},
      {"cable.damping_ratio", B, "", Number{KEY_FIELD(double, cable.damping_ratio)}, Matters::kAlways, B,
       "each link's axial damping ratio"},
      {"guard.max_distance_m", B, "m", Number{KEY_FIELD(double, guard.max_distance_m)}, Matters::kAlways, B,
       "L*: the domain guard's reach from the base (< L)"},
      {"guard.tilt_margin_rad", B, "rad", Number{KEY_FIELD(double, guard.tilt_margin_rad)}, Matters::kAlways, B,
       "delta: commanded tilts stay below pi/2 - delta"},
      {"tool.mass_kg", B, "kg", Number{KEY_FIELD(double, tool.body.mass_kg)}, Matters::kAlways, B,
       "the tool's mass"},
      {"tool.inertia_kgm2", P, "kg m^2", Number{KEY_FIELD(double, tool.body.inertia_kgm2)}, Matters::kAlways, B,
       "the tool's moment of inertia"},
      {"tool.inertia_kgm2", S, "kg m^2", Point3{KEY_FIELD(Vec3, space.tool_inertia_kgm2)}, Matters::kAlways, B,
       "the tool's principal moments [Ixx, Iyy, Izz]"},
      {"tool.initial_position_m", S, "m", Point3{KEY_FIELD(Vec3, space.tool_initial_position_m)}, Matters::kAlways,
       B, "the tool at t = 0"},
      {"tool.initial_yaw_rad", S, "rad", Number{KEY_FIELD(double, space.tool_initial_yaw_rad)}, Matters::kAlways, B,
       "the tool's yaw at t = 0"},
      {"tool.max_thrust_n", S, "N", Number{KEY_FIELD(double, space.tool_max_thrust_n)}, Matters::kAlways, B,
       "the tool's collective thrust bound"},
      {"tool.max_torque_nm", S, "N m", Number{KEY_FIELD(double, space.tool_max_torque_nm)}, Matters::kAlways, B,
       "the tool's torque bound, each body axis"},
      {"tool.controller_model.mass_kg", B, "kg",
       Believed{KEY_FIELD(std::optional<double>, tool.controller_model.mass_kg),
                [](const Scenario& s) -> const double& { return s.tool.body.mass_kg; },
                "tool.mass_kg"},
       kGiven, B, "the mass the controller believes"},
      {"tool.controller_model.inertia_kgm2", P, "kg m^2",
       Believed{KEY_FIELD(std::optional<double>, tool.controller_model.inertia_kgm2),
                [](const Scenario& s) -> const double& { return s.tool.body.inertia_kgm2; },
                "tool.inertia_kgm2"},
       kGiven, B, "the inertia the controller believes"},
      {"tool.controller_model.inertia_kgm2", S, "kg m^2",
       Believed3{KEY_FIELD(std::optional<Vec3>, space.tool_believed_inertia_kgm2),
                 [](const Scenario& s) -> const Vec3& { return s.space.tool_inertia_kgm2; },
                "tool.inertia_kgm2"},
       kGiven, B, "the principal moments the controller believes"},
      {"tool.controller_model.cable_lambda_kgpm", B, "kg/m",
       Believed{KEY_FIELD(std::optional<double>, tool.controller_model.cable_lambda_kgpm),
                [](const Scenario& s) -> const double& { return s.cable.lambda_kgpm; },
                "cable.lambda_kgpm"},
       kGiven, B, "the cable density the feed-forward cancels"},
      {"tool.controller_model.cable_length_m", B, "m",
       Believed{KEY_FIELD(std::optional<double>, tool.controller_model.cable_length_m),
                [](const Scenario& s) -> const double& { return s.cable.length_m; },
                "cable.length_m"},
       kGiven, B, "the cable length the feed-forward cancels"},
      {"tool.initial_position_m", P, "m", Point2{KEY_FIELD(Vec2, tool.initial_position_m)}, Matters::kAlways, B,
       "the tool at t = 0"},
      {"tool.controller", B, "", controller_choice(), Matters::kAlways, B, "the tool's controller"},
      GAIN_ROWS("tool.gains", B, tool.gains, Matters::kAlways, B, "the tool's"),
      {"tool.ehgo.epsilon_s", B, "s", Number{KEY_FIELD(double, tool.ehgo.epsilon_s)}, Matters::kAlways, B,
       "the observer's epsilon"},
      {"tool.ehgo.rho1", B, "", Number{KEY_FIELD(double, tool.ehgo.rho1)}, Matters::kAlways, B, "observer gain"},
      {"tool.ehgo.rho2", B, "", Number{KEY_FIELD(double, tool.ehgo.rho2)}, Matters::kAlways, B, "observer gain"},
      {"tool.ehgo.rho3", B, "", Number{KEY_FIELD(double, tool.ehgo.rho3)}, Matters::kAlways, B, "observer gain"},
      {"tool.ehgo.max_velocity_error_mps", B, "m/s", Number{KEY_FIELD(double, tool.ehgo.max_velocity_error_mps)},
       Matters::kAlways, B, "saturation"},
      {"tool.ehgo.max_sigma_mps2", B, "m/s^2", Number{KEY_FIELD(double, tool.ehgo.max_sigma_mps2)},
       Matters::kAlways, B, "saturation"},
      {"tool.ehgo.max_beta_rate_error_radps", B, "rad/s",
       Number{KEY_FIELD(double, tool.ehgo.max_beta_rate_error_radps)}, Matters::kAlways, B, "saturation"},
      {"tool.ehgo.max_sigma_beta_radps2", B, "rad/s^2", Number{KEY_FIELD(double, tool.ehgo.max_sigma_beta_radps2)},
       Matters::kAlways, B, "saturation"},
      {"tool.waypoints", P, "", Waypoints2{KEY_FIELD(std::vector<Waypoint>, tool.waypoints)}, Matters::kAlways, B,
       "absolute positions, each reached after its duration"},
      {"tool.waypoints", S, "", Waypoints3{KEY_FIELD(std::vector<YawWaypoint3>, space.waypoints)}, Matters::kAlways,
       B, "absolute positions, each reached after its duration, with a yaw"},
      {"base.mode", B, "", base_mode_choice(), Matters::kAlways, B, "kinematic (the paper's) or dynamic"},
      {"base.hover_position_m", P, "m", Point2{KEY_FIELD(Vec2, base.hover_position_m)}, Matters::kAlways, B,
       "where the base hovers"},
      {"base.hover_position_m", S, "m", Point3{KEY_FIELD(Vec3, space.base_hover_position_m)}, Matters::kAlways, B,
       "where the base hovers"},
      {"base.hover_yaw_rad", S, "rad", Number{KEY_FIELD(double, space.base_hover_yaw_rad)}, kDyn, P,
       "the dynamic base's yaw reference"},
      {"base.mass_kg", B, "kg", Number{KEY_FIELD(double, base.body.mass_kg)}, kDyn, P, "the dynamic base's mass"},
      {"base.inertia_kgm2", P, "kg m^2", Number{KEY_FIELD(double, base.body.inertia_kgm2)}, kDyn, P,
       "the dynamic base's moment of inertia"},
      {"base.inertia_kgm2", S, "kg m^2", Point3{KEY_FIELD(Vec3, space.base_inertia_kgm2)}, kDyn, P,
       "the dynamic base's principal moments"},
      {"base.max_thrust_n", S, "N", Number{KEY_FIELD(double, space.base_max_thrust_n)}, kDyn, P,
       "the dynamic base's thrust bound"},
      {"base.max_torque_nm", S, "N m", Number{KEY_FIELD(double, space.base_max_torque_nm)}, kDyn, P,
       "the dynamic base's torque bound, each body axis"},
      GAIN_ROWS("base.gains", B, base.gains, kDyn, P, "the dynamic base's hover law"),
      {"base.disturbance.x", P, "", Axis{KEY_FIELD(AxisDisturbance, base.disturbance.axis[0])}, Matters::kAlways, B,
       "the base's disturbance along x"},
      {"base.disturbance.y", P, "", Axis{KEY_FIELD(AxisDisturbance, base.disturbance.axis[1])}, Matters::kAlways, B,
       "the base's disturbance along y"},
      {"base.disturbance.x", S, "", Axis{KEY_FIELD(AxisDisturbance, space.base_disturbance.axis[0])},
       Matters::kAlways, B, "the base's disturbance along x"},
      {"base.disturbance.y", S, "", Axis{KEY_FIELD(AxisDisturbance, space.base_disturbance.axis[1])},
       Matters::kAlways, B, "the base's disturbance along y"},
      {"base.disturbance.z", S, "", Axis{KEY_FIELD(AxisDisturbance, space.base_disturbance.axis[2])},
       Matters::kAlways, B, "the base's disturbance along z"},
      {"metrics.window_s", B, "s",
       Interval{KEY_FIELD(double, metrics.window_start_s), KEY_FIELD(double, metrics.window_end_s)},
       Matters::kAlways, B, "the tracking RMS's window [start, end]"},
  };
}

constexpr std::array<PartKey, 3> kWaypointKeys{{{"position_m", B, "m"}, {"duration_s", B, "s"}, {"yaw_rad", S, "rad"}}};
constexpr std::array<PartKey, 6> kDisturbanceAxisKeys{{{"kind", B, ""},
                                                       {"amplitude_m", B, "m"},
                                                       {"amplitude_n", B, "N"},
                                                       {"angular_frequency_radps", B, "rad/s"},
                                                       {"phase_rad", B, "rad"},
                                                       {"start_s", B, "s"}}};

bool is_waypoints(const KeyRow& r) {
  return std::holds_alternative<Waypoints2>(r.field) || std::holds_alternative<Waypoints3>(r.field);
}

// A part key of a structured row: `rest` ("[3].yaw_rad", ".amplitude_m") names one in `dimension`, or one of the
// other dimension only (kOtherDimension).
PathKind classify_part(const KeyRow& row, std::string_view rest, int dimension) {
  if (rest.empty()) return PathKind::kKnown;
  std::span<const PartKey> parts = disturbance_axis_keys();
  if (is_waypoints(row)) {
    if (rest.front() != '[') return PathKind::kUnknown;
    const auto close = rest.find(']');
    if (close == std::string_view::npos) return PathKind::kUnknown;
    rest.remove_prefix(close + 1);
    if (rest.empty()) return PathKind::kKnown;
    parts = waypoint_keys();
  }
  if (rest.front() != '.') return PathKind::kUnknown;
  rest.remove_prefix(1);
  const std::string_view key = rest.substr(0, rest.find('['));  // position_m[1]: an element of the point
  for (const PartKey& p : parts)
    if (p.key == key) return has_dimension(p.dims, dimension) ? PathKind::kKnown : PathKind::kOtherDimension;
  return PathKind::kUnknown;
}

PathKind classify_in(std::string_view path, int dimension) {
  bool other = false;
  for (const KeyRow& r : scenario_keys()) {
    const bool here = has_dimension(r.dims, dimension);
    // The key itself, an element of its list ("metrics.window_s[0]"), or a part of a structured key.
    if (path.size() >= r.path.size() && path.substr(0, r.path.size()) == r.path) {
      const std::string_view rest = path.substr(r.path.size());
      PathKind k = PathKind::kUnknown;
      if (rest.empty() || rest.front() == '[') k = PathKind::kKnown;
      if (std::holds_alternative<Axis>(r.field) || is_waypoints(r)) k = classify_part(r, rest, dimension);
      if (k == PathKind::kKnown && here) return PathKind::kKnown;
      if (k != PathKind::kUnknown) other = true;
    }
    // A section holding the key ("tool.ehgo", "base.disturbance").
    if (r.path.size() > path.size() && r.path.substr(0, path.size()) == path && r.path[path.size()] == '.') {
      if (here) return PathKind::kKnown;
      other = true;
    }
  }
  return other ? PathKind::kOtherDimension : PathKind::kUnknown;
}

}  // namespace

std::span<const PartKey> waypoint_keys() { return kWaypointKeys; }
std::span<const PartKey> disturbance_axis_keys() { return kDisturbanceAxisKeys; }

std::span<const KeyRow> scenario_keys() {
  static const std::vector<KeyRow> rows = make_rows();
  return rows;
}

const KeyRow* find_key(std::string_view path, int dimension) {
  for (const KeyRow& r : scenario_keys())
    if (r.path == path && has_dimension(r.dims, dimension)) return &r;
  return nullptr;
}

PathKind classify_key_path(std::string_view path, int dimension) { return classify_in(path, dimension); }

std::string_view unit_of_name(std::string_view key) {
  // Longest suffix first ("_per_s2" before "_s2", "_kgm2" before "_m2").
  static constexpr std::array<std::pair<std::string_view, std::string_view>, 13> kSuffixes{{
      {"_per_s2", "1/s^2"},
      {"_per_s", "1/s"},
      {"_radps2", "rad/s^2"},
      {"_radps", "rad/s"},
      {"_kgpm", "kg/m"},
      {"_kgm2", "kg m^2"},
      {"_mps2", "m/s^2"},
      {"_mps", "m/s"},
      {"_kg", "kg"},
      {"_nm", "N m"},
      {"_rad", "rad"},
      {"_n", "N"},
      {"_m", "m"},
  }};
  for (const auto& [suffix, unit] : kSuffixes)
    if (key.size() > suffix.size() && key.substr(key.size() - suffix.size()) == suffix) return unit;
  if (key.size() > 2 && key.substr(key.size() - 2) == "_s") return "s";
  return "";
}

}  // namespace tandem::core
