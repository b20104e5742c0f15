#include "core/execution_summary.hpp"

#include "core/tick.hpp"

namespace cbt {
namespace {

using Summaries = std::vector<std::optional<Outcomes>>;

// Both sets reduced, or nullopt past the limit.
std::optional<Outcomes> reduced(Outcomes o, PairAlgebra& algebra) {
  for (const bool succeeded : {true, false}) {
    std::optional<PairSet> r = algebra.reduced(std::move(o.by(succeeded)));
    if (!r) return std::nullopt;
    o.by(succeeded) = std::move(*r);
  }
  return o;
}

// Never past the limit, as a plans leaf is not: one success pair, one failure pair for each
// literal of the action's pre that can be false.
Outcomes leaf_outcomes(const Model& m, const Node& node, const SummaryVariables& vars, const Word* live,
                       PairAlgebra& algebra) {
  const std::size_t w = vars.words();
  const bool action = node.type == NodeType::action;
  const std::vector<Lit> pre = action ? m.actions[node.action].pre : std::vector<Lit>{node.lit};
  Outcomes out(w);
  std::vector<Word> row(4 * w, 0);
  if (vars.set(row.data(), 0, pre) && (!action || vars.set(row.data(), 2 * w, m.actions[node.action].post))) {
    algebra.normalize(row.data(), live);
    out.success.insert(row.data());
  }
  for (Lit l : pre) {
    std::fill(row.begin(), row.end(), 0);
    vars.set(row.data(), 0, {l.negated()});
    out.failure.insert(row.data());
  }
  return out;
}

std::optional<Outcomes> chain_outcomes(const Node& node, const Summaries& summary, const std::vector<Word>& live,
                                       PairAlgebra& algebra) {
  const std::size_t w = algebra.words();
  const bool on = goes_on_success(node.type);
  const Outcomes& first = *summary[part(node, 0)];
  Outcomes out(w);
  PairSet going = first.by(on);
  out.by(!on) = first.by(!on);
  for (std::size_t j = 1; j < parts(node) && going.live() > 0; ++j) {
    const NodeId c = part(node, j);
    std::optional<PairSet> stops = algebra.compose(going, summary[c]->by(!on), &live[c * w]);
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

// One more child of a parallel (the j-th, `child`, whose live-out set is `after`): each group
// of running[s] moves on by its success and its failure, into out once a threshold is met.
bool tick_child(std::vector<PairSet>& running, std::size_t j, const Outcomes& child, const Word* after,
                const Node& node, Outcomes& out, PairAlgebra& algebra) {
  const std::uint32_t need = success_threshold(node), fail = failure_threshold(node);
  std::vector<PairSet> next(need, PairSet(algebra.words()));
  for (std::size_t s = 0; s < need; ++s)
    for (const bool succeeded : {true, false}) {
      if (running[s].live() == 0) continue;
      std::optional<PairSet> moved = algebra.compose(running[s], child.by(succeeded), after);
      const bool ends = succeeded ? s + 1 == need : j - s + 1 == fail;
      PairSet& into = ends ? out.by(succeeded) : next[succeeded ? s + 1 : s];
      if (!moved || !algebra.absorb(into, *moved)) return false;
    }
  for (PairSet& group : next) {
    std::optional<PairSet> r = algebra.reduced(std::move(group));
    if (!r) return false;
    group = std::move(*r);
  }
  running = std::move(next);
  return true;
}

std::optional<Outcomes> parallel_outcomes(const Node& node, const Summaries& summary, const std::vector<Word>& live,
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

// force_success, force_failure: every run of the child ends with the one status.
std::optional<Outcomes> forced_outcomes(const Outcomes& child, bool succeeds, PairAlgebra& algebra) {
  Outcomes out(algebra.words());
  out.by(succeeds) = child.success;
  if (!algebra.absorb(out.by(succeeds), child.failure)) return std::nullopt;
  return reduced(std::move(out), algebra);
}

std::optional<Outcomes> composite_outcomes(const Node& node, const Summaries& summary, const std::vector<Word>& live,
                                           PairAlgebra& algebra) {
  switch (node.type) {
    case NodeType::sequence:
    case NodeType::fallback:
    case NodeType::repeat:
    case NodeType::retry: return chain_outcomes(node, summary, live, algebra);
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
    case NodeType::action:
    case NodeType::condition: break;
  }
  return std::nullopt;
}

// Whether some pair of s writes a variable outside the bit set `live`.
bool writes_outside(const PairSet& s, const Word* live) {
  const std::size_t w = s.words();
  for (std::size_t i = 0; i < s.rows(); ++i)
    for (std::size_t k = 0; k < w && s.alive(i); ++k)
      if ((s.row(i)[2 * w + k] | s.row(i)[3 * w + k]) & ~live[k]) return true;
  return false;
}

}  // namespace

std::optional<Summaries> summarize_ticks(const Model& m, const SummaryVariables& vars, const std::vector<Word>& live,
                                         PairAlgebra& algebra) {
  const std::size_t w = vars.words();
  return summarize_bottom_up<Outcomes>(m, algebra, [&](NodeId id, const Summaries& summary) -> std::optional<Outcomes> {
    const Node& node = m.nodes[id];
    const Word* after = &live[id * w];
    if (node.type == NodeType::action || node.type == NodeType::condition)
      return leaf_outcomes(m, node, vars, after, algebra);
    std::optional<Outcomes> out = composite_outcomes(node, summary, live, algebra);
    if (!out) return std::nullopt;
    // the children kept effects that their later siblings read; past this node fewer are read
    for (const bool succeeded : {true, false}) {
      if (!writes_outside(out->by(succeeded), after)) continue;
      std::optional<PairSet> cut = algebra.restricted(out->by(succeeded), after);
      if (!cut) return std::nullopt;
      out->by(succeeded) = std::move(*cut);
    }
    return out;
  });
}

}  // namespace cbt
