#include "core/node_summary.hpp"

#include <algorithm>
#include <optional>
#include <span>

#include "core/execution_summary.hpp"
#include "core/tick.hpp"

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
  }
  for (Lit l : m.goal) add(l);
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

// What every run of a node that ends with a status writes (execution), and whether a run can
// end with it at all: "cannot" is sure, "can" may be wrong, and a status no run ends with
// writes everything vacuously. Filled bottom-up, in flat arrays (one pass over 10,000 nodes).
class RunWrites {
 public:
  RunWrites(const Model& m, const SummaryVariables& vars)
      : m_(m), vars_(vars), w_(vars.words()), by_{std::vector<Word>(m.nodes.size() * w_, 0), std::vector<Word>(m.nodes.size() * w_, 0)},
        can_{std::vector<char>(m.nodes.size(), 1), std::vector<char>(m.nodes.size(), 1)}, before_(w_) {}

  // Node id's, from its children's.
  void fill(NodeId id) {
    const Node& node = m_.nodes[id];
    if (node.children.empty()) return leaf(id, node);
    if (const std::optional<bool> on = chain_goes_on(node)) return chain(id, node, *on);
    const NodeId first = node.children[0];
    if (node.type == NodeType::inverter) {
      for (const bool s : {false, true}) {
        std::copy_n(by(first, !s), w_, by(id, s));
        can_[s][id] = can_[!s][first];
      }
      return;
    }
    // the first child is ticked in every run; parallel_all ticks every child
    either(first, by(id, true));
    if (node.type == NodeType::parallel_all)
      for (NodeId c : node.children) {
        either(c, before_.data());
        for (std::size_t k = 0; k < w_; ++k) by(id, true)[k] |= before_[k];
      }
    std::copy_n(by(id, true), w_, by(id, false));
    if (node.type == NodeType::force_success) can_[0][id] = 0;
    if (node.type == NodeType::force_failure) can_[1][id] = 0;
  }

  // What every run of node id writes whatever its status: the intersection over the statuses
  // it can end with.
  void either(NodeId id, Word* out) const {
    std::fill_n(out, w_, ~Word(0));
    for (const bool s : {false, true})
      if (can_[s][id])
        for (std::size_t k = 0; k < w_; ++k) out[k] &= by(id, s)[k];
  }

 private:
  Word* by(NodeId id, bool s) { return &by_[s][id * w_]; }
  const Word* by(NodeId id, bool s) const { return &by_[s][id * w_]; }

  void leaf(NodeId id, const Node& node) {
    if (node.type == NodeType::action) {
      const Action& a = m_.actions[node.action];
      for (Lit l : a.post) set_bit(by(id, true), vars_.bit(l.cond));
      can_[0][id] = !a.pre.empty();  // a failing action writes nothing
    }
    if (node.type == NodeType::always_success) can_[0][id] = 0;
    if (node.type == NodeType::always_failure) can_[1][id] = 0;
  }

  // The status a chain goes on with, when the node is one (a parallel is one when all must
  // succeed and one failure ends it, or one success ends it and all must fail).
  static std::optional<bool> chain_goes_on(const Node& node) {
    if (is_chain(node.type)) return goes_on_success(node.type);
    if (node.type != NodeType::parallel) return std::nullopt;
    const std::size_t k = node.children.size();
    if (success_threshold(node) == k && failure_threshold(node) == 1) return true;
    if (success_threshold(node) == 1 && failure_threshold(node) == k) return false;
    return std::nullopt;
  }

  // A chain ticks its parts while they end with `on` (a sequence's success, a fallback's
  // failure): runs ending with `on` ticked every part, and a run ending otherwise stopped at a
  // part j that did, after the parts before j ended with `on`.
  void chain(NodeId id, const Node& node, bool on) {
    std::fill(before_.begin(), before_.end(), 0);  // what the parts before j wrote, ending with `on`
    Word* stopped = by(id, !on);
    std::fill_n(stopped, w_, ~Word(0));
    can_[!on][id] = 0;
    for (std::size_t j = 0; j < parts(node); ++j) {
      const NodeId p = part(node, j);
      if (can_[!on][p]) {
        can_[!on][id] = 1;
        for (std::size_t k = 0; k < w_; ++k) stopped[k] &= before_[k] | by(p, !on)[k];
      }
      can_[on][id] = can_[on][id] && can_[on][p];
      for (std::size_t k = 0; k < w_; ++k) before_[k] |= by(p, on)[k];
    }
    std::copy(before_.begin(), before_.end(), by(id, on));
  }

  const Model& m_;
  const SummaryVariables& vars_;
  const std::size_t w_;
  std::vector<Word> by_[2];  // [0]: runs that fail, [1]: runs that succeed; w words a node
  std::vector<char> can_[2];
  std::vector<Word> before_;
};

// written[id]: the variables every plan (plans) or every run (execution, either status) of node
// id writes, so that their values before it can never be read after it.
std::vector<Word> always_written(const Model& m, const SummaryVariables& vars, Semantics semantics) {
  const std::size_t n = m.nodes.size(), w = vars.words();
  std::vector<Word> written(n * w, 0);
  if (semantics == Semantics::execution) {
    RunWrites runs(m, vars);
    for (std::size_t id = n; id-- > 0;) {
      runs.fill(static_cast<NodeId>(id));
      runs.either(static_cast<NodeId>(id), &written[id * w]);
    }
    return written;
  }
  for (std::size_t id = n; id-- > 0;) {
    const Node& node = m.nodes[id];
    Word* into = &written[id * w];
    if (node.type == NodeType::action)
      for (Lit l : m.actions[node.action].post) set_bit(into, vars.bit(l.cond));
    if (node.children.empty()) continue;
    const bool every = node.type == NodeType::fallback;  // a plan runs one child, else all of them
    std::fill_n(into, w, every ? ~Word(0) : 0);
    for (NodeId c : node.children)
      for (std::size_t k = 0; k < w; ++k) into[k] = every ? into[k] & written[c * w + k] : into[k] | written[c * w + k];
  }
  return written;
}

// reads[id]: every variable a plan or tick of node id may read.
std::vector<Word> node_reads(const Model& m, const SummaryVariables& vars) {
  const std::size_t n = m.nodes.size(), w = vars.words();
  std::vector<Word> reads(n * w, 0);
  for (std::size_t id = n; id-- > 0;) {
    const Node& node = m.nodes[id];
    Word* into = &reads[id * w];
    if (node.type == NodeType::condition) set_bit(into, vars.bit(node.lit.cond));
    if (node.type == NodeType::action)
      for (Lit l : m.actions[node.action].pre) set_bit(into, vars.bit(l.cond));
    for (NodeId c : node.children)
      for (std::size_t k = 0; k < w; ++k) into[k] |= reads[c * w + k];
  }
  return reads;
}

}  // namespace

namespace {

// An if_then_else's children: one branch runs after the first child, not both, so the first
// child's live-out is the node's and what either branch reads; each branch's is the node's.
void if_then_else_live(const Node& node, const std::vector<Word>& reads, std::size_t w, std::vector<Word>& live,
                       const std::vector<Word>& after) {
  Word* first = &live[node.children[0] * w];
  std::copy_n(after.begin(), w, first);
  for (std::size_t j = 1; j < node.children.size(); ++j) {
    std::copy_n(after.begin(), w, &live[node.children[j] * w]);
    for (std::size_t k = 0; k < w; ++k) first[k] |= reads[node.children[j] * w + k];
  }
}

}  // namespace

std::vector<Word> live_out(const Model& m, const SummaryVariables& vars, Semantics semantics) {
  const bool execution = semantics == Semantics::execution;
  const std::size_t n = m.nodes.size(), w = vars.words();
  const std::vector<Word> reads = node_reads(m, vars), written = always_written(m, vars, semantics);
  std::vector<Word> live(n * w, 0), after(w);
  auto add = [&](Word* into, NodeId c) {
    for (std::size_t k = 0; k < w; ++k) into[k] |= reads[c * w + k];
  };
  for (Lit l : m.goal) set_bit(&live[0], vars.bit(l.cond));
  for (std::size_t id = 0; id < n; ++id) {
    const Node& node = m.nodes[id];
    std::copy_n(&live[id * w], w, after.begin());
    const bool ticked_again = (node.type == NodeType::repeat || node.type == NodeType::retry) && node.count > 1;
    if (node.type == NodeType::if_then_else) {
      if_then_else_live(node, reads, w, live, after);
      continue;
    }
    for (std::size_t j = node.children.size(); j-- > 0;) {
      const NodeId c = node.children[j];
      std::copy_n(after.begin(), w, &live[c * w]);
      if (ticked_again) add(&live[c * w], c);
      if (!execution && node.type != NodeType::sequence) continue;
      // before child c: what it reads, and what is read later unless c overwrites it first;
      // under execution a run may end the parent before c (a fallback's child that succeeds),
      // so what is read after the parent stays live
      const Word* parent = &live[id * w];
      for (std::size_t k = 0; k < w; ++k)
        after[k] = (after[k] & ~written[c * w + k]) | reads[c * w + k] | (execution ? parent[k] : 0);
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
  const bool parallel = node.type == NodeType::parallel;
  const std::span<const NodeId> leaves = parallel ? std::span<const NodeId>(node.children) : std::span<const NodeId>(&id, 1);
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
