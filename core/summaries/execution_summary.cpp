#include "core/summaries/execution_summary.hpp"

#include <algorithm>
#include <array>
#include <span>

#include "core/semantics/tick.hpp"

namespace cbt {
namespace {

using Ends = std::array<bool, 2>;  // indexed by "succeeded": [0] failure, [1] success

// What a child of n (its j-th part) must be summarized for, when n is needed for `need`.
Ends child_needs(const Node& n, std::size_t j, Ends need) {
  const std::uint32_t k = static_cast<std::uint32_t>(n.children.size());
  const bool sequence_like = n.type == NodeType::parallel && success_threshold(n) == k;
  const bool fallback_like = n.type == NodeType::parallel && success_threshold(n) == 1 && failure_threshold(n) == k;
  if (is_chain(n.type) || sequence_like || fallback_like) {
    const bool on = is_chain(n.type) ? goes_on_success(n.type) : sequence_like;
    const bool more = j + 1 < parts(n);  // the runs that go on may still end either way
    Ends child{};
    child[on] = need[on] || (more && need[!on]);
    child[!on] = need[!on];
    return child;
  }
  switch (base_type(n.type)) {
    case NodeType::if_then_else: return j > 0 ? need : Ends{need[0] || need[1], need[0] || need[1]};
    case NodeType::inverter: return {need[1], need[0]};
    case NodeType::force_success: return {need[1], need[1]};
    case NodeType::force_failure: return {need[0], need[0]};
    default: return {need[0] || need[1], need[0] || need[1]};  // a parallel counting both
  }
}

// needed[id][x]: whether a run of node id that ends with status x may go on to the root's
// Success, by the shape alone. The root's failures never do, nor a sequence's child's
// failures below it, ...: their sets are left empty, since most of a tree's failure sets are
// never read and a failure set spells out a complement (an action fails from one cube per
// literal of its pre).
std::vector<Ends> ends_needed(const Model& m) {
  std::vector<Ends> needed(m.nodes.size(), Ends{});
  needed[0] = {false, true};
  for (std::size_t id = 0; id < m.nodes.size(); ++id) {
    const Node& n = m.nodes[id];
    for (std::size_t j = 0; j < n.children.size(); ++j) {
      const Ends c = child_needs(n, j, needed[id]);
      for (const bool x : {false, true}) needed[n.children[j]][x] = needed[n.children[j]][x] || c[x];
    }
  }
  return needed;
}

// Both sets reduced, or nullopt past the limit.
std::optional<Outcomes> reduced(Outcomes o, PairAlgebra& algebra) {
  for (const bool succeeded : {true, false}) {
    std::optional<PairSet> r = algebra.reduced(std::move(o.by(succeeded)));
    if (!r) return std::nullopt;
    o.by(succeeded) = std::move(*r);
  }
  return o;
}

// Under Model::choices, the failures a may_fail action chooses with its pre true: one pair
// (pre, post_fail) without a counter; with one of k conditions g1..gk, for each count j < k
// the pair (pre & gj & !g(j+1), post_fail & g(j+1)) (g0 true): its failure sets the first
// condition that is false, and none is chosen once gk is set.
void chosen_failures(const Model& m, const Action& a, const SummaryVariables& vars, const Word* live,
                     PairAlgebra& algebra, PairSet& failure) {
  const std::vector<CondId>& counter = m.failure_counter;
  const std::size_t w = vars.words();
  for (std::size_t j = 0; j < std::max<std::size_t>(counter.size(), 1); ++j) {
    Word* row = algebra.blank_row();
    std::vector<Lit> r = a.pre, e = a.post_fail;
    if (!counter.empty()) {
      if (j > 0) r.push_back({counter[j - 1], true});
      r.push_back({counter[j], false});
      e.push_back({counter[j], true});
    }
    if (!vars.set(row, 0, r) || !vars.set(row, 2 * w, e)) continue;
    algebra.normalize(row, live);
    failure.insert(row);
  }
}

// Never past the limit, as a plans leaf is not: one success pair, one failure pair for each
// literal of the action's pre that can be false.
Outcomes leaf_outcomes(const Model& m, const Node& node, const SummaryVariables& vars, const Word* live, Ends needed,
                       PairAlgebra& algebra) {
  const std::size_t w = vars.words();
  const bool action = node.type == NodeType::action;
  const std::span<const Lit> pre =
      action ? std::span<const Lit>(m.actions[node.action].pre) : std::span<const Lit>(&node.lit, 1);
  Outcomes out(w);
  Word* row = algebra.blank_row();
  if (needed[1] && vars.set(row, 0, pre) && (!action || vars.set(row, 2 * w, m.actions[node.action].post))) {
    algebra.normalize(row, live);
    out.success.insert(row);
  }
  for (Lit l : pre) {
    if (!needed[0]) break;
    row = algebra.blank_row();
    const Lit fails = l.negated();
    vars.set(row, 0, std::span<const Lit>(&fails, 1));
    out.failure.insert(row);
  }
  if (action && needed[0] && m.choices && m.actions[node.action].may_fail)
    chosen_failures(m, m.actions[node.action], vars, live, algebra, out.failure);
  return out;
}

// always_success, always_failure: one run from every state, writing nothing.
Outcomes constant_outcomes(bool succeeds, Ends needed, std::size_t w) {
  Outcomes out(w);
  if (needed[succeeds]) out.by(succeeds) = identity(w);
  return out;
}

// Whether some pair of `stopped` that shares a state with the cube r writes, on the variables
// of `after`, other than e does.
bool ends_otherwise(const Word* r, const Word* e, const PairSet& stopped, const Word* after) {
  const std::size_t w = stopped.words();
  for (std::size_t i = 0; i < stopped.rows(); ++i) {
    if (!stopped.alive(i) || clash(r, stopped.row(i), w)) continue;
    const Word* e1 = stopped.row(i) + 2 * w;
    for (std::size_t k = 0; k < w; ++k)
      if (((e[k] ^ e1[k]) | (e[w + k] ^ e1[w + k])) & after[k]) return true;
  }
  return false;
}

// The runs of a chain that stop at part c: `going` (the runs that went on through the parts
// before it) composed with c's runs that stop, `stops`, their effects cut to what is read
// after the chain (`after`), as nothing in the chain runs after a stop. When the runs that
// went on wrote nothing, their start states are exactly those from which no earlier part
// stopped (the `stopped` runs, complete since the chain needs them), so a stopping pair (r, e)
// of c may stand uncut by them wherever the earlier stops it overlaps end as it does: those
// states keep their end state either way. Without this a fallback over conditions would spell
// each child's success out against every earlier child's failure (a | !a & b, not a | b).
std::optional<PairSet> stops_at(const PairSet& going, const PairSet& stopped, const PairSet& stops, const Word* after,
                                PairAlgebra& algebra) {
  const std::size_t w = algebra.words();
  if (writes_outside(going, nullptr)) return algebra.compose(going, stops, after);
  PairSet whole(w), cut(w);
  std::vector<Word> row(4 * w);
  for (std::size_t i = 0; i < stops.rows(); ++i) {
    if (!stops.alive(i)) continue;
    algebra.tick(4 * w * (stopped.rows() + 1));
    std::copy_n(stops.row(i), 4 * w, row.begin());
    algebra.normalize(row.data(), after);
    (ends_otherwise(row.data(), row.data() + 2 * w, stopped, after) ? cut : whole).insert(row.data());
  }
  std::optional<PairSet> rest = algebra.compose(going, cut, after);
  if (!rest || !algebra.absorb(whole, *rest)) return std::nullopt;
  return whole;
}

std::optional<Outcomes> chain_outcomes(const Node& node, const TickSummaries& summary, const std::vector<Word>& live,
                                       const Word* after, PairAlgebra& algebra) {
  const std::size_t w = algebra.words();
  const bool on = goes_on_success(node.type);
  const Outcomes& first = *summary[part(node, 0)];
  Outcomes out(w);
  PairSet going = first.by(on);
  out.by(!on) = first.by(!on);
  for (std::size_t j = 1; j < parts(node) && going.live() > 0; ++j) {
    const NodeId c = part(node, j);
    std::optional<PairSet> stops = stops_at(going, out.by(!on), summary[c]->by(!on), after, algebra);
    if (!stops || !algebra.absorb(out.by(!on), *stops)) return std::nullopt;
    std::optional<PairSet> goes = algebra.compose(going, summary[c]->by(on), &live[c * w]);
    if (!goes) return std::nullopt;
    // the same part again from the same runs: every later copy adds nothing new
    const bool settled = c == part(node, j - 1) && same_pairs(*goes, going);
    going = std::move(*goes);
    if (settled) break;
  }
  out.by(on) = std::move(going);
  return reduced(std::move(out), algebra);
}

// Each group of runs moved on by one more child (whose live-out set is `after`): its runs
// composed with the child's successes and with its failures, into the set `into(group,
// succeeded, next)` names (a group of `next`, or an end of the node); then `next`, reduced, is
// the groups.
template <class Into>
bool move_groups(std::vector<PairSet>& groups, const Outcomes& child, const Word* after, PairAlgebra& algebra,
                 Into into) {
  std::vector<PairSet> next(groups.size(), PairSet(algebra.words()));
  for (std::size_t s = 0; s < groups.size(); ++s)
    for (const bool succeeded : {true, false}) {
      if (groups[s].live() == 0) continue;
      std::optional<PairSet> moved = algebra.compose(groups[s], child.by(succeeded), after);
      if (!moved || !algebra.absorb(into(s, succeeded, next), *moved)) return false;
    }
  for (PairSet& group : next) {
    std::optional<PairSet> r = algebra.reduced(std::move(group));
    if (!r) return false;
    group = std::move(*r);
  }
  groups.swap(next);
  return true;
}

// One more child of a parallel (the j-th, `child`, whose live-out set is `after`): each group
// of running[s] moves on by its success and its failure, into out once a threshold is met.
bool tick_child(std::vector<PairSet>& running, std::size_t j, const Outcomes& child, const Word* after,
                const Node& node, Outcomes& out, PairAlgebra& algebra) {
  const std::uint32_t need = success_threshold(node), fail = failure_threshold(node);
  return move_groups(running, child, after, algebra,
                     [&](std::size_t s, bool succeeded, std::vector<PairSet>& next) -> PairSet& {
                       const bool ends = succeeded ? s + 1 == need : j - s + 1 == fail;
                       return ends ? out.by(succeeded) : next[succeeded ? s + 1 : s];
                     });
}

std::optional<Outcomes> parallel_outcomes(const Node& node, const TickSummaries& summary, const std::vector<Word>& live,
                                          PairAlgebra& algebra) {
  const std::size_t w = algebra.words();
  Outcomes out(w);
  // running[s]: the runs still going after j children, s of which succeeded (j - s failed)
  std::vector<PairSet> running(success_threshold(node), PairSet(w));
  running[0] = identity(w);  // before the first child: nothing required, nothing written
  for (std::size_t j = 0; j < node.children.size(); ++j) {
    const NodeId c = node.children[j];
    if (!tick_child(running, j, *summary[c], &live[c * w], node, out, algebra)) return std::nullopt;
  }
  return reduced(std::move(out), algebra);
}

// The runs of the branch the first child's result picks: its successes composed with the
// second child's runs, its failures with the third's (or ending in Failure without one).
std::optional<Outcomes> if_then_else_outcomes(const Node& node, const TickSummaries& summary,
                                              const std::vector<Word>& live, PairAlgebra& algebra) {
  const std::size_t w = algebra.words();
  const Outcomes& taken = *summary[node.children[0]];
  Outcomes out(w);
  if (node.children.size() == 2) out.failure = taken.failure;
  for (std::size_t j = 1; j < node.children.size(); ++j) {
    const NodeId branch = node.children[j];
    for (const bool succeeded : {true, false}) {
      std::optional<PairSet> runs =
          algebra.compose(taken.by(j == 1), summary[branch]->by(succeeded), &live[branch * w]);
      if (!runs || !algebra.absorb(out.by(succeeded), *runs)) return std::nullopt;
    }
  }
  return reduced(std::move(out), algebra);
}

// One more child of a parallel_all (whose live-out set is `after`): each group of failed[f]
// moves on by the child's success to f, by its failure to f + 1 (the last group keeps them).
bool tick_all_child(std::vector<PairSet>& failed, const Outcomes& child, const Word* after, PairAlgebra& algebra) {
  const std::size_t most = failed.size() - 1;
  return move_groups(failed, child, after, algebra,
                     [&](std::size_t f, bool succeeded, std::vector<PairSet>& next) -> PairSet& {
                       return next[succeeded ? f : std::min(f + 1, most)];
                     });
}

// Every child ticked, the runs grouped by how many children failed (up to max_failures, where
// the node has failed whatever comes after).
std::optional<Outcomes> parallel_all_outcomes(const Node& node, const TickSummaries& summary,
                                              const std::vector<Word>& live, PairAlgebra& algebra) {
  const std::size_t w = algebra.words();
  const std::uint32_t most = max_failures(node);
  std::vector<PairSet> failed(most + 1, PairSet(w));  // by failures so far
  failed[0] = identity(w);
  for (NodeId c : node.children)
    if (!tick_all_child(failed, *summary[c], &live[c * w], algebra)) return std::nullopt;
  Outcomes out(w);
  out.failure = std::move(failed[most]);
  for (std::uint32_t f = 0; f < most; ++f)
    if (!algebra.absorb(out.success, failed[f])) return std::nullopt;
  return reduced(std::move(out), algebra);
}

// force_success, force_failure: every run of the child ends with the one status.
std::optional<Outcomes> forced_outcomes(const Outcomes& child, bool succeeds, PairAlgebra& algebra) {
  Outcomes out(algebra.words());
  out.by(succeeds) = child.success;
  if (!algebra.absorb(out.by(succeeds), child.failure)) return std::nullopt;
  return reduced(std::move(out), algebra);
}

std::optional<Outcomes> composite_outcomes(const Node& node, const TickSummaries& summary,
                                           const std::vector<Word>& live, const Word* after, PairAlgebra& algebra) {
  switch (base_type(node.type)) {
    case NodeType::sequence:
    case NodeType::fallback:
    case NodeType::repeat:
    case NodeType::retry: return chain_outcomes(node, summary, live, after, algebra);
    case NodeType::parallel: return parallel_outcomes(node, summary, live, algebra);
    case NodeType::inverter: {
      const Outcomes& child = *summary[node.children[0]];
      Outcomes out(algebra.words());
      out.success = child.failure;
      out.failure = child.success;
      return out;
    }
    case NodeType::force_success:
    case NodeType::force_failure:
      return forced_outcomes(*summary[node.children[0]], node.type == NodeType::force_success, algebra);
    case NodeType::if_then_else: return if_then_else_outcomes(node, summary, live, algebra);
    case NodeType::parallel_all: return parallel_all_outcomes(node, summary, live, algebra);
    case NodeType::action:
    case NodeType::condition:
    case NodeType::always_success:
    case NodeType::always_failure: break;
    default: break;  // none of the others: base_type() and one_tick_form() leave none
  }
  return std::nullopt;
}

}  // namespace

std::optional<TickSummaries> summarize_ticks(const Model& m, const SummaryVariables& vars,
                                             const std::vector<Word>& live, PairAlgebra& algebra) {
  const std::size_t w = vars.words();
  const std::vector<Ends> needed = ends_needed(m);
  return summarize_bottom_up<Outcomes>(
      m, algebra, [&](NodeId id, const TickSummaries& summary) -> std::optional<Outcomes> {
        const Node& node = m.nodes[id];
        const Word* after = &live[id * w];
        if (node.type == NodeType::action || node.type == NodeType::condition)
          return leaf_outcomes(m, node, vars, after, needed[id], algebra);
        if (node.type == NodeType::always_success || node.type == NodeType::always_failure)
          return constant_outcomes(node.type == NodeType::always_success, needed[id], w);
        std::optional<Outcomes> out = composite_outcomes(node, summary, live, after, algebra);
        if (!out) return std::nullopt;
        // the children kept effects that their later siblings read; past this node fewer are read
        for (const bool succeeded : {true, false}) {
          if (!needed[id][succeeded]) out->by(succeeded) = PairSet(w);
          if (!writes_outside(out->by(succeeded), after)) continue;
          std::optional<PairSet> cut = algebra.restricted(out->by(succeeded), after);
          if (!cut) return std::nullopt;
          out->by(succeeded) = std::move(*cut);
        }
        return out;
      });
}

}  // namespace cbt
