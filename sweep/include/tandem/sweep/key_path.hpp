#pragma once
/// @file key_path.hpp
/// Scenario key paths as a sweep file writes them: keys of the scenario file joined by '.', a list element by
/// its index in brackets ("cable.length_m", "tool.ehgo.epsilon_s", "tool.waypoints[0].position_m[1]"). A path
/// is applied to the YAML tree of the base scenario before the tree goes through the one scenario loader
/// (io::parse_scenario), so a swept value is checked exactly like the same value written in a scenario file:
/// a key the loader does not know is refused by the loader, with its message.
#include <cstddef>
#include <string>
#include <variant>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace tandem::sweep {

/// One step of a path: a mapping key or a list index.
using PathStep = std::variant<std::string, std::size_t>;

/// Splits a path into its steps. Throws std::invalid_argument naming the path when it is empty, has an empty
/// key ("tool..mass_kg"), a key with a character other than [A-Za-z0-9_], or a malformed index ("[x]", "[").
std::vector<PathStep> parse_key_path(const std::string& path);

/// Sets the node at path in root (a mapping) to value, creating mappings the tree lacks ("metrics" when the
/// base scenario has no metrics section). Throws std::invalid_argument (without the path: the caller names
/// the entry) when a step meets a value where it needs a mapping or a list, or a list index is out of range.
void set_key(YAML::Node root, const std::vector<PathStep>& path, const YAML::Node& value);

/// True when one path is the other or lies inside it ("tool.ehgo" and "tool.ehgo.epsilon_s"): two entries of
/// a sweep may not set the same key.
bool paths_overlap(const std::vector<PathStep>& a, const std::vector<PathStep>& b);

}  // namespace tandem::sweep
