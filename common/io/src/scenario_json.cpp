// The scenario as JSON (the summary's "parameters") and its hash: a walk of the scenario's key table
// (tandem/core/scenario_keys.hpp) writing each key of the scenario's dimension at its path, as used (a believed
// value the file omits is the plant's). Parsing is scenario_yaml.cpp's.
#include <cstdint>
#include <cstdio>
#include <string_view>
#include <type_traits>

#include "tandem/core/scenario_keys.hpp"
#include "tandem/io/scenario_yaml.hpp"

namespace tandem::io {

using core::Vec2;
using core::Vec3;

namespace {
nlohmann::json point(const Vec2& p) { return nlohmann::json::array({p.x(), p.y()}); }
nlohmann::json point(const Vec3& p) { return nlohmann::json::array({p.x(), p.y(), p.z()}); }
nlohmann::json disturbance(const core::AxisDisturbance& d, core::BaseMode mode) {
  return {{"kind", core::to_string(d.kind)},
          {mode == core::BaseMode::kKinematic ? "amplitude_m" : "amplitude_n", d.amplitude},
          {"angular_frequency_radps", d.angular_frequency_radps},
          {"phase_rad", d.phase_rad},
          {"start_s", d.start_s}};
}

// A row's value in scenario s, as used.
nlohmann::json value_of(const core::Field& field, const core::Scenario& s) {
  return std::visit(
      [&](const auto& f) -> nlohmann::json {
        using F = std::decay_t<decltype(f)>;
        if constexpr (std::is_same_v<F, core::Number> || std::is_same_v<F, core::Integer> ||
                      std::is_same_v<F, core::Text>)
          return f.f.get(s);
        else if constexpr (std::is_same_v<F, core::Point2> || std::is_same_v<F, core::Point3>)
          return point(f.f.get(s));
        else if constexpr (std::is_same_v<F, core::Believed>)
          return f.f.get(s).value_or(f.plant(s));
        else if constexpr (std::is_same_v<F, core::Believed3>)
          return point(f.f.get(s).value_or(f.plant(s)));
        else if constexpr (std::is_same_v<F, core::Choice>)
          return std::string(f.names[static_cast<std::size_t>(f.get(s))]);
        else if constexpr (std::is_same_v<F, core::Interval>)
          return nlohmann::json::array({f.start.get(s), f.end.get(s)});
        else if constexpr (std::is_same_v<F, core::Axis>)
          return disturbance(f.f.get(s), s.base.mode);
        else if constexpr (std::is_same_v<F, core::Waypoints2>) {
          nlohmann::json wps = nlohmann::json::array();
          for (const auto& w : f.f.get(s)) wps.push_back({{"position_m", point(w.p_m)}, {"duration_s", w.duration_s}});
          return wps;
        } else {
          static_assert(std::is_same_v<F, core::Waypoints3>);
          nlohmann::json wps = nlohmann::json::array();
          for (const auto& w : f.f.get(s))
            wps.push_back({{"position_m", point(w.waypoint.p_m)}, {"duration_s", w.waypoint.duration_s}, {"yaw_rad", w.yaw_rad}});
          return wps;
        }
      },
      field);
}

// Whether the JSON carries the row: always in its printed_always dimensions, else when its default matters
// (the dynamic base's keys of a 3-D scenario, for a dynamic base only).
bool printed(const core::KeyRow& r, const core::Scenario& s) {
  if (core::has_dimension(r.printed_always, s.dimension)) return true;
  return r.matters == core::Matters::kDynamicBase && s.base.mode == core::BaseMode::kDynamic;
}
}  // namespace

nlohmann::json scenario_to_json(const core::Scenario& s) {
  nlohmann::json j = nlohmann::json::object();
  for (const core::KeyRow& r : core::scenario_keys()) {
    if (!core::has_dimension(r.dims, s.dimension) || !printed(r, s)) continue;
    nlohmann::json* at = &j;
    std::string_view path = r.path;
    for (auto dot = path.find('.'); dot != std::string_view::npos; dot = path.find('.')) {
      at = &(*at)[std::string(path.substr(0, dot))];
      path.remove_prefix(dot + 1);
    }
    (*at)[std::string(path)] = value_of(r.field, s);
  }
  return j;
}

std::string fnv1a64_hex(std::string_view text) {
  std::uint64_t h = 1469598103934665603ULL;
  for (const unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string scenario_hash(const core::Scenario& s) { return fnv1a64_hex(scenario_to_json(s).dump()); }

}  // namespace tandem::io
