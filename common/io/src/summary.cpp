#include "tandem/io/summary.hpp"

#include "tandem/io/out_file.hpp"
#include "tandem/io/scenario_yaml.hpp"

namespace tandem::io {

void write_summary(const std::filesystem::path& dir, const core::Scenario& scenario,
                   const std::map<std::string, TrackingMetrics>& per_controller, const nlohmann::json& extra) {
  nlohmann::json j;
  j["scenario"] = scenario.name;
  j["scenario_hash"] = scenario_hash(scenario);
  nlohmann::json ctl = nlohmann::json::object();
  for (const auto& [name, m] : per_controller) ctl[name] = to_json(m);
  j["controllers"] = ctl;
  if (per_controller.count("sf") && per_controller.count("ehgo") && per_controller.at("sf").tracked() &&
      per_controller.at("ehgo").tracked() && per_controller.at("ehgo").rms_error_m > 0.0) {
    j["sf_over_ehgo_rms_ratio"] = per_controller.at("sf").rms_error_m / per_controller.at("ehgo").rms_error_m;
  }
  j["parameters"] = scenario_to_json(scenario);
  j["defaults_used"] = scenario.defaults_used;
  for (auto it = extra.begin(); extra.is_object() && it != extra.end(); ++it) j[it.key()] = it.value();
  write_file_atomically(dir / "summary.json", j.dump(2) + "\n");
}

}  // namespace tandem::io
