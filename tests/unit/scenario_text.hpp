#pragma once
// Scenario files as text for the scenario tests: a committed file of deploy/scenarios/, the same with one
// pattern replaced, and the error a text's parse throws.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>

#include "tandem/io/scenario_yaml.hpp"

namespace tandem::test {

/// deploy/scenarios/<file> of the source tree.
inline std::string scenario_text(const char* file) {
  std::ifstream f(std::string(TANDEM_SOURCE_DIR) + "/deploy/scenarios/" + file);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// `text` with the first match of `pattern` replaced; a pattern that matches nothing fails the test.
inline std::string replace_first(const std::string& text, const std::string& pattern, const std::string& replacement) {
  const std::string out = std::regex_replace(text, std::regex(pattern), replacement, std::regex_constants::format_first_only);
  EXPECT_NE(out, text) << "pattern not found: " << pattern;
  return out;
}

/// What parsing `yaml` throws (std::invalid_argument), "" when it parses.
inline std::string scenario_error(const std::string& yaml) {
  try {
    io::parse_scenario(yaml);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace tandem::test
