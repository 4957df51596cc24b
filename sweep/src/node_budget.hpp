#pragma once
// The size of a sweep file's YAML as a walk of its tree meets it (spec.cpp refuses a file past kMaxSweepNodes).
#include <cstdint>
#include <optional>
#include <string>

namespace tandem::sweep {

/// Walks the parser's events of `text` (linear in the text, no tree) counting its nodes, each alias as the nodes
/// of its anchor's node. nullopt when they stay within `budget`, else the line (1-based; 0 when unknown) of the
/// node that passed it. Call on text that parses.
std::optional<int> line_past_node_budget(const std::string& text, std::uint64_t budget);

}  // namespace tandem::sweep
