#pragma once
/// @file shard.hpp
/// --shard I/N: the runs whose id is I-1 modulo N. Round robin rather than blocks: the grid's expensive corner
/// (a short control period, say) is spread over every shard. Every run is in exactly one of the N shards.
#include <cstdint>
#include <string>

namespace tandem::sweep {

struct Shard {
  std::int64_t index{1};  ///< 1..count
  std::int64_t count{1};
  bool owns(std::int64_t run) const { return run % count == index - 1; }
  /// Runs of a sweep of `total` runs in this shard.
  std::int64_t size(std::int64_t total) const { return total / count + (total % count >= index ? 1 : 0); }
  std::string text() const { return std::to_string(index) + "/" + std::to_string(count); }
};

/// "I/N" with 1 <= I <= N <= 100000. Throws std::invalid_argument quoting the text.
Shard parse_shard(const std::string& text);

}  // namespace tandem::sweep
