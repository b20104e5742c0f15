#include "core/node_summary.hpp"

#include <algorithm>

namespace cbt {

SummaryVariables::SummaryVariables(const Model& m) {
  auto add = [&](Lit l) {
    if (bit_.try_emplace(l.cond, static_cast<std::uint32_t>(cond_.size())).second) cond_.push_back(l.cond);
  };
  for (const Node& n : m.nodes) {
    if (n.type == NodeType::condition) add(n.lit);
    if (n.type != NodeType::action) continue;
    for (Lit l : m.actions[n.action].pre) add(l);
    for (Lit l : m.actions[n.action].post) add(l);
  }
  for (Lit l : m.goal) add(l);
  w_ = std::max<std::size_t>(1, words_for(cond_.size()));
}

bool SummaryVariables::set(Word* row, std::size_t at, const std::vector<Lit>& lits) const {
  for (Lit l : lits) {
    const std::uint32_t b = bit_.at(l.cond);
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

std::vector<Word> live_out(const Model& m, const SummaryVariables& vars, Semantics semantics) {
  const bool execution = semantics == Semantics::execution;
  const std::size_t n = m.nodes.size(), w = vars.words();
  // reads[id]: every variable a plan or tick of node id may read
  std::vector<Word> reads(n * w, 0), live(n * w, 0), after(w);
  auto mark = [&](std::vector<Word>& v, std::size_t node, Lit l) { set_bit(&v[node * w], vars.bit(l.cond)); };
  auto add = [&](Word* into, NodeId c) {
    for (std::size_t k = 0; k < w; ++k) into[k] |= reads[c * w + k];
  };
  for (std::size_t id = n; id-- > 0;) {
    const Node& node = m.nodes[id];
    if (node.type == NodeType::condition) mark(reads, id, node.lit);
    if (node.type == NodeType::action)
      for (Lit l : m.actions[node.action].pre) mark(reads, id, l);
    for (NodeId c : node.children) add(&reads[id * w], c);
  }
  for (Lit l : m.goal) mark(live, 0, l);
  for (std::size_t id = 0; id < n; ++id) {
    const Node& node = m.nodes[id];
    std::copy_n(&live[id * w], w, after.begin());
    const bool ticked_again = (node.type == NodeType::repeat || node.type == NodeType::retry) && node.count > 1;
    for (std::size_t j = node.children.size(); j-- > 0;) {
      const NodeId c = node.children[j];
      std::copy_n(after.begin(), w, &live[c * w]);
      if (ticked_again) add(&live[c * w], c);
      if (execution || node.type == NodeType::sequence) add(after.data(), c);
    }
  }
  return live;
}

namespace {

using Summaries = std::vector<std::optional<PairSet>>;

// An action, a condition or a parallel of them: one pair, or none when the pres clash.
PairSet leaf_summary(const Model& m, NodeId id, const SummaryVariables& vars, const Word* live, PairAlgebra& algebra) {
  const std::size_t w = vars.words();
  const Node& node = m.nodes[id];
  const std::vector<NodeId> leaves = node.type == NodeType::parallel ? node.children : std::vector<NodeId>{id};
  std::vector<Word> row(4 * w, 0);
  bool runs = true;
  for (NodeId leaf : leaves) {
    const Node& l = m.nodes[leaf];
    if (l.type == NodeType::condition)
      runs = runs && vars.set(row.data(), 0, {l.lit});
    else
      runs = runs && vars.set(row.data(), 0, m.actions[l.action].pre) &&
             vars.set(row.data(), 2 * w, m.actions[l.action].post);
  }
  PairSet out(w);
  if (runs) {
    algebra.normalize(row.data(), live);
    out.insert(row.data());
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
  switch (node.type) {
    case NodeType::action:
    case NodeType::condition:
    case NodeType::parallel: return leaf_summary(m, id, vars, &live[id * vars.words()], algebra);
    case NodeType::fallback: return fallback_summary(node, summary, algebra);
    case NodeType::sequence: return sequence_summary(node, summary, live, algebra);
    default: break;  // the decorators, the execution semantics' only: check() refuses them under plans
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
