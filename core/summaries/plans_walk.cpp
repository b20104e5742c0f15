// R from the plans summaries (core/summaries/plans_summary.hpp) and, above the nodes whose summary
// grew too large, requirements carried back from the goal, without a solver.
//
// What must hold before a node so that the rest of the tree ends in the goal is a set of
// pairs with empty effects (cubes), usually far smaller than the node's summary because
// effects no longer tell plans apart. It is carried backwards from the goal: through a
// summarized node by composing its summary (projected onto what the set reads) in front of
// it, through a sequence child by child from the last, through a fallback as the union over
// its children. Only the nodes without a summary are walked this way, on an explicit stack
// because trees may be deep. Only when such a set passes the caller's limit does the caller
// fall back to enumeration.
#include <algorithm>

#include "core/summaries/plans_summary.hpp"

namespace cbt {
namespace {

class Walk {
 public:
  Walk(const Model& m, const Summaries& summary, PairAlgebra& algebra)
      : m_(m), summary_(summary), algebra_(algebra), none_(algebra.words(), 0) {}

  // What must hold before the root so that the tree ends in `goal`; nullopt past the limit.
  std::optional<PairSet> requirements(PairSet goal) {
    enter(0, std::move(goal));
    while (!stack_.empty()) {
      Frame& f = stack_.back();
      if (f.done > 0 && !take_result(f)) return std::nullopt;
      const Node& node = m_.nodes[f.id];
      if (f.done == node.children.size()) {
        result_ = sequence(f) ? std::optional<PairSet>(std::move(f.acc)) : algebra_.reduced(std::move(f.acc));
        stack_.pop_back();
        continue;
      }
      const std::size_t j = f.done++;
      if (sequence(f))
        enter(node.children[node.children.size() - 1 - j], std::move(f.acc));
      else
        enter(node.children[j], f.after);
    }
    return std::move(result_);
  }

 private:
  struct Frame {
    NodeId id;
    PairSet after;  // what must hold when the node ends (fallback) or the rest of it begins (sequence)
    PairSet acc;
    std::size_t done = 0;
  };

  bool sequence(const Frame& f) const { return base_type(m_.nodes[f.id].type) == NodeType::sequence; }

  // Starts node id with `after` to hold when it ends: at once through its summary, or a frame.
  void enter(NodeId id, PairSet after) {
    const std::size_t w = algebra_.words();
    if (summary_[id]) {
      std::optional<PairSet> s = algebra_.projected(*summary_[id], after);
      result_ = s ? algebra_.compose(*s, after, none_.data()) : std::nullopt;
    } else if (base_type(m_.nodes[id].type) == NodeType::sequence) {
      stack_.push_back({id, PairSet(w), std::move(after)});
    } else {
      stack_.push_back({id, std::move(after), PairSet(w)});
    }
  }

  // Folds the child's result into frame f: what the earlier children must leave (sequence), or
  // one more alternative (fallback). False when there is none or it is past the limit.
  bool take_result(Frame& f) {
    if (!result_) return false;
    if (sequence(f)) {
      f.acc = std::move(*result_);
      return true;
    }
    return algebra_.absorb(f.acc, *result_);
  }

  const Model& m_;
  const Summaries& summary_;
  PairAlgebra& algebra_;
  std::vector<Word> none_;  // nothing is live after the goal
  std::vector<Frame> stack_;
  std::optional<PairSet> result_;
};

}  // namespace

std::optional<PairSet> plan_requirements(const Model& m, const Summaries& summary, PairAlgebra& algebra, PairSet goal) {
  return Walk(m, summary, algebra).requirements(std::move(goal));
}

}  // namespace cbt
