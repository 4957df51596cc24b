#pragma once
/// @file scenario_yaml.hpp
/// Scenario files: YAML, every key with its unit in the name, unknown keys rejected.
/// Errors name the key path and value: "scenario.cable.length_m = -1: must be > 0".
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "tandem/core/scenario.hpp"

namespace tandem::io {

/// Parses and validates. Throws std::invalid_argument (bad key or value) or std::runtime_error (I/O).
core::Scenario load_scenario(const std::filesystem::path& path);
core::Scenario parse_scenario(const std::string& yaml_text);

/// Canonical JSON of every parameter (as used; the summary's "parameters").
nlohmann::json scenario_to_json(const core::Scenario& s);

/// 16 hex digits: FNV-1a 64 of the canonical JSON. Equal scenarios give equal hashes on every host.
std::string scenario_hash(const core::Scenario& s);

}  // namespace tandem::io
