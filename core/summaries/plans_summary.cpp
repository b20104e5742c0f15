#include "core/summaries/plans_summary.hpp"

#include <algorithm>
#include <optional>
#include <span>

#include "core/semantics/tick.hpp"
#include "core/summaries/execution_summary.hpp"

namespace cbt {

SummaryVariables::SummaryVariables(const Model& m) : bit_(m.conditions.size(), kNone) {
  auto add = [&](Lit l) {
    if (l.cond >= bit_.size()) bit_.resize(l.cond + 1, kNone);
    if (bit_[l.cond] != kNone) return;
    bit_[l.cond] = static_cast<std::uint32_t>(cond_.size());
    cond_.push_back(l.cond);
  };
  for (const Node& n : m.nodes) {
    if (n.type == NodeType::condition) add(n.lit);
    if (n.type != NodeType::action) continue;
    for (Lit l : m.actions[n.action].pre) add(l);
    for (Lit l : m.actions[n.action].post) add(l);
    if (m.choices)
      for (Lit l : m.actions[n.action].post_fail) add(l);
  }
  for (Lit l : m.goal) add(l);
  for (CondId c : m.failure_counter) add({c, true});
  w_ = std::max<std::size_t>(1, words_for(cond_.size()));
}

bool SummaryVariables::set(Word* row, std::size_t at, std::span<const Lit> lits) const {
  for (Lit l : lits) {
    const std::uint32_t b = bit_[l.cond];
    const Word m = Word(1) << (b % 64);
    row[at + (l.positive ? 0 : w_) + b / 64] |= m;
    if (row[at + b / 64] & row[at + w_ + b / 64] & m) return false;
  }
  return true;
}

Cube SummaryVariables::cube_of(const Word* r) const {
  Cube c;
  for_each_bit(r, 2 * w_, [&](std::size_t l) { c.push_back({cond_[l % (64 * w_)], l < 64 * w_}); });
  std::sort(c.begin(), c.end());
  return c;
}

namespace {

// An action, a condition or a parallel of them: one pair, or none when the pres clash.
PairSet leaf_summary(const Model& m, NodeId id, const SummaryVariables& vars, const Word* live, PairAlgebra& algebra) {
  const std::size_t w = vars.words();
  const Node& node = m.nodes[id];
  const bool parallel = node.type == NodeType::parallel;
  const std::span<const NodeId> leaves =
      parallel ? std::span<const NodeId>(node.children) : std::span<const NodeId>(&id, 1);
  Word* row = algebra.blank_row();
  bool runs = true;
  for (NodeId leaf : leaves) {
    const Node& l = m.nodes[leaf];
    if (l.type == NodeType::condition)
      runs = runs && vars.set(row, 0, std::span<const Lit>(&l.lit, 1));
    else
      runs = runs && vars.set(row, 0, m.actions[l.action].pre) && vars.set(row, 2 * w, m.actions[l.action].post);
  }
  PairSet out(w);
  if (runs) {
    algebra.normalize(row, live);
    out.insert(row);
  }
  return out;
}

std::optional<PairSet> fallback_summary(const Node& node, const Summaries& summary, PairAlgebra& algebra) {
  PairSet out(algebra.words());
  for (NodeId c : node.children)
    if (!algebra.absorb(out, *summary[c])) return std::nullopt;
  return algebra.reduced(std::move(out));
}

std::optional<PairSet> sequence_summary(const Node& node, const Summaries& summary, const std::vector<Word>& live,
                                        PairAlgebra& algebra) {
  std::optional<PairSet> acc = summary[node.children[0]];  // a copy: the walk needs the children if this fails
  for (std::size_t j = 1; j < node.children.size() && acc; ++j) {
    const NodeId c = node.children[j];
    acc = algebra.compose(*acc, *summary[c], &live[c * algebra.words()]);
  }
  return acc;
}

std::optional<PairSet> node_summary(const Model& m, NodeId id, const SummaryVariables& vars,
                                    const std::vector<Word>& live, const Summaries& summary, PairAlgebra& algebra) {
  const Node& node = m.nodes[id];
  switch (base_type(node.type)) {
    case NodeType::action:
    case NodeType::condition:
    case NodeType::parallel: return leaf_summary(m, id, vars, &live[id * vars.words()], algebra);
    case NodeType::fallback: return fallback_summary(node, summary, algebra);
    case NodeType::sequence: return sequence_summary(node, summary, live, algebra);
    default: break;  // the decorators, the execution semantics' only: validate() refuses them under plans
  }
  return std::nullopt;
}

}  // namespace

std::optional<Summaries> summarize_nodes(const Model& m, const SummaryVariables& vars, const std::vector<Word>& live,
                                         PairAlgebra& algebra) {
  return summarize_bottom_up<PairSet>(m, algebra, [&](NodeId id, const Summaries& summary) {
    return node_summary(m, id, vars, live, summary, algebra);
  });
}

}  // namespace cbt
