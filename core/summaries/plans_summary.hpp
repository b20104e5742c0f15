// Per-node summaries: R composed up the tree, without a solver, while the behaviours stay few.
//
// The summary of a node is a set of pairs (r, e), one per class of its plans: r is the cube
// over the state where the node starts from which such a plan runs (its weakest
// precondition), e the literals it leaves written when it ends. The node's plans from a state
// s are exactly the pairs with s |= r, each ending in s overridden by e. Then
//   action a        {(pre(a), post(a))}
//   condition l     {(l, {})}
//   parallel        {(union of pres, union of posts)}, or {} when the pres clash
//   fallback        the union of its children's summaries (NoOp padding changes no state)
//   sequence        the children composed left to right (PairAlgebra::compose)
// and R is the disjunction of the r of the root composed with (goal, {}) (core/summaries/summarize.cpp).
//
// Invariants of every pair, which keep summaries small without changing what they denote:
//  - e holds no literal of r: writing what r already demands changes no state;
//  - e mentions only variables that some node after this one may read before every plan
//    overwrites them (its live-out set: the reads of later siblings of every enclosing
//    sequence, and the goal, less what a sibling in between always writes), so effects that
//    nobody looks at do not split pairs.
#pragma once

#include <algorithm>
#include <optional>
#include <span>
#include <vector>

#include "core/model/model.hpp"
#include "core/model/options.hpp"
#include "core/summaries/bits.hpp"
#include "core/summaries/pair_algebra.hpp"
#include "core/summaries/pair_set.hpp"

namespace cbt {

// The conditions the tree or the goal mentions, numbered 0..n-1 for the bit cubes.
class SummaryVariables {
 public:
  explicit SummaryVariables(const Model& m);
  std::size_t words() const { return w_; }  // W, at least 1
  // Sets the literals into the cube at `row` + `at` (0: r, 2W: e); false when they clash.
  bool set(Word* row, std::size_t at, std::span<const Lit> lits) const;
  std::size_t bit(CondId c) const { return bit_[c]; }  // c must be one the tree or the goal mentions
  Cube cube_of(const Word* r) const;                   // the cube of the bit cube r, sorted

 private:
  static constexpr std::uint32_t kNone = ~std::uint32_t(0);
  // condition -> bit, kNone when not mentioned: read per literal, where a hash lookup cost as
  // much as the pair it went into
  std::vector<std::uint32_t> bit_;
  std::vector<CondId> cond_;  // bit -> condition
  std::size_t w_ = 1;
};

// The summaries the backward walk needs, children first: summary[id] for every node whose
// summary stayed within the algebra's limit and whose parent's did not (the root's, when the
// whole tree did); the others are dropped as soon as their parent has its own. nullopt when
// the summaries kept at once would hold more than kMaxHeldSummaryBytes.
using Summaries = std::vector<std::optional<PairSet>>;
std::optional<Summaries> summarize_nodes(const Model& m, const SummaryVariables& vars, const std::vector<Word>& live,
                                         PairAlgebra& algebra);

// plans_walk.cpp: what must hold before the root so that the tree ends in `goal`, from the
// summaries and the walk above them; nullopt when a set passes the algebra's limit.
std::optional<PairSet> plan_requirements(const Model& m, const Summaries& summary, PairAlgebra& algebra, PairSet goal);

// The loop of summarize_nodes(), for either semantics' Summary (which has bytes()):
// summarize(id, summaries) gives node id's summary from its children's, or nullopt.
template <class Summary, class Summarize>
std::optional<std::vector<std::optional<Summary>>> summarize_bottom_up(const Model& m, const PairAlgebra& algebra,
                                                                       Summarize summarize) {
  std::vector<std::optional<Summary>> summary(m.nodes.size());
  std::size_t held = 0;  // bytes of the summaries kept: the children of nodes that got none
  for (std::size_t id = m.nodes.size(); id-- > 0;) {
    // A node's summary is small work, but there may be 100,000; the clock costs as much as a
    // small node (its operations tick the deadline themselves).
    if (id % 256 == 0) algebra.check_deadline();
    const Node& node = m.nodes[id];
    if (!std::all_of(node.children.begin(), node.children.end(), [&](NodeId c) { return summary[c].has_value(); }))
      continue;
    summary[id] = summarize(static_cast<NodeId>(id), summary);
    if (!summary[id]) continue;
    held += summary[id]->bytes();
    for (NodeId c : node.children) {
      held -= summary[c]->bytes();
      summary[c].reset();
    }
    if (held > kMaxHeldSummaryBytes) return std::nullopt;
  }
  return summary;
}

}  // namespace cbt
