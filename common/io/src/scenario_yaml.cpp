#include "tandem/io/scenario_yaml.hpp"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

namespace tandem::io {

using core::Vec2;

namespace {

[[noreturn]] void bad(const std::string& path, const YAML::Node& n, const std::string& rule) {
  std::string shown;
  if (n.IsScalar()) shown = "'" + n.Scalar() + "'";
  else if (n.IsSequence()) shown = "<list>";
  else if (n.IsMap()) shown = "<map>";
  else shown = "<null>";
  throw std::invalid_argument(path + " = " + shown + ": " + rule);
}

// A YAML mapping whose keys must all be consumed: anything left over is an unknown key.
class Section {
 public:
  Section(const YAML::Node& node, std::string path) : node_(node), path_(std::move(path)) {
    if (!node_.IsMap()) bad(path_, node_, "must be a mapping");
  }
  ~Section() noexcept(false) {
    if (std::uncaught_exceptions() > 0) return;
    for (const auto& kv : node_) {
      const std::string key = kv.first.as<std::string>();
      if (!used_.count(key)) throw std::invalid_argument(path_ + "." + key + ": unknown key");
    }
  }
  bool has(const std::string& key) const { return static_cast<bool>(node_[key]); }
  YAML::Node get(const std::string& key) {
    used_.insert(key);
    return node_[key];
  }
  std::string path(const std::string& key) const { return path_ + "." + key; }

  void number(const std::string& key, double& out) {
    if (!has(key)) return;
    const YAML::Node n = get(key);
    out = as_number(n, path(key));
  }
  void integer(const std::string& key, int& out) {
    if (!has(key)) return;
    const YAML::Node n = get(key);
    const double v = as_number(n, path(key));
    if (v != std::floor(v) || std::abs(v) > 1e9) bad(path(key), n, "must be an integer");
    out = static_cast<int>(v);
  }
  void text(const std::string& key, std::string& out) {
    if (!has(key)) return;
    const YAML::Node n = get(key);
    if (!n.IsScalar()) bad(path(key), n, "must be a string");
    out = n.Scalar();
  }
  void point(const std::string& key, Vec2& out) {
    if (!has(key)) return;
    const YAML::Node n = get(key);
    out = as_point(n, path(key));
  }

  static double as_number(const YAML::Node& n, const std::string& path) {
    if (!n.IsScalar()) bad(path, n, "must be a number");
    const std::string& s = n.Scalar();
    if (s == ".inf" || s == "+.inf" || s == ".Inf") return std::numeric_limits<double>::infinity();
    if (s == "-.inf" || s == "-.Inf") return -std::numeric_limits<double>::infinity();
    if (s == ".nan" || s == ".NaN" || s == ".NAN") return std::numeric_limits<double>::quiet_NaN();
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(s, &used);
    } catch (const std::exception&) {
      bad(path, n, "must be a number");
    }
    if (used != s.size()) bad(path, n, "must be a number");
    return v;
  }
  static Vec2 as_point(const YAML::Node& n, const std::string& path) {
    if (!n.IsSequence() || n.size() != 2) bad(path, n, "must be a list of 2 numbers [x, y]");
    return Vec2(as_number(n[0], path + "[0]"), as_number(n[1], path + "[1]"));
  }

 private:
  YAML::Node node_;
  std::string path_;
  std::set<std::string> used_;
};

void parse_gains(Section& sec, const std::string& key, core::TrackingGains& g) {
  if (!sec.has(key)) return;
  Section s(sec.get(key), sec.path(key));
  s.number("k1_per_s2", g.k1);
  s.number("k2_per_s", g.k2);
  s.number("k3_per_s2", g.k3);
  s.number("k4_per_s", g.k4);
}

void parse_disturbance(Section& sec, const std::string& key, core::BaseMode mode, core::AxisDisturbance& d) {
  if (!sec.has(key)) return;
  Section s(sec.get(key), sec.path(key));
  std::string kind = "off";
  s.text("kind", kind);
  if (kind == "off") d.kind = core::DisturbanceKind::kOff;
  else if (kind == "sinusoid") d.kind = core::DisturbanceKind::kSinusoid;
  else if (kind == "step") d.kind = core::DisturbanceKind::kStep;
  else throw std::invalid_argument(s.path("kind") + " = '" + kind + "': must be off, sinusoid or step");
  // The amplitude is a position for the kinematic base and a force for the dynamic one.
  const char* amp_key = mode == core::BaseMode::kKinematic ? "amplitude_m" : "amplitude_n";
  const char* wrong_key = mode == core::BaseMode::kKinematic ? "amplitude_n" : "amplitude_m";
  if (s.has(wrong_key))
    throw std::invalid_argument(s.path(wrong_key) + ": not valid for base.mode = " + core::to_string(mode) +
                                " (use " + amp_key + ")");
  s.number(amp_key, d.amplitude);
  s.number("angular_frequency_radps", d.angular_frequency_radps);
  s.number("phase_rad", d.phase_rad);
  s.number("start_s", d.start_s);
}

core::Scenario parse_root(const YAML::Node& root) {
  core::Scenario sc;
  {
    Section top(root, "scenario");
    top.text("name", sc.name);
    top.number("duration_s", sc.duration_s);
    top.number("control_period_s", sc.control_period_s);
    top.number("g_mps2", sc.g_mps2);
    if (top.has("cable")) {
      Section c(top.get("cable"), "scenario.cable");
      c.number("length_m", sc.cable.length_m);
      c.number("lambda_kgpm", sc.cable.lambda_kgpm);
      c.integer("segments", sc.cable.segments);
      c.number("axial_stiffness_n", sc.cable.axial_stiffness_n);
      c.number("damping_ratio", sc.cable.damping_ratio);
    }
    if (top.has("guard")) {
      Section g(top.get("guard"), "scenario.guard");
      g.number("max_distance_m", sc.guard.max_distance_m);
      g.number("tilt_margin_rad", sc.guard.tilt_margin_rad);
    }
    if (top.has("tool")) {
      Section t(top.get("tool"), "scenario.tool");
      t.number("mass_kg", sc.tool.body.mass_kg);
      t.number("inertia_kgm2", sc.tool.body.inertia_kgm2);
      t.point("initial_position_m", sc.tool.initial_position_m);
      std::string ctl = "ehgo";
      t.text("controller", ctl);
      if (ctl == "ehgo") sc.tool.controller = core::ControllerKind::kEhgo;
      else if (ctl == "sf") sc.tool.controller = core::ControllerKind::kStateFeedback;
      else throw std::invalid_argument("scenario.tool.controller = '" + ctl + "': must be sf or ehgo");
      parse_gains(t, "gains", sc.tool.gains);
      if (t.has("ehgo")) {
        Section e(t.get("ehgo"), "scenario.tool.ehgo");
        e.number("epsilon_s", sc.tool.ehgo.epsilon_s);
        e.number("rho1", sc.tool.ehgo.rho1);
        e.number("rho2", sc.tool.ehgo.rho2);
        e.number("rho3", sc.tool.ehgo.rho3);
        e.number("max_velocity_error_mps", sc.tool.ehgo.max_velocity_error_mps);
        e.number("max_sigma_mps2", sc.tool.ehgo.max_sigma_mps2);
        e.number("max_beta_rate_error_radps", sc.tool.ehgo.max_beta_rate_error_radps);
        e.number("max_sigma_beta_radps2", sc.tool.ehgo.max_sigma_beta_radps2);
      }
      if (t.has("waypoints")) {
        const YAML::Node list = t.get("waypoints");
        if (!list.IsSequence()) bad("scenario.tool.waypoints", list, "must be a list");
        for (std::size_t i = 0; i < list.size(); ++i) {
          Section w(list[i], "scenario.tool.waypoints[" + std::to_string(i) + "]");
          core::Waypoint wp;
          if (!w.has("position_m")) throw std::invalid_argument(w.path("position_m") + ": missing");
          w.point("position_m", wp.p_m);
          if (!w.has("duration_s")) throw std::invalid_argument(w.path("duration_s") + ": missing");
          w.number("duration_s", wp.duration_s);
          sc.tool.waypoints.push_back(wp);
        }
      }
    }
    if (top.has("base")) {
      Section b(top.get("base"), "scenario.base");
      std::string mode = "kinematic";
      b.text("mode", mode);
      if (mode == "kinematic") sc.base.mode = core::BaseMode::kKinematic;
      else if (mode == "dynamic") sc.base.mode = core::BaseMode::kDynamic;
      else throw std::invalid_argument("scenario.base.mode = '" + mode + "': must be kinematic or dynamic");
      b.point("hover_position_m", sc.base.hover_position_m);
      b.number("mass_kg", sc.base.body.mass_kg);
      b.number("inertia_kgm2", sc.base.body.inertia_kgm2);
      parse_gains(b, "gains", sc.base.gains);
      if (b.has("disturbance")) {
        Section d(b.get("disturbance"), "scenario.base.disturbance");
        parse_disturbance(d, "x", sc.base.mode, sc.base.disturbance.axis[0]);
        parse_disturbance(d, "y", sc.base.mode, sc.base.disturbance.axis[1]);
      }
    }
  }
  sc.cable.g_mps2 = sc.g_mps2;
  sc.tool.body.g_mps2 = sc.g_mps2;
  sc.base.body.g_mps2 = sc.g_mps2;
  core::validate(sc);
  return sc;
}

}  // namespace

core::Scenario parse_scenario(const std::string& yaml_text) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(std::string("scenario: YAML syntax error: ") + e.what());
  }
  if (!root || root.IsNull()) throw std::invalid_argument("scenario: empty document");
  return parse_root(root);
}

core::Scenario load_scenario(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open scenario file '" + path.string() + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    return parse_scenario(ss.str());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path.string() + ": " + e.what());
  }
}

namespace {
nlohmann::json point(const Vec2& p) { return nlohmann::json::array({p.x(), p.y()}); }
nlohmann::json gains(const core::TrackingGains& g) {
  return {{"k1_per_s2", g.k1}, {"k2_per_s", g.k2}, {"k3_per_s2", g.k3}, {"k4_per_s", g.k4}};
}
nlohmann::json disturbance(const core::AxisDisturbance& d, core::BaseMode mode) {
  return {{"kind", core::to_string(d.kind)},
          {mode == core::BaseMode::kKinematic ? "amplitude_m" : "amplitude_n", d.amplitude},
          {"angular_frequency_radps", d.angular_frequency_radps},
          {"phase_rad", d.phase_rad},
          {"start_s", d.start_s}};
}
}  // namespace

nlohmann::json scenario_to_json(const core::Scenario& s) {
  nlohmann::json wps = nlohmann::json::array();
  for (const auto& w : s.tool.waypoints) wps.push_back({{"position_m", point(w.p_m)}, {"duration_s", w.duration_s}});
  const auto& e = s.tool.ehgo;
  return {
      {"name", s.name},
      {"duration_s", s.duration_s},
      {"control_period_s", s.control_period_s},
      {"g_mps2", s.g_mps2},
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
  };
}

std::string scenario_hash(const core::Scenario& s) {
  const std::string text = scenario_to_json(s).dump();
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace tandem::io
