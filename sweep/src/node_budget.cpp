#include "node_budget.hpp"

#include <map>
#include <sstream>
#include <utility>
#include <vector>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/mark.h>
#include <yaml-cpp/parser.h>

namespace tandem::sweep {

namespace {

// Counts the nodes of a YAML text as a walk of its tree meets them, an alias as the nodes of its anchor's node,
// and throws TooManyNodes at `budget`. yaml-cpp shares an anchored node among its aliases, so the tree of a few
// hundred bytes of nested aliases is small, but every walk of it (the duplicate check, a clone, the emitter)
// visits each alias's nodes again. Linear in the text: the parser's events, no tree.
struct TooManyNodes {
  YAML::Mark mark;
};
class NodeCounter : public YAML::EventHandler {
 public:
  explicit NodeCounter(std::uint64_t budget) : budget_(budget) {}
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t a) override { leaf(m, a); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t a) override {
    const auto it = size_.find(a);
    add(m, it == size_.end() ? 1 : it->second);  // an alias of a node still open (recursive): its own node
  }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t a, const std::string&) override { leaf(m, a); }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t a, YAML::EmitterStyle::value) override {
    open(m, a);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t a, YAML::EmitterStyle::value) override { open(m, a); }
  void OnMapEnd() override { close(); }

 private:
  void add(const YAML::Mark& m, std::uint64_t n) {
    count_ += n;  // n <= budget_ and count_ <= budget_ before: no overflow
    if (count_ > budget_) throw TooManyNodes{m};
  }
  void leaf(const YAML::Mark& m, YAML::anchor_t a) {
    add(m, 1);
    if (a != YAML::NullAnchor) size_[a] = 1;
  }
  void open(const YAML::Mark& m, YAML::anchor_t a) {
    open_.emplace_back(count_, a);
    add(m, 1);
  }
  void close() {
    const auto [start, a] = open_.back();
    open_.pop_back();
    if (a != YAML::NullAnchor) size_[a] = count_ - start;
  }

  std::uint64_t budget_, count_{0};
  std::vector<std::pair<std::uint64_t, YAML::anchor_t>> open_;
  std::map<YAML::anchor_t, std::uint64_t> size_;
};

}  // namespace

std::optional<int> line_past_node_budget(const std::string& text, std::uint64_t budget) {
  try {
    std::istringstream in(text);
    YAML::Parser events(in);
    NodeCounter counter(budget);
    while (events.HandleNextDocument(counter)) {
    }
  } catch (const TooManyNodes& e) {
    return e.mark.line >= 0 ? e.mark.line + 1 : 0;
  }
  return std::nullopt;
}

}  // namespace tandem::sweep
