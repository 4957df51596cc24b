#pragma once
/// @file scenario_keys.hpp
/// Every key of a scenario file, declared once: its path, the dimensions whose scenarios have it, its unit, the
/// Scenario field it sets (its default is that field's initializer in Scenario{}), when its default matters and
/// a line of what it is. The scenario loader reads a file by walking these rows, the canonical JSON (the summary's
/// "parameters" and the run's hash) is written by walking them, tandem-sweep checks its key paths against them
/// and a unit test checks docs/MODEL.md's key table against them.
///
/// A key whose form differs by dimension (a 2-vector or a scalar inertia in the plane, a 3-vector in space) has
/// one row per dimension, on the same path; a key of one dimension only has one row, and the other dimension's
/// files refuse it ("only in a 3-D scenario (dimension: 3)"). Rows are in the order the loader reads them: the
/// order of defaults_used, and of the refusals of a file with two bad keys. The rules of the values (ranges,
/// relations between keys) stay in validate(Scenario) and the components' validate(), which name the keys.
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "tandem/core/scenario.hpp"

namespace tandem::core {

/// Which scenarios have a key: planar (dimension: 2), spatial (dimension: 3) or both.
enum class Dims : unsigned { kPlanar = 1, kSpatial = 2, kBoth = 3 };
/// Whether a scenario of `dimension` (2 or 3) has a key of `dims`.
constexpr bool has_dimension(Dims dims, int dimension) {
  return (static_cast<unsigned>(dims) & (dimension == 3 ? 2u : 1u)) != 0;
}

/// A field of the Scenario: the reference the loader writes and the one the JSON reads.
template <class T>
struct Ref {
  T& (*ref)(Scenario&);
  const T& (*get)(const Scenario&);
};

/// The kinds of value a key holds. A believed value (std::optional) defaults to the plant's, `plant`.
struct Number { Ref<double> f; };
struct Integer { Ref<int> f; };
struct Text { Ref<std::string> f; };
struct Point2 { Ref<Vec2> f; };
struct Point3 { Ref<Vec3> f; };
/// (`plant_key` names the plant's key, for the docs: "tool.mass_kg".)
struct Believed { Ref<std::optional<double>> f; const double& (*plant)(const Scenario&); std::string_view plant_key; };
struct Believed3 { Ref<std::optional<Vec3>> f; const Vec3& (*plant)(const Scenario&); std::string_view plant_key; };
/// One of a list of names (tool.controller, base.mode): the value's index in the list.
struct Choice {
  std::span<const std::string_view> names;
  int (*get)(const Scenario&);
  void (*set)(Scenario&, int);
};
/// [start, end], two fields (metrics.window_s).
struct Interval { Ref<double> start, end; };
/// The structured keys, each read by its own reader: a waypoint list and a disturbance axis, whose element keys
/// are kWaypointKeys / kDisturbanceAxisKeys.
struct Waypoints2 { Ref<std::vector<Waypoint>> f; };
struct Waypoints3 { Ref<std::vector<YawWaypoint3>> f; };
struct Axis { Ref<AxisDisturbance> f; };
using Field = std::variant<Number, Integer, Text, Point2, Point3, Believed, Believed3, Choice, Interval, Waypoints2,
                           Waypoints3, Axis>;

/// When a key the file omits is listed in defaults_used (its default matters to the run).
enum class Matters {
  kAlways,
  kNever,          ///< scenario.dimension: its default is the planar scenario, not a value the run uses
  kDynamicBase,    ///< the dynamic base's keys: base.mode = dynamic
  kSectionGiven,   ///< tool.controller_model.*: listed only when the file has the section (else no model error)
};

struct KeyRow {
  std::string_view path;  ///< below "scenario.", as the file writes it: "base.hover_yaw_rad"
  Dims dims;
  std::string_view unit;  ///< "m", "kg m^2", ... ("" for a number without unit, a name or a structured key)
  Field field;
  Matters matters{Matters::kAlways};
  /// The dimensions whose JSON carries the key even when its default does not matter (the planar JSON has the
  /// kinematic base's body and gains, as it always had; the 3-D JSON has the dynamic base's keys only when
  /// the base is dynamic). Outside them, a row of Matters::kDynamicBase is printed only for a dynamic base.
  Dims printed_always{Dims::kBoth};
  std::string_view what{};  ///< one line for docs/MODEL.md's table
};

/// An element key of a structured row (a waypoint's, a disturbance axis's).
struct PartKey {
  std::string_view key;
  Dims dims;
  std::string_view unit;
};
/// A waypoint's keys (tool.waypoints[i].*) and a disturbance axis's (base.disturbance.<axis>.*).
std::span<const PartKey> waypoint_keys();
std::span<const PartKey> disturbance_axis_keys();

/// Every scenario key, in the loader's order.
std::span<const KeyRow> scenario_keys();

/// The row of `path` in a scenario of `dimension`, or nullptr.
const KeyRow* find_key(std::string_view path, int dimension);

/// What a key path (as tandem-sweep writes it: "tool.waypoints[0].position_m[1]", "tool.ehgo", "base.disturbance.x")
/// is in a scenario of `dimension`: a key or a section of keys (kKnown), a key of the other dimension only
/// (kOtherDimension) or nothing the scenario has (kUnknown).
enum class PathKind { kKnown, kOtherDimension, kUnknown };
PathKind classify_key_path(std::string_view path, int dimension);

/// The unit a key's name gives ("_kgm2" -> "kg m^2"; "" when the name has no unit suffix).
std::string_view unit_of_name(std::string_view key);

}  // namespace tandem::core
