#include "tandem/io/scenario_yaml.hpp"
#include "tandem/io/scenario_node.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "tandem/core/controller_kind.hpp"
#include "tandem/core/limits.hpp"

namespace tandem::io {

using core::Vec2;
using core::Vec3;

namespace {

// An input shown in a message: at most 40 bytes, then "…" (a 1 MB value is not echoed whole); control
// bytes as '?'.
std::string bounded(const std::string& text) {
  constexpr std::size_t kMax = 40;
  std::size_t n = std::min(text.size(), kMax);
  if (n < text.size())
    while (n > 0 && (static_cast<unsigned char>(text[n]) & 0xC0) == 0x80) --n;
  std::string out;
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    out += (c < 0x20 || c == 0x7f) ? '?' : static_cast<char>(c);
  }
  return out + (n < text.size() ? "\u2026" : "");
}
std::string quote_value(const std::string& text) { return "'" + bounded(text) + "'"; }

[[noreturn]] void bad(const std::string& path, const YAML::Node& n, const std::string& rule) {
  std::string shown;
  if (n.IsScalar()) shown = quote_value(n.Scalar());
  else if (n.IsSequence()) shown = "<list>";
  else if (n.IsMap()) shown = "<map>";
  else shown = "<null>";
  throw std::invalid_argument(path + " = " + shown + ": " + rule);
}

std::string line_of(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.line >= 0 ? " (line " + std::to_string(m.line + 1) + ")" : "";
}

// A YAML mapping whose keys must all be consumed: anything left over is an unknown key. Keys appear once
// (yaml-cpp keeps the first of two equal keys silently; a scenario refuses them). A section the file
// omits (present = false) is an empty mapping: every key read from it takes its default. Keys that take
// their default are recorded in *defaults by their path, when they matter.
class Section {
 public:
  Section(const YAML::Node& node, std::string path, std::vector<std::string>* defaults, bool present = true)
      : node_(node), path_(std::move(path)), defaults_(defaults), present_(present) {
    if (!present_) return;
    if (!node_.IsMap()) bad(path_, node_, "must be a mapping");
    std::set<std::string> seen;
    for (const auto& kv : node_) {
      if (!kv.first.IsScalar()) throw std::invalid_argument(path_ + ": a key must be a plain word" + line_of(kv.first));
      const std::string& key = kv.first.Scalar();
      if (!seen.insert(key).second)
        throw std::invalid_argument(path_ + "." + bounded(key) + ": duplicate key" +
                                    line_of(kv.first));
    }
  }
  ~Section() noexcept(false) {
    if (std::uncaught_exceptions() > 0 || !present_) return;
    for (const auto& kv : node_) {
      const std::string key = kv.first.Scalar();
      if (!used_.count(key))
        throw std::invalid_argument(path_ + "." + bounded(key) + ": unknown key");
    }
  }
  bool has(const std::string& key) const { return present_ && static_cast<bool>(node_[key]); }
  YAML::Node get(const std::string& key) {
    used_.insert(key);
    return node_[key];
  }
  std::string path(const std::string& key) const { return path_ + "." + key; }
  std::vector<std::string>* defaults() const { return defaults_; }

  /// A sub-section, empty when the file omits it.
  Section child(const std::string& key) {
    if (has(key)) return Section(get(key), path(key), defaults_);
    used_.insert(key);
    return Section(YAML::Node(), path(key), defaults_, false);
  }
  /// Records that `key` took its default (when it matters for this scenario).
  void defaulted(const std::string& key, bool matters = true) {
    if (matters && defaults_) defaults_->push_back(path(key));
  }

  void number(const std::string& key, double& out, bool matters = true) {
    if (!has(key)) return defaulted(key, matters);
    const YAML::Node n = get(key);
    out = as_number(n, path(key));
  }
  void integer(const std::string& key, int& out) {
    if (!has(key)) return defaulted(key);
    const YAML::Node n = get(key);
    const double v = as_number(n, path(key));
    if (v != std::floor(v) || std::abs(v) > 1e9) bad(path(key), n, "must be an integer");
    out = static_cast<int>(v);
  }
  void text(const std::string& key, std::string& out, bool matters = true) {
    if (!has(key)) return defaulted(key, matters);
    const YAML::Node n = get(key);
    if (!n.IsScalar()) bad(path(key), n, "must be a string");
    out = n.Scalar();
  }
  void point(const std::string& key, Vec2& out) {
    if (!has(key)) return defaulted(key);
    const YAML::Node n = get(key);
    out = as_point(n, path(key));
  }

  void point3(const std::string& key, Vec3& out, bool matters = true) {
    if (!has(key)) return defaulted(key, matters);
    const YAML::Node n = get(key);
    if (!n.IsSequence() || n.size() != 3) bad(path(key), n, "must be a list of 3 numbers [x, y, z] (dimension: 3)");
    for (int i = 0; i < 3; ++i) out[i] = as_number(n[static_cast<std::size_t>(i)], path(key) + "[" + std::to_string(i) + "]");
  }
  /// A key of the other dimension's scenario only: refused, naming the key and the dimension it belongs to.
  void refuse_if_present(const std::string& key, int its_dimension) {
    if (!has(key)) return;
    bad(path(key), get(key),
        its_dimension == 3 ? "only in a 3-D scenario (dimension: 3)" : "planar only: not valid with dimension: 3");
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
    } catch (const std::out_of_range&) {
      bad(path, n, "is beyond the range of a double");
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
  std::vector<std::string>* defaults_;
  bool present_;
  std::set<std::string> used_;
};

void parse_gains(Section& sec, const std::string& key, core::TrackingGains& g, bool matters = true) {
  Section s = sec.child(key);
  s.number("k1_per_s2", g.k1, matters);
  s.number("k2_per_s", g.k2, matters);
  s.number("k3_per_s2", g.k3, matters);
  s.number("k4_per_s", g.k4, matters);
}

// scenario.tool.controller_model: what the controller believes. Each key it omits is the plant's value; a file
// without the section has no model error, which is no default of its own (not listed in defaults_used). The
// inertia in its dimension's form: a number (planar) or the principal moments [Ixx, Iyy, Izz] (3-D).
void parse_controller_model(Section& tool, core::Scenario& sc) {
  core::ControllerModelScenario& m = sc.tool.controller_model;
  const bool present = tool.has("controller_model");
  Section s = tool.child("controller_model");
  const auto believed = [&](const char* key, std::optional<double>& out) {
    if (!s.has(key)) return s.defaulted(key, present);
    double v = 0.0;
    s.number(key, v);
    out = v;
  };
  believed("mass_kg", m.mass_kg);
  if (sc.dimension == 2) {
    believed("inertia_kgm2", m.inertia_kgm2);
  } else if (!s.has("inertia_kgm2")) {
    s.defaulted("inertia_kgm2", present);
  } else {
    core::Vec3 j = core::Vec3::Zero();
    s.point3("inertia_kgm2", j);
    sc.space.tool_believed_inertia_kgm2 = j;
  }
  believed("cable_lambda_kgpm", m.cable_lambda_kgpm);
  believed("cable_length_m", m.cable_length_m);
}

void parse_disturbance(Section& sec, const std::string& key, core::BaseMode mode, core::AxisDisturbance& d) {
  if (!sec.has(key)) {
    sec.child(key);
    return sec.defaulted(key);  // the whole axis: off
  }
  Section s = sec.child(key);
  std::string kind = "off";
  s.text("kind", kind);
  if (kind == "off") d.kind = core::DisturbanceKind::kOff;
  else if (kind == "sinusoid") d.kind = core::DisturbanceKind::kSinusoid;
  else if (kind == "step") d.kind = core::DisturbanceKind::kStep;
  else throw std::invalid_argument(s.path("kind") + " = " + quote_value(kind) + ": must be off, sinusoid or step");
  // The amplitude is a position for the kinematic base and a force for the dynamic one.
  const char* amp_key = mode == core::BaseMode::kKinematic ? "amplitude_m" : "amplitude_n";
  const char* wrong_key = mode == core::BaseMode::kKinematic ? "amplitude_n" : "amplitude_m";
  if (s.has(wrong_key))
    throw std::invalid_argument(s.path(wrong_key) + ": not valid for base.mode = " + core::to_string(mode) +
                                " (use " + amp_key + ")");
  const bool on = d.kind != core::DisturbanceKind::kOff;
  const bool sin = d.kind == core::DisturbanceKind::kSinusoid;
  s.number(amp_key, d.amplitude, on);
  s.number("angular_frequency_radps", d.angular_frequency_radps, sin);
  s.number("phase_rad", d.phase_rad, sin);
  s.number("start_s", d.start_s, on);
}

core::Scenario parse_root(const YAML::Node& root) {
  core::Scenario sc;
  std::vector<std::string> defaults;
  {
    Section top(root, "scenario", &defaults);
    top.text("name", sc.name);
    if (top.has("dimension")) {
      const YAML::Node n = top.get("dimension");
      const double v = Section::as_number(n, "scenario.dimension");
      if (v != 2.0 && v != 3.0) bad("scenario.dimension", n, "must be 2 (planar) or 3");
      sc.dimension = static_cast<int>(v);
    }
    const bool space = sc.dimension == 3;
    top.number("duration_s", sc.duration_s);
    top.number("control_period_s", sc.control_period_s);
    top.number("g_mps2", sc.gravity_mps2);
    {
      Section c = top.child("cable");
      c.number("length_m", sc.cable.length_m);
      c.number("lambda_kgpm", sc.cable.lambda_kgpm);
      c.integer("segments", sc.cable.segments);
      c.number("axial_stiffness_n", sc.cable.axial_stiffness_n);
      c.number("damping_ratio", sc.cable.damping_ratio);
    }
    {
      Section g = top.child("guard");
      g.number("max_distance_m", sc.guard.max_distance_m);
      g.number("tilt_margin_rad", sc.guard.tilt_margin_rad);
    }
    {
      Section t = top.child("tool");
      t.number("mass_kg", sc.tool.body.mass_kg);
      if (space) {
        t.point3("inertia_kgm2", sc.space.tool_inertia_kgm2);
        t.point3("initial_position_m", sc.space.tool_initial_position_m);
        t.number("initial_yaw_rad", sc.space.tool_initial_yaw_rad);
        t.number("max_thrust_n", sc.space.tool_max_thrust_n);
        t.number("max_torque_nm", sc.space.tool_max_torque_nm);
      } else {
        for (const char* key : {"initial_yaw_rad", "max_thrust_n", "max_torque_nm"}) t.refuse_if_present(key, 3);
        t.number("inertia_kgm2", sc.tool.body.inertia_kgm2);
      }
      parse_controller_model(t, sc);
      if (!space) t.point("initial_position_m", sc.tool.initial_position_m);
      std::string ctl = "ehgo";
      t.text("controller", ctl);
      const auto kind = core::parse_controller_kind(ctl);
      if (!kind)
        throw std::invalid_argument("scenario.tool.controller = " + quote_value(ctl) + ": must be " + core::controller_names());
      sc.tool.controller = *kind;
      parse_gains(t, "gains", sc.tool.gains);
      {
        // The observer's parameters matter to the EHGO controller only (tandem-tool-uav --controller can
        // still choose it, so they are listed whatever the scenario's controller).
        Section e = t.child("ehgo");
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
        if (list.size() > core::limits::kMaxWaypoints)
          throw std::invalid_argument("scenario.tool.waypoints: " + std::to_string(list.size()) +
                                      " waypoints, at most " + std::to_string(core::limits::kMaxWaypoints));
        double yaw = sc.space.tool_initial_yaw_rad;  // each waypoint's yaw defaults to the previous one
        for (std::size_t i = 0; i < list.size(); ++i) {
          Section w(list[i], "scenario.tool.waypoints[" + std::to_string(i) + "]", nullptr);
          if (space) {
            core::YawWaypoint3 wp;
            if (!w.has("position_m")) throw std::invalid_argument(w.path("position_m") + ": missing");
            w.point3("position_m", wp.waypoint.p_m);
            if (!w.has("duration_s")) throw std::invalid_argument(w.path("duration_s") + ": missing");
            w.number("duration_s", wp.waypoint.duration_s);
            w.number("yaw_rad", yaw);
            wp.yaw_rad = yaw;
            sc.space.waypoints.push_back(wp);
            continue;
          }
          w.refuse_if_present("yaw_rad", 3);
          core::Waypoint wp;
          if (!w.has("position_m")) throw std::invalid_argument(w.path("position_m") + ": missing");
          w.point("position_m", wp.p_m);
          if (!w.has("duration_s")) throw std::invalid_argument(w.path("duration_s") + ": missing");
          w.number("duration_s", wp.duration_s);
          sc.tool.waypoints.push_back(wp);
        }
      } else {
        t.child("waypoints");
        t.defaulted("waypoints");  // none: the tool holds its initial position
      }
    }
    {
      Section b = top.child("base");
      std::string mode = "kinematic";
      b.text("mode", mode);
      if (mode == "kinematic") sc.base.mode = core::BaseMode::kKinematic;
      else if (mode == "dynamic") sc.base.mode = core::BaseMode::kDynamic;
      else throw std::invalid_argument("scenario.base.mode = " + quote_value(mode) + ": must be kinematic or dynamic");
      const bool dynamic = sc.base.mode == core::BaseMode::kDynamic;
      // The dynamic base's keys, read (and listed as defaults) as the planar ones: they matter in dynamic mode.
      if (space) {
        b.point3("hover_position_m", sc.space.base_hover_position_m);
        b.number("hover_yaw_rad", sc.space.base_hover_yaw_rad, dynamic);
        b.number("mass_kg", sc.base.body.mass_kg, dynamic);
        b.point3("inertia_kgm2", sc.space.base_inertia_kgm2, dynamic);
        b.number("max_thrust_n", sc.space.base_max_thrust_n, dynamic);
        b.number("max_torque_nm", sc.space.base_max_torque_nm, dynamic);
        parse_gains(b, "gains", sc.base.gains, dynamic);
        Section d = b.child("disturbance");
        for (std::size_t i = 0; i < 3; ++i)
          parse_disturbance(d, std::string(1, "xyz"[i]), sc.base.mode, sc.space.base_disturbance.axis[i]);
      } else {
        for (const char* key : {"max_thrust_n", "max_torque_nm", "hover_yaw_rad"}) b.refuse_if_present(key, 3);
        b.point("hover_position_m", sc.base.hover_position_m);
        b.number("mass_kg", sc.base.body.mass_kg, dynamic);
        b.number("inertia_kgm2", sc.base.body.inertia_kgm2, dynamic);
        parse_gains(b, "gains", sc.base.gains, dynamic);
        Section d = b.child("disturbance");
        parse_disturbance(d, "x", sc.base.mode, sc.base.disturbance.axis[0]);
        parse_disturbance(d, "y", sc.base.mode, sc.base.disturbance.axis[1]);
        d.refuse_if_present("z", 3);
      }
    }
    {
      Section m = top.child("metrics");
      Vec2 window(sc.metrics.window_start_s, sc.metrics.window_end_s);
      m.point("window_s", window);
      sc.metrics.window_start_s = window.x();
      sc.metrics.window_end_s = window.y();
    }
  }
  core::validate(sc);
  sc.defaults_used = std::move(defaults);
  return sc;
}

}  // namespace

core::Scenario parse_scenario_node(const YAML::Node& root) {
  if (!root || root.IsNull()) throw std::invalid_argument("scenario: empty document");
  return parse_root(root);
}

core::Scenario parse_scenario(const std::string& yaml_text) {
  if (yaml_text.size() > kMaxScenarioBytes)
    throw std::invalid_argument("scenario: " + std::to_string(yaml_text.size()) + " bytes: at most " +
                                std::to_string(kMaxScenarioBytes) + " (1 MiB)");
  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(yaml_text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(std::string("scenario: YAML syntax error: ") + e.what());
  }
  if (docs.size() > 1)
    throw std::invalid_argument("scenario: " + std::to_string(docs.size()) +
                                " YAML documents: a scenario file holds exactly one (the second starts" +
                                line_of(docs[1]) + ")");
  if (docs.empty() || !docs[0] || docs[0].IsNull()) throw std::invalid_argument("scenario: empty document");
  return parse_root(docs[0]);
}

core::Scenario load_scenario(const std::filesystem::path& path) {
  // The size first: an oversized file is refused before a byte of it is read or parsed.
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw std::runtime_error("cannot open scenario file '" + path.string() + "'");
  if (!std::filesystem::is_regular_file(status))
    throw std::invalid_argument(path.string() + ": not a regular file");
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw std::runtime_error("cannot read scenario file '" + path.string() + "': " + ec.message());
  if (size > kMaxScenarioBytes)
    throw std::invalid_argument(path.string() + ": scenario file of " + std::to_string(size) + " bytes: at most " +
                                std::to_string(kMaxScenarioBytes) + " (1 MiB)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open scenario file '" + path.string() + "'");
  // Read at most one byte past the limit, in case the file grew since its size was taken.
  std::string text(kMaxScenarioBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  try {
    return parse_scenario(text);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path.string() + ": " + e.what());
  }
}

std::string join_keys(const std::vector<std::string>& keys) {
  std::string out;
  for (const auto& k : keys) out += (out.empty() ? "" : ", ") + k;
  return out;
}

}  // namespace tandem::io
