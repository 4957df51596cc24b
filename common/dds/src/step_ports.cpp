#include "tandem/dds/step_ports.hpp"

#include <cstdint>
#include <string>
#include <utility>

namespace tandem::dds {

void StepNode::close_link() {
  while (!readers_.empty()) readers_.pop_back();
  for (const auto& close : step_streams_) close();
  while (!writers_.empty()) writers_.pop_back();
  link_.reset();
}

std::string StepNode::unmatched_endpoints() const {
  std::string out;
  for (const Need& need : needs_) {
    const int m = need.matched();
    if (m >= need.n) continue;
    if (!out.empty()) out += "; ";
    out += need.topic + ": " + std::to_string(m) + " of " + std::to_string(need.n) + " " + need.peers;
  }
  return out;
}

}  // namespace tandem::dds
