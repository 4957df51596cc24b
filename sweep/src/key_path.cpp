#include "tandem/sweep/key_path.hpp"

#include <stdexcept>

namespace tandem::sweep {

namespace {

bool word_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}

void append_step(std::string& text, const PathStep& s) {
  if (const auto* key = std::get_if<std::string>(&s)) {
    if (!text.empty()) text += '.';
    text += *key;
  } else {
    text += '[';
    text += std::to_string(std::get<std::size_t>(s));
    text += ']';
  }
}

}  // namespace

std::vector<PathStep> parse_key_path(const std::string& path) {
  const auto bad = [&](const std::string& why) -> std::invalid_argument {
    return std::invalid_argument("key path '" + path + "': " + why);
  };
  if (path.empty()) throw bad("empty");
  std::vector<PathStep> steps;
  std::size_t i = 0;
  while (i < path.size()) {
    std::size_t j = i;
    while (j < path.size() && word_char(path[j])) ++j;
    if (j == i) throw bad("a key must be a word of letters, digits and '_' (at column " + std::to_string(i + 1) + ")");
    steps.emplace_back(path.substr(i, j - i));
    while (j < path.size() && path[j] == '[') {
      std::size_t k = j + 1;
      std::size_t index = 0;
      while (k < path.size() && path[k] >= '0' && path[k] <= '9' && k - j <= 6) index = index * 10 + (path[k++] - '0');
      if (k == j + 1 || k >= path.size() || path[k] != ']') throw bad("a list index is a number in brackets, like [0]");
      steps.emplace_back(index);
      j = k + 1;
    }
    if (j == path.size()) break;
    if (path[j] != '.' || j + 1 == path.size())
      throw bad("keys are joined by '.' (at column " + std::to_string(j + 1) + ")");
    i = j + 1;
  }
  return steps;
}

void set_key(YAML::Node root, const std::vector<PathStep>& path, const YAML::Node& value) {
  // yaml-cpp nodes are handles: assigning to one sets the node it refers to, so the walk moves the handle with
  // reset(), and assigns only at the end (which sets that key or element in root's tree).
  YAML::Node node = root;
  std::string done;  // the steps taken, for messages
  const auto where = [&] { return done.empty() ? std::string("the scenario") : "'" + done + "'"; };
  for (std::size_t s = 0; s < path.size(); ++s) {
    const bool last = s + 1 == path.size();
    if (const auto* key = std::get_if<std::string>(&path[s])) {
      if (!node.IsMap()) throw std::invalid_argument(where() + " is not a section (a mapping): it has no key '" + *key + "'");
      if (last) {
        node[*key] = YAML::Clone(value);  // never a handle shared with the sweep's own tree
        return;
      }
      YAML::Node child = node[*key];
      if (!child.IsDefined() || child.IsNull()) {  // a section the base omits (or leaves empty)
        node[*key] = YAML::Node(YAML::NodeType::Map);
        child = node[*key];
      }
      node.reset(child);
    } else {
      const std::size_t index = std::get<std::size_t>(path[s]);
      if (!node.IsSequence()) throw std::invalid_argument(where() + " is not a list: it has no element [" + std::to_string(index) + "]");
      if (index >= node.size())
        throw std::invalid_argument(where() + " has " + std::to_string(node.size()) + " elements: no element [" +
                                    std::to_string(index) + "]");
      if (last) {
        node[index] = YAML::Clone(value);
        return;
      }
      YAML::Node child = node[index];
      node.reset(child);
    }
    append_step(done, path[s]);
  }
}

bool paths_overlap(const std::vector<PathStep>& a, const std::vector<PathStep>& b) {
  const std::size_t n = std::min(a.size(), b.size());
  for (std::size_t i = 0; i < n; ++i)
    if (a[i] != b[i]) return false;
  return true;
}

}  // namespace tandem::sweep
