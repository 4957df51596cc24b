#pragma once
/// @file summary.hpp
/// summary.json of a run folder.
#include <filesystem>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "tandem/core/scenario.hpp"
#include "tandem/io/metrics.hpp"

namespace tandem::io {

/// summary.json: {"scenario", "scenario_hash", "controllers": {name: metrics}, "parameters", ...extra}.
/// Written whole or not at all (write_file_atomically); throws std::runtime_error naming the file and the OS error.
void write_summary(const std::filesystem::path& dir, const core::Scenario& scenario,
                   const std::map<std::string, TrackingMetrics>& per_controller, const nlohmann::json& extra);

}  // namespace tandem::io
