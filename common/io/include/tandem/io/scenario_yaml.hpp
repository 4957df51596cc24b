#pragma once
/// @file scenario_yaml.hpp
/// Scenario files: YAML, every key with its unit in the name, unknown keys rejected.
/// Errors name the key path and value: "scenario.cable.length_m = -1: must be > 0".
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "tandem/core/scenario.hpp"

namespace tandem::io {

/// Largest scenario file [bytes]: refused from its size, before it is read or parsed.
inline constexpr std::size_t kMaxScenarioBytes = 1024 * 1024;

/// Parses and validates. Throws std::invalid_argument (bad key or value, duplicate key, more than one YAML
/// document, more than kMaxScenarioBytes) or std::runtime_error (I/O). Every message names the key as the
/// file writes it ("scenario.tool.gains.k1_per_s2 = -4: must be > 0 and finite"). The keys the file omits
/// (and that matter) are listed in the result's defaults_used.
core::Scenario load_scenario(const std::filesystem::path& path);
core::Scenario parse_scenario(const std::string& yaml_text);

/// "a, b, c" (for the start-up log line that lists defaults_used).
std::string join_keys(const std::vector<std::string>& keys);

/// Canonical JSON of every parameter (as used; the summary's "parameters").
nlohmann::json scenario_to_json(const core::Scenario& s);

/// 16 hex digits: FNV-1a 64 of text (the identity of a scenario or a sweep).
std::string fnv1a64_hex(std::string_view text);

/// 16 hex digits: FNV-1a 64 of the canonical JSON. Equal scenarios give equal hashes on every host.
std::string scenario_hash(const core::Scenario& s);

}  // namespace tandem::io
