// Per-node summaries under the execution semantics (core/semantics/tick.hpp), without a solver.
//
// A tick is deterministic, so a node's summary is its function from start state to (status,
// end state), kept as two sets of pairs (core/summaries/plans_summary.hpp has what a pair means): the
// node succeeds from s iff some pair of `success` has s |= r, and then ends in s overridden by
// its e; likewise `failure`. No start state is covered by both sets, and pairs of one set that
// cover the same s agree on the end state. A set is left empty when no run ending with its
// status can lead to the root's Success (by the shape: the failures of a sequence's children
// under the root, say); the walk above asks it with `false` then. Then
//   action a        success {(pre(a), post(a))}, failure {(!l, {}) : l in pre(a)}
//   condition l     success {(l, {})}, failure {(!l, {})}
//   sequence        a chain that goes on while its children succeed: what went on through
//                   children 1..j-1 composed with child j's failure stops it (Failure)
//   fallback        the chain that goes on while its children fail
//   repeat, retry   the chains over `count` copies of the child, cut short once what goes on
//                   stops changing
//   inverter        the child's sets swapped; force_success, force_failure: both sets as one
//   always_success  success {(true, {})}; always_failure: failure {(true, {})}
//   if_then_else    the first child's successes composed with the second child's runs, its
//                   failures with the third's (or as the node's failures without a third)
//   parallel_all    the runs grouped by how many children failed so far, each child moving a
//                   group on by its success or its failure, all children ticked
//   parallel        the runs so far grouped by how many children succeeded, each child
//                   moving a group on by its success or its failure, until a threshold
// The pairs keep the invariants and reductions of the plans semantics' summaries (core/
// pair_algebra.hpp): those preserve the relation a set denotes, so they preserve a function.
//
// Above the nodes whose summary outgrew the limit, requirements are carried back from the
// goal as in core/summaries/summarize.cpp, with two sets after each node: what must hold when it succeeds
// and what must hold when it fails.
#pragma once

#include <optional>
#include <vector>

#include "core/summaries/plans_summary.hpp"

namespace cbt {

struct Outcomes {
  PairSet success, failure;
  explicit Outcomes(std::size_t w) : success(w), failure(w) {}
  PairSet& by(bool succeeded) { return succeeded ? success : failure; }
  const PairSet& by(bool succeeded) const { return succeeded ? success : failure; }
  std::size_t bytes() const { return success.bytes() + failure.bytes(); }
};

// A chain ticks its parts in order while they end with one status: a sequence's or fallback's
// children, or `count` copies of the child of a repeat or retry. A sequence and a repeat go on
// while their parts succeed, a fallback and a retry while they fail.
inline bool is_chain(NodeType type) {
  const NodeType t = base_type(type);
  return t == NodeType::sequence || t == NodeType::fallback || t == NodeType::repeat || t == NodeType::retry;
}
inline bool goes_on_success(NodeType t) { return base_type(t) == NodeType::sequence || t == NodeType::repeat; }
inline std::size_t parts(const Node& n) { return is_decorator(n.type) ? n.count : n.children.size(); }
inline NodeId part(const Node& n, std::size_t j) { return is_decorator(n.type) ? n.children[0] : n.children[j]; }

// The execution summaries the backward walk needs, as summarize_nodes() keeps them; `live`
// from live_out(m, vars, Semantics::execution).
using TickSummaries = std::vector<std::optional<Outcomes>>;
std::optional<TickSummaries> summarize_ticks(const Model& m, const SummaryVariables& vars,
                                             const std::vector<Word>& live, PairAlgebra& algebra);

// What must hold before the root so that its tick succeeds and ends in `goal`, from the
// summaries and the walk above them; nullopt when a set passes the algebra's limit. A set of
// the walk past `prime_past` rows is replaced by its irredundant prime cover.
std::optional<PairSet> tick_requirements(const Model& m, const TickSummaries& summary, PairAlgebra& algebra,
                                         PairSet goal, std::size_t prime_past = kPrimePast);

}  // namespace cbt
