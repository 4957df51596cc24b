// The sweep's canonical JSON (sweep.json's "sweep"; its hash identifies the sweep).
#include "tandem/sweep/spec.hpp"

namespace tandem::sweep {

nlohmann::json to_json(const SweepSpec& s) {
  const auto texts = [](const std::vector<Value>& vs) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& v : vs) a.push_back(v.text);
    return a;
  };
  nlohmann::json j = {{"name", s.name}, {"scenario", s.scenario_entry}};
  j["set"] = nlohmann::json::object();
  for (const auto& f : s.set) j["set"][f.key] = f.value.text;
  j["grid"] = nlohmann::json::array();
  for (const auto& a : s.grid)
    j["grid"].push_back({{"key", a.key}, {"keys", a.keys}, {"scale", a.scale == Scale::kLog ? "log" : "linear"},
                         {"values", texts(a.values)}});
  if (s.monte_carlo) {
    nlohmann::json vary = nlohmann::json::array();
    for (const auto& v : s.monte_carlo->vary) {
      const Distribution& d = v.dist;
      nlohmann::json e = {{"key", v.key}};
      if (d.kind == Distribution::Kind::kUniform) e["uniform"] = {d.lo, d.hi};
      else if (d.kind == Distribution::Kind::kNormal) e["normal"] = {{"mean", d.mean}, {"std", d.std}, {"min", d.lo}, {"max", d.hi}};
      else e["choice"] = texts(d.choices);
      if (!d.of.empty()) e["scale_of"] = d.of;  // the factor above scales this list
      vary.push_back(e);
    }
    j["monte_carlo"] = {{"runs", s.monte_carlo->runs}, {"seed", s.monte_carlo->seed}, {"vary", vary}};
  }
  j["limits"] = {{"max_error_m", s.limits.max_error_m}};
  return j;
}

}  // namespace tandem::sweep
