#include "tandem/sweep/shard.hpp"

#include <charconv>
#include <stdexcept>

namespace tandem::sweep {

Shard parse_shard(const std::string& text) {
  const auto bad = [&](const std::string& why) { return std::invalid_argument("--shard '" + text + "': " + why); };
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) throw bad("must be I/N, like 2/8");
  Shard s;
  const char* b = text.data();
  const auto r1 = std::from_chars(b, b + slash, s.index);
  const auto r2 = std::from_chars(b + slash + 1, b + text.size(), s.count);
  if (r1.ec != std::errc() || r1.ptr != b + slash || r2.ec != std::errc() || r2.ptr != b + text.size())
    throw bad("must be I/N, like 2/8");
  if (s.count < 1 || s.count > 100000) throw bad("N must be in 1..100000");
  if (s.index < 1 || s.index > s.count) throw bad("I must be in 1..N");
  return s;
}

}  // namespace tandem::sweep
