#include "tandem/io/scenario_yaml.hpp"
#include "tandem/io/scenario_node.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <type_traits>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "tandem/core/limits.hpp"
#include "tandem/core/scenario_keys.hpp"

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
  // A moved-from section checks nothing (the walk keeps its open sections on a stack).
  Section(Section&& o) noexcept
      : node_(o.node_), path_(std::move(o.path_)), defaults_(o.defaults_), present_(o.present_), used_(std::move(o.used_)) {
    o.present_ = false;
  }
  Section(const Section&) = delete;
  Section& operator=(const Section&) = delete;
  Section& operator=(Section&&) = delete;
  ~Section() noexcept(false) {
    if (std::uncaught_exceptions() == 0) close();
  }
  /// Refuses the keys nothing read (unknown keys); then checks nothing more.
  void close() {
    if (!present_) return;
    present_ = false;
    for (const auto& kv : node_) {
      const std::string key = kv.first.Scalar();
      if (!used_.count(key))
        throw std::invalid_argument(path_ + "." + bounded(key) + ": unknown key");
    }
  }
  bool present() const { return present_; }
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
  void refuse_if_present(const std::string& key, core::Dims its_dims) {
    if (!has(key)) return;
    bad(path(key), get(key),
        its_dims == core::Dims::kSpatial ? "only in a 3-D scenario (dimension: 3)" : "planar only: not valid with dimension: 3");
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

// The structured keys, each with its own reader.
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

// A waypoint's position_m in its form: [x, y] or [x, y, z].
void read_position(Section& w, core::Vec2& p) { w.point("position_m", p); }
void read_position(Section& w, core::Vec3& p) { w.point3("position_m", p); }
core::Vec2& position_of(core::Waypoint& wp) { return wp.p_m; }
core::Vec3& position_of(core::YawWaypoint3& wp) { return wp.waypoint.p_m; }
double& duration_of(core::Waypoint& wp) { return wp.duration_s; }
double& duration_of(core::YawWaypoint3& wp) { return wp.waypoint.duration_s; }

// tool.waypoints: a list of {position_m, duration_s} (3-D: and yaw_rad, each waypoint's defaulting to the previous
// one's, the first's to tool.initial_yaw_rad). A waypoint's key of the other dimension is refused.
template <class W>
void parse_waypoints(Section& t, std::vector<W>& out, const core::Scenario& sc) {
  if (!t.has("waypoints")) {
    t.child("waypoints");
    return t.defaulted("waypoints");  // none: the tool holds its initial position
  }
  const YAML::Node list = t.get("waypoints");
  if (!list.IsSequence()) bad("scenario.tool.waypoints", list, "must be a list");
  if (list.size() > core::limits::kMaxWaypoints)
    throw std::invalid_argument("scenario.tool.waypoints: " + std::to_string(list.size()) + " waypoints, at most " +
                                std::to_string(core::limits::kMaxWaypoints));
  double yaw = sc.space.tool_initial_yaw_rad;
  for (std::size_t i = 0; i < list.size(); ++i) {
    Section w(list[i], "scenario.tool.waypoints[" + std::to_string(i) + "]", nullptr);
    for (const core::PartKey& k : core::waypoint_keys())
      if (!core::has_dimension(k.dims, sc.dimension)) w.refuse_if_present(std::string(k.key), k.dims);
    W wp;
    if (!w.has("position_m")) throw std::invalid_argument(w.path("position_m") + ": missing");
    read_position(w, position_of(wp));
    if (!w.has("duration_s")) throw std::invalid_argument(w.path("duration_s") + ": missing");
    w.number("duration_s", duration_of(wp));
    if constexpr (std::is_same_v<W, core::YawWaypoint3>) {
      w.number("yaw_rad", yaw);
      wp.yaw_rad = yaw;
    }
    out.push_back(wp);
  }
}

// One of a row's names ("scenario.tool.controller = 'x': must be sf or ehgo").
void parse_choice(Section& sec, const std::string& key, const core::Choice& c, core::Scenario& sc) {
  if (!sec.has(key)) return sec.defaulted(key);
  std::string name;
  sec.text(key, name);
  for (std::size_t i = 0; i < c.names.size(); ++i)
    if (c.names[i] == name) return c.set(sc, static_cast<int>(i));
  std::string names;
  for (std::size_t i = 0; i < c.names.size(); ++i)
    names += (i == 0 ? "" : i + 1 == c.names.size() ? " or " : ", ") + std::string(c.names[i]);
  throw std::invalid_argument(sec.path(key) + " = " + quote_value(name) + ": must be " + names);
}

// Reads row r's key from its section, by the key's form; records its default when it matters.
void read_row(const core::KeyRow& r, Section& sec, const std::string& key, core::Scenario& sc) {
  bool matters = true;
  if (r.matters == core::Matters::kDynamicBase) matters = sc.base.mode == core::BaseMode::kDynamic;
  if (r.matters == core::Matters::kSectionGiven) matters = sec.present();
  std::visit(
      [&](const auto& f) {
        using F = std::decay_t<decltype(f)>;
        if constexpr (std::is_same_v<F, core::Number>) sec.number(key, f.f.ref(sc), matters);
        else if constexpr (std::is_same_v<F, core::Integer>) sec.integer(key, f.f.ref(sc));
        else if constexpr (std::is_same_v<F, core::Text>) sec.text(key, f.f.ref(sc), matters);
        else if constexpr (std::is_same_v<F, core::Point2>) sec.point(key, f.f.ref(sc));
        else if constexpr (std::is_same_v<F, core::Point3>) sec.point3(key, f.f.ref(sc), matters);
        else if constexpr (std::is_same_v<F, core::Believed>) {
          if (!sec.has(key)) return sec.defaulted(key, matters);
          double v = 0.0;
          sec.number(key, v);
          f.f.ref(sc) = v;
        } else if constexpr (std::is_same_v<F, core::Believed3>) {
          if (!sec.has(key)) return sec.defaulted(key, matters);
          Vec3 v = Vec3::Zero();
          sec.point3(key, v);
          f.f.ref(sc) = v;
        } else if constexpr (std::is_same_v<F, core::Choice>) parse_choice(sec, key, f, sc);
        else if constexpr (std::is_same_v<F, core::Interval>) {
          Vec2 window(f.start.ref(sc), f.end.ref(sc));
          sec.point(key, window);
          f.start.ref(sc) = window.x();
          f.end.ref(sc) = window.y();
        } else if constexpr (std::is_same_v<F, core::Axis>) parse_disturbance(sec, key, sc.base.mode, f.f.ref(sc));
        else parse_waypoints(sec, f.f.ref(sc), sc);
      },
      r.field);
}

// The sections open on the way to a key: a walk of the table's rows opens each row's sections and closes those
// the next row leaves (a closed section refuses its unknown keys), so each mapping is checked as soon as it is read.
class OpenSections {
 public:
  explicit OpenSections(Section& top) : top_(top) {}
  /// The section holding `path`'s last key, and that key.
  Section& parent_of(std::string_view path, std::string* key) {
    std::vector<std::string> parts;
    for (auto dot = path.find('.'); dot != std::string_view::npos; dot = path.find('.')) {
      parts.emplace_back(path.substr(0, dot));
      path.remove_prefix(dot + 1);
    }
    *key = std::string(path);
    std::size_t common = 0;
    while (common < parts.size() && common < names_.size() && parts[common] == names_[common]) ++common;
    close_to(common);
    for (std::size_t i = common; i < parts.size(); ++i) {
      Section& parent = open_.empty() ? top_ : *open_.back();
      open_.push_back(std::make_unique<Section>(parent.child(parts[i])));
      names_.push_back(parts[i]);
    }
    return open_.empty() ? top_ : *open_.back();
  }
  /// Closes every open section, innermost first.
  void close_to(std::size_t depth) {
    while (open_.size() > depth) {
      open_.back()->close();  // before the pop: a unique_ptr's destructor may not throw
      open_.pop_back();
      names_.pop_back();
    }
  }

 private:
  Section& top_;
  std::vector<std::unique_ptr<Section>> open_;
  std::vector<std::string> names_;
};

core::Scenario parse_root(const YAML::Node& root) {
  core::Scenario sc;
  std::vector<std::string> defaults;
  {
    Section top(root, "scenario", &defaults);
    // The dimension first: it chooses the rows (a key of the other dimension is refused).
    if (top.has("dimension")) {
      const YAML::Node n = top.get("dimension");
      const double v = Section::as_number(n, "scenario.dimension");
      if (v != 2.0 && v != 3.0) bad("scenario.dimension", n, "must be 2 (planar) or 3");
      sc.dimension = static_cast<int>(v);
    }
    OpenSections open(top);
    for (const core::KeyRow& r : core::scenario_keys()) {
      if (r.matters == core::Matters::kNever) continue;  // the dimension, read above
      std::string key;
      if (core::has_dimension(r.dims, sc.dimension)) {
        read_row(r, open.parent_of(r.path, &key), key, sc);
      } else if (!core::find_key(r.path, sc.dimension)) {
        open.parent_of(r.path, &key).refuse_if_present(key, r.dims);
      }
    }
    open.close_to(0);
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
