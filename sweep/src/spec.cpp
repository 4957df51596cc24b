// The sweep file's parser: its own keys and forms only. What a scenario key may be set to is the scenario
// loader's business (plan.cpp applies every value to the base scenario and loads it).
#include "tandem/sweep/spec.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <stdexcept>
#include <system_error>

#include "node_budget.hpp"
#include "tandem/sweep/draws.hpp"

namespace tandem::sweep {

namespace {

// A value in a message: at most 40 bytes, control bytes as '?'.
std::string shown(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size() && i < 40; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    out += (c < 0x20 || c == 0x7f) ? '?' : static_cast<char>(c);
  }
  return "'" + out + (text.size() > 40 ? "\u2026'" : "'");
}

std::string node_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  if (n.IsNull()) return "null";
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

std::optional<double> scalar_number(const YAML::Node& n) {
  if (!n.IsScalar()) return std::nullopt;
  const std::string& s = n.Scalar();
  double v = 0.0;
  const char* end = s.data() + s.size();
  const auto r = std::from_chars(s.data() + (!s.empty() && s[0] == '+' ? 1 : 0), end, v);
  if (r.ec != std::errc() || r.ptr != end || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::string line_of(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.line >= 0 ? " (line " + std::to_string(m.line + 1) + ")" : "";
}

class Parser {
 public:
  explicit Parser(std::filesystem::path file) : file_(std::move(file)) {}

  // The runs so far times n, each at most kMaxRuns (no overflow in 64 bits): refused past kMaxRuns, before the
  // entry's values are made.
  void count_runs(std::int64_t n, const std::string& entry, const std::string& what) {
    const std::int64_t total = runs_ * n;
    if (total > kMaxRuns)
      fail(entry, what + " make " + std::to_string(total) + " runs: at most " + std::to_string(kMaxRuns));
    runs_ = total;
  }
  std::int64_t runs() const { return runs_; }

  // A sweep is over one dimension, its base scenario's: the runner, the metrics and the keys are that dimension's.
  void refuse_dimension(const std::string& key, const std::string& entry) const {
    if (key == "dimension")
      fail(entry, "the key 'dimension' cannot be set or swept: a sweep is over one dimension, its base "
                  "scenario's (write a sweep per dimension, each on a scenario of that dimension)");
  }

  [[noreturn]] void fail(const std::string& entry, const std::string& why) const {
    throw std::invalid_argument(file_.string() + ": " + entry + ": " + why);
  }

  // yaml-cpp keeps the first of two equal keys silently: a sweep refuses them, anywhere in the file.
  void check_duplicates(const YAML::Node& n, const std::string& where) const {
    if (n.IsMap()) {
      std::set<std::string> seen;
      for (const auto& kv : n) {
        if (!kv.first.IsScalar()) fail(where.empty() ? "sweep" : where, "a key must be a plain word" + line_of(kv.first));
        const std::string key = kv.first.Scalar();
        const std::string path = where.empty() ? key : where + "." + key;
        if (!seen.insert(key).second) fail(path, "duplicate key" + line_of(kv.first));
        check_duplicates(kv.second, path);
      }
    } else if (n.IsSequence()) {
      for (std::size_t i = 0; i < n.size(); ++i) check_duplicates(n[i], where + "[" + std::to_string(i) + "]");
    }
  }

  // Keys of a mapping entry must be among `allowed`.
  void only_keys(const YAML::Node& n, const std::string& entry, const std::set<std::string>& allowed) const {
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    for (const auto& kv : n)
      if (!allowed.count(kv.first.Scalar())) fail(entry, shown(kv.first.Scalar()) + ": unknown key (expected " + list + ")");
  }

  double number(const YAML::Node& n, const std::string& entry, const std::string& what) const {
    const auto v = scalar_number(n);
    if (!v) fail(entry, what + " = " + shown(node_text(n)) + ": must be a finite number");
    return *v;
  }

  std::int64_t integer(const YAML::Node& n, const std::string& entry, const std::string& what, std::int64_t lo,
                       std::int64_t hi) const {
    const auto v = scalar_number(n);
    if (!v || *v != std::floor(*v) || *v < static_cast<double>(lo) || *v > static_cast<double>(hi))
      fail(entry, what + " = " + shown(node_text(n)) + ": must be an integer in " + std::to_string(lo) + ".." +
                      std::to_string(hi));
    return static_cast<std::int64_t>(*v);
  }

  std::vector<PathStep> key_path(const std::string& key, const std::string& entry) const {
    try {
      return parse_key_path(key);
    } catch (const std::invalid_argument& e) {
      fail(entry, e.what());
    }
  }

  std::vector<Value> value_list(const YAML::Node& n, const std::string& entry, bool unique) const {
    if (!n.IsSequence()) fail(entry, "values must be a list");
    if (n.size() == 0) fail(entry, "empty axis: the list has no values");
    std::vector<Value> out;
    std::set<std::string> seen;
    for (std::size_t i = 0; i < n.size(); ++i) {
      if (n[i].IsNull()) fail(entry, "value [" + std::to_string(i) + "] is empty");
      out.push_back(value_of(n[i]));
      if (unique && !seen.insert(out.back().text).second)
        fail(entry, "value " + shown(out.back().text) + " appears twice");
    }
    return out;
  }

  Axis axis(const std::string& key, const YAML::Node& n, const std::string& entry) {
    Axis a;
    a.entry = entry;
    a.key = key;
    if (n.IsMap() && n["keys"]) {
      const YAML::Node keys = n["keys"];
      if (!keys.IsSequence() || keys.size() == 0) fail(entry, "keys must be a list of key paths (at least one)");
      for (const auto& k : keys) {
        if (!k.IsScalar()) fail(entry, "keys must be a list of key paths");
        a.keys.push_back(k.Scalar());
      }
    } else {
      a.keys = {key};
    }
    for (const auto& k : a.keys) {
      refuse_dimension(k, entry);
      a.paths.push_back(key_path(k, entry));
    }
    const auto count_values = [&](const YAML::Node& list) {
      if (list.IsSequence() && list.size() > 0) count_runs(static_cast<std::int64_t>(list.size()), entry, std::to_string(list.size()) + " values");
    };
    if (n.IsSequence()) {
      count_values(n);
      a.values = value_list(n, entry, true);
      return a;
    }
    if (!n.IsMap()) fail(entry, "must be a list of values, {values: [...], scale: ...} or {from, to, steps, scale}");
    if (n["scale"]) {
      const std::string s = n["scale"].IsScalar() ? n["scale"].Scalar() : node_text(n["scale"]);
      if (s == "log") a.scale = Scale::kLog;
      else if (s != "linear") fail(entry, "scale = " + shown(s) + ": must be linear or log");
    }
    if (n["values"]) {
      only_keys(n, entry, {"keys", "values", "scale"});
      count_values(n["values"]);
      a.values = value_list(n["values"], entry, true);
      if (a.scale == Scale::kLog)
        for (const auto& v : a.values)
          if (!v.number || !(*v.number > 0.0)) fail(entry, "value " + shown(v.text) + ": a log axis needs numbers > 0");
      return a;
    }
    only_keys(n, entry, {"keys", "from", "to", "steps", "scale"});
    for (const char* k : {"from", "to", "steps"})
      if (!n[k]) fail(entry, std::string("a range needs from, to and steps (") + k + " is missing)");
    const double from = number(n["from"], entry, "from");
    const double to = number(n["to"], entry, "to");
    const std::int64_t steps = integer(n["steps"], entry, "steps", 2, kMaxRuns);
    if (from == to) fail(entry, "from = to = " + number_value(from).text + ": an empty range (write one value as a list)");
    if (a.scale == Scale::kLog && !(from > 0.0 && to > 0.0)) fail(entry, "a log range needs from and to > 0");
    count_runs(steps, entry, std::to_string(steps) + " values");
    for (std::int64_t i = 0; i < steps; ++i) {
      const double f = static_cast<double>(i) / static_cast<double>(steps - 1);
      // Log steps in decades: 10^(log10 from + f (log10 to - log10 from)) lands exactly on the powers of ten.
      double v = a.scale == Scale::kLog ? std::pow(10.0, std::log10(from) + (std::log10(to) - std::log10(from)) * f)
                                        : from + (to - from) * f;
      // Rounded to 12 significant digits, so that 0 to 0.3 in 7 steps gives 0.05, 0.1, ... and not
      // 0.09999999999999999: the value written in results.csv is the value the run used, and reads well.
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.12g", v);
      v = std::strtod(buf, nullptr);
      if (i == 0) v = from;
      if (i == steps - 1) v = to;
      if (!a.values.empty() && v == *a.values.back().number)
        fail(entry, std::to_string(steps) + " steps are too many for the range: two values are equal");
      a.values.push_back(number_value(v));
    }
    return a;
  }

  // A distribution, or {scale: <distribution>, of: [numbers]}: the list scaled by one drawn factor > 0.
  Distribution varied(const YAML::Node& n, const std::string& entry) const {
    if (!n.IsMap() || !n["scale"]) return distribution(n, entry);
    only_keys(n, entry, {"scale", "of"});
    Distribution d = distribution(n["scale"], entry);
    if (d.kind == Distribution::Kind::kChoice) fail(entry, "scale must be a uniform or a normal factor");
    if (!(d.lo > 0.0)) fail(entry, "scale factor's lower bound " + number_value(d.lo).text + ": must be > 0");
    const YAML::Node of = n["of"];
    if (!of || !of.IsSequence() || of.size() == 0) fail(entry, "scale needs of: the list of numbers it scales");
    for (std::size_t i = 0; i < of.size(); ++i) d.of.push_back(number(of[i], entry, "of[" + std::to_string(i) + "]"));
    return d;
  }

  Distribution distribution(const YAML::Node& n, const std::string& entry) const {
    if (!n.IsMap() || n.size() != 1)
      fail(entry, "must be one of {uniform: [lo, hi]}, {normal: {mean, std, min, max}}, {choice: [...]}");
    const std::string kind = n.begin()->first.Scalar();
    const YAML::Node body = n.begin()->second;
    Distribution d;
    if (kind == "uniform") {
      d.kind = Distribution::Kind::kUniform;
      if (!body.IsSequence() || body.size() != 2) fail(entry, "uniform must be a list [lo, hi]");
      d.lo = number(body[0], entry, "uniform lo");
      d.hi = number(body[1], entry, "uniform hi");
      if (d.lo > d.hi) fail(entry, "inverted range: uniform [" + number_value(d.lo).text + ", " + number_value(d.hi).text + "] (lo > hi)");
      if (d.lo == d.hi) fail(entry, "empty range: uniform [" + number_value(d.lo).text + ", " + number_value(d.hi).text + "]");
    } else if (kind == "normal") {
      d.kind = Distribution::Kind::kNormal;
      if (!body.IsMap()) fail(entry, "normal must be a mapping {mean, std, min, max}");
      only_keys(body, entry, {"mean", "std", "min", "max"});
      for (const char* k : {"mean", "std"})
        if (!body[k]) fail(entry, std::string("normal needs ") + k);
      if (!body["min"] || !body["max"])
        fail(entry, "normal without bounds: min and max are required (an unbounded normal can draw any value, "
                    "such as a negative mass)");
      d.mean = number(body["mean"], entry, "mean");
      d.std = number(body["std"], entry, "std");
      d.lo = number(body["min"], entry, "min");
      d.hi = number(body["max"], entry, "max");
      if (!(d.std > 0.0)) fail(entry, "std = " + number_value(d.std).text + ": must be > 0");
      if (d.lo > d.hi) fail(entry, "inverted range: min = " + number_value(d.lo).text + " > max = " + number_value(d.hi).text);
      if (d.lo == d.hi) fail(entry, "empty range: min = max = " + number_value(d.lo).text);
      if (!(truncated_normal_mass(d.mean, d.std, d.lo, d.hi) > 1e-12))
        fail(entry, "[min, max] lies so far in the normal's tail that it holds no probability");
    } else if (kind == "choice") {
      d.kind = Distribution::Kind::kChoice;
      d.choices = value_list(body, entry, false);
    } else {
      fail(entry, shown(kind) + ": unknown distribution (expected uniform, normal or choice)");
    }
    return d;
  }

 private:
  std::filesystem::path file_;
  std::int64_t runs_{1};  // the product of the sizes of the axes read so far
};

}  // namespace

Value value_of(const YAML::Node& node) {
  Value v;
  v.node = YAML::Clone(node);
  v.text = node_text(node);
  v.number = scalar_number(node);
  return v;
}

Value number_value(double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  Value v;
  v.text.assign(buf, r.ptr);
  v.node = YAML::Node(v.text);
  v.number = x;
  return v;
}

bool Axis::numeric() const {
  for (const auto& v : values)
    if (!v.number) return false;
  return true;
}

std::int64_t SweepSpec::grid_points() const {
  std::int64_t n = 1;
  for (const auto& a : grid) n *= static_cast<std::int64_t>(a.values.size());
  return n;
}

std::int64_t SweepSpec::draws_per_point() const { return monte_carlo ? monte_carlo->runs : 1; }

SweepSpec parse_sweep(const std::string& text, const std::filesystem::path& file) {
  Parser p(file);
  if (text.size() > kMaxSweepFileBytes)
    p.fail("sweep", std::to_string(text.size()) + " bytes: at most " + std::to_string(kMaxSweepFileBytes) + " (1 MiB)");
  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(text);
  } catch (const YAML::Exception& e) {
    p.fail("sweep", std::string("YAML syntax error: ") + e.what());
  }
  if (docs.size() > 1) p.fail("sweep", std::to_string(docs.size()) + " YAML documents: a sweep file holds one");
  if (docs.empty() || !docs[0].IsMap()) p.fail("sweep", "must be a mapping (scenario, grid, monte_carlo, ...)");
  if (const auto line = line_past_node_budget(text, kMaxSweepNodes))
    p.fail("sweep", "YAML aliases expand the file to more than " + std::to_string(kMaxSweepNodes) + " nodes" +
                        (*line > 0 ? " (line " + std::to_string(*line) + ")" : std::string()) +
                        ": write the values out, or alias less");
  const YAML::Node root = docs[0];
  p.check_duplicates(root, "");
  p.only_keys(root, "sweep", {"scenario", "name", "set", "grid", "controllers", "monte_carlo", "limits"});

  SweepSpec s;
  s.file = file;
  if (!root["scenario"] || !root["scenario"].IsScalar() || root["scenario"].Scalar().empty())
    p.fail("scenario", "missing: the base scenario file, relative to the sweep file");
  s.scenario_entry = root["scenario"].Scalar();
  const std::filesystem::path entry(s.scenario_entry);
  s.scenario_path = entry.is_absolute() ? entry : file.parent_path() / entry;
  s.name = file.stem().string();
  if (root["name"]) {
    if (!root["name"].IsScalar() || root["name"].Scalar().empty()) p.fail("name", "must be a non-empty string");
    s.name = root["name"].Scalar();
  }
  if (root["set"]) {
    if (!root["set"].IsMap()) p.fail("set", "must be a mapping of key paths to values");
    for (const auto& kv : root["set"]) {
      const std::string key = kv.first.Scalar(), entry_name = "set '" + key + "'";
      p.refuse_dimension(key, entry_name);
      if (kv.second.IsNull()) p.fail(entry_name, "has no value");
      s.set.push_back({entry_name, key, p.key_path(key, entry_name), value_of(kv.second)});
    }
  }
  if (root["grid"]) {
    if (!root["grid"].IsMap() || root["grid"].size() == 0) p.fail("grid", "must be a mapping of key paths to axes");
    for (const auto& kv : root["grid"]) {
      const std::string key = kv.first.Scalar();
      s.grid.push_back(p.axis(key, kv.second, "grid axis '" + key + "'"));
    }
  }
  if (root["controllers"]) {
    Axis a;
    a.entry = "controllers";
    a.key = "tool.controller";
    a.keys = {a.key};
    a.paths = {parse_key_path(a.key)};
    const YAML::Node list = root["controllers"];
    if (list.IsSequence() && list.size() > 0)
      p.count_runs(static_cast<std::int64_t>(list.size()), "controllers", std::to_string(list.size()) + " values");
    a.values = p.value_list(list, "controllers", true);
    s.grid.push_back(std::move(a));
  }
  if (root["monte_carlo"]) {
    const YAML::Node mc = root["monte_carlo"];
    if (!mc.IsMap()) p.fail("monte_carlo", "must be a mapping {runs, seed, vary}");
    p.only_keys(mc, "monte_carlo", {"runs", "seed", "vary"});
    MonteCarlo m;
    if (!mc["runs"]) p.fail("monte_carlo", "runs is missing");
    m.runs = p.integer(mc["runs"], "monte_carlo", "runs", 1, kMaxRuns);
    const std::int64_t points = p.runs();
    p.count_runs(m.runs, "monte_carlo", std::to_string(m.runs) + " runs at each of " + std::to_string(points) + " grid points");
    if (!mc["seed"]) p.fail("monte_carlo", "seed is missing: every draw comes from an explicit seed");
    const YAML::Node seed = mc["seed"];
    const std::string st = seed.IsScalar() ? seed.Scalar() : node_text(seed);
    const auto r = std::from_chars(st.data(), st.data() + st.size(), m.seed);
    if (st.empty() || r.ec != std::errc() || r.ptr != st.data() + st.size())
      p.fail("monte_carlo", "seed = " + shown(st) + ": must be an integer in 0..18446744073709551615");
    if (!mc["vary"] || !mc["vary"].IsMap() || mc["vary"].size() == 0)
      p.fail("monte_carlo.vary", "must be a mapping of key paths to distributions (at least one)");
    for (const auto& kv : mc["vary"]) {
      const std::string key = kv.first.Scalar(), entry_name = "monte_carlo.vary '" + key + "'";
      p.refuse_dimension(key, entry_name);
      m.vary.push_back({entry_name, key, p.key_path(key, entry_name), p.varied(kv.second, entry_name)});
    }
    s.monte_carlo = std::move(m);
  }
  if (root["limits"]) {
    const YAML::Node l = root["limits"];
    if (!l.IsMap()) p.fail("limits", "must be a mapping {max_error_m}");
    p.only_keys(l, "limits", {"max_error_m"});
    if (l["max_error_m"]) {
      s.limits.max_error_m = p.number(l["max_error_m"], "limits", "max_error_m");
      if (!(s.limits.max_error_m > 0.0)) p.fail("limits", "max_error_m must be > 0");
    }
  }
  if (s.grid.empty() && !s.monte_carlo) p.fail("sweep", "nothing to sweep: give a grid, controllers or monte_carlo");

  // No two entries may set one key (nor one key and a key inside it).
  std::vector<std::pair<std::string, const std::vector<PathStep>*>> entries;
  for (const auto& f : s.set) entries.emplace_back(f.entry, &f.path);
  for (const auto& a : s.grid)
    for (const auto& path : a.paths) entries.emplace_back(a.entry, &path);
  if (s.monte_carlo)
    for (const auto& v : s.monte_carlo->vary) entries.emplace_back(v.entry, &v.path);
  for (std::size_t i = 0; i < entries.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (paths_overlap(*entries[i].second, *entries[j].second))
        p.fail(entries[i].first, "sets the same key as " + (entries[i].first == entries[j].first ? "itself" : entries[j].first));
  // Column names: one each, none a results column of its own.
  std::set<std::string> names;
  const std::set<std::string> reserved = {"run", "status", "event_step", "steps", "rms_error_m", "max_error_m",
                                          "rms_error_5_10_m", "rms_error_window_m", "final_error_m", "peak_tension_n",
                                          "peak_thrust_n", "peak_tilt_rad", "reason"};
  for (const auto& a : s.grid)
    if (reserved.count(a.key) || !names.insert(a.key).second) p.fail(a.entry, "the name is taken by another column");
  if (s.monte_carlo)
    for (const auto& v : s.monte_carlo->vary)
      if (!names.insert(v.key).second) p.fail(v.entry, "the name is taken by another column");
  return s;
}

SweepSpec load_sweep(const std::filesystem::path& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw std::runtime_error("cannot read sweep file '" + path.string() + "': " + ec.message());
  if (size > kMaxSweepFileBytes)
    throw std::invalid_argument(path.string() + ": sweep file of " + std::to_string(size) + " bytes: at most 1 MiB");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open sweep file '" + path.string() + "'");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return parse_sweep(text, path);
}

}  // namespace tandem::sweep
