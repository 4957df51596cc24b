#pragma once
/// @file scenario_node.hpp
/// The scenario loader's entry point for a scenario already read into a YAML tree (tandem-sweep edits the base
/// scenario's tree for each run): the same parse and checks as load_scenario, with the same messages, without
/// the text round trip. Apart from scenario_yaml.hpp so that the loader's other users do not see yaml-cpp.
#include <yaml-cpp/yaml.h>

#include "tandem/core/scenario.hpp"

namespace tandem::io {

/// Parses and validates root, a scenario's top-level mapping. Throws std::invalid_argument like parse_scenario.
core::Scenario parse_scenario_node(const YAML::Node& root);

}  // namespace tandem::io
