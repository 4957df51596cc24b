// The sweep's key paths against the scenario's key table (tandem/core/scenario_keys.hpp): spec.hpp's
// check_scenario_keys, apart from spec.cpp (the sweep file's own keys and forms).
#include <stdexcept>
#include <string>

#include "tandem/core/scenario_keys.hpp"
#include "tandem/sweep/spec.hpp"

namespace tandem::sweep {

void check_scenario_keys(const SweepSpec& s, int dimension) {
  const auto check = [&](const std::string& entry, const std::string& key) {
    const auto fail = [&](const std::string& why) {
      throw std::invalid_argument(s.file.string() + ": " + entry + ": scenario." + key + ": " + why);
    };
    switch (core::classify_key_path(key, dimension)) {
      case core::PathKind::kKnown: return;
      case core::PathKind::kUnknown:
        // A path past a key's value ("cable.length_m.x"): set_key says what the key is.
        for (auto dot = key.find('.'); dot != std::string::npos; dot = key.find('.', dot + 1))
          if (core::find_key(key.substr(0, dot), dimension)) return;
        return fail("unknown key");
      case core::PathKind::kOtherDimension:
        return fail("not a key of a dimension: " + std::to_string(dimension) +
                    " scenario (a sweep is over one dimension, its base scenario's)");
    }
  };
  for (const auto& f : s.set) check(f.entry, f.key);
  for (const auto& a : s.grid)
    for (const auto& k : a.keys) check(a.entry, k);
  if (s.monte_carlo)
    for (const auto& v : s.monte_carlo->vary) check(v.entry, v.key);
}

}  // namespace tandem::sweep
