// The scenario as JSON (the summary's "parameters") and its hash: the keys as used, the planar form and the
// 3-D forms of a dimension: 3 scenario. Parsing is scenario_yaml.cpp's.
#include <cstdint>
#include <cstdio>
#include <string_view>

#include "tandem/core/controller_kind.hpp"
#include "tandem/io/scenario_yaml.hpp"

namespace tandem::io {

using core::Vec2;
using core::Vec3;

namespace {
nlohmann::json point(const Vec2& p) { return nlohmann::json::array({p.x(), p.y()}); }
nlohmann::json gains(const core::TrackingGains& g) {
  return {{"k1_per_s2", g.k1}, {"k2_per_s", g.k2}, {"k3_per_s2", g.k3}, {"k4_per_s", g.k4}};
}
// As used: the plant's values where the file omits a key.
nlohmann::json controller_model(const core::ControllerModel& m) {
  return {{"mass_kg", m.mass_kg},
          {"inertia_kgm2", m.inertia_kgm2},
          {"cable_lambda_kgpm", m.cable_lambda_kgpm},
          {"cable_length_m", m.cable_length_m}};
}
nlohmann::json disturbance(const core::AxisDisturbance& d, core::BaseMode mode) {
  return {{"kind", core::to_string(d.kind)},
          {mode == core::BaseMode::kKinematic ? "amplitude_m" : "amplitude_n", d.amplitude},
          {"angular_frequency_radps", d.angular_frequency_radps},
          {"phase_rad", d.phase_rad},
          {"start_s", d.start_s}};
}
nlohmann::json planar_to_json(const core::Scenario& s) {
  nlohmann::json wps = nlohmann::json::array();
  for (const auto& w : s.tool.waypoints) wps.push_back({{"position_m", point(w.p_m)}, {"duration_s", w.duration_s}});
  const auto& e = s.tool.ehgo;
  return {
      {"name", s.name},
      {"duration_s", s.duration_s},
      {"control_period_s", s.control_period_s},
      {"g_mps2", s.gravity_mps2},
      {"cable",
       {{"length_m", s.cable.length_m},
        {"lambda_kgpm", s.cable.lambda_kgpm},
        {"segments", s.cable.segments},
        {"axial_stiffness_n", s.cable.axial_stiffness_n},
        {"damping_ratio", s.cable.damping_ratio}}},
      {"guard", {{"max_distance_m", s.guard.max_distance_m}, {"tilt_margin_rad", s.guard.tilt_margin_rad}}},
      {"tool",
       {{"mass_kg", s.tool.body.mass_kg},
        {"inertia_kgm2", s.tool.body.inertia_kgm2},
        {"controller_model", controller_model(core::tool_controller_model(s))},
        {"initial_position_m", point(s.tool.initial_position_m)},
        {"controller", core::to_string(s.tool.controller)},
        {"gains", gains(s.tool.gains)},
        {"ehgo",
         {{"epsilon_s", e.epsilon_s},
          {"rho1", e.rho1},
          {"rho2", e.rho2},
          {"rho3", e.rho3},
          {"max_velocity_error_mps", e.max_velocity_error_mps},
          {"max_sigma_mps2", e.max_sigma_mps2},
          {"max_beta_rate_error_radps", e.max_beta_rate_error_radps},
          {"max_sigma_beta_radps2", e.max_sigma_beta_radps2}}},
        {"waypoints", wps}}},
      {"base",
       {{"mode", core::to_string(s.base.mode)},
        {"hover_position_m", point(s.base.hover_position_m)},
        {"mass_kg", s.base.body.mass_kg},
        {"inertia_kgm2", s.base.body.inertia_kgm2},
        {"gains", gains(s.base.gains)},
        {"disturbance",
         {{"x", disturbance(s.base.disturbance.axis[0], s.base.mode)},
          {"y", disturbance(s.base.disturbance.axis[1], s.base.mode)}}}}},
      {"metrics", {{"window_s", {s.metrics.window_start_s, s.metrics.window_end_s}}}},
  };
}
nlohmann::json point3(const Vec3& p) { return nlohmann::json::array({p.x(), p.y(), p.z()}); }

// A dimension: 3 scenario: the planar JSON with the 3-D forms of its vector keys and the 3-D-only keys.
nlohmann::json space_to_json(const core::Scenario& s, nlohmann::json j) {
  const core::SpaceScenario& sp = s.space;
  j["dimension"] = 3;
  nlohmann::json& t = j["tool"];
  t["inertia_kgm2"] = point3(sp.tool_inertia_kgm2);
  t["initial_position_m"] = point3(sp.tool_initial_position_m);
  t["initial_yaw_rad"] = sp.tool_initial_yaw_rad;
  t["max_thrust_n"] = sp.tool_max_thrust_n;
  t["max_torque_nm"] = sp.tool_max_torque_nm;
  t["controller_model"]["inertia_kgm2"] = point3(sp.tool_believed_inertia_kgm2.value_or(sp.tool_inertia_kgm2));
  nlohmann::json wps = nlohmann::json::array();
  for (const auto& w : sp.waypoints)
    wps.push_back({{"position_m", point3(w.waypoint.p_m)}, {"duration_s", w.waypoint.duration_s}, {"yaw_rad", w.yaw_rad}});
  t["waypoints"] = wps;
  nlohmann::json& b = j["base"];
  // The dynamic base's keys in their 3-D forms; a kinematic base has none (its run does not read them).
  if (s.base.mode == core::BaseMode::kDynamic) {
    b["hover_yaw_rad"] = sp.base_hover_yaw_rad;
    b["inertia_kgm2"] = point3(sp.base_inertia_kgm2);
    b["max_thrust_n"] = sp.base_max_thrust_n;
    b["max_torque_nm"] = sp.base_max_torque_nm;
  } else {
    for (const char* key : {"mass_kg", "inertia_kgm2", "gains"}) b.erase(key);
  }
  b["hover_position_m"] = point3(sp.base_hover_position_m);
  b["disturbance"] = {{"x", disturbance(sp.base_disturbance.axis[0], s.base.mode)},
                      {"y", disturbance(sp.base_disturbance.axis[1], s.base.mode)},
                      {"z", disturbance(sp.base_disturbance.axis[2], s.base.mode)}};
  return j;
}
}  // namespace

nlohmann::json scenario_to_json(const core::Scenario& s) {
  return s.dimension == 3 ? space_to_json(s, planar_to_json(s)) : planar_to_json(s);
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
