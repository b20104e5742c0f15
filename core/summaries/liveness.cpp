// live_out(): which variables some node may read after a node ends (core/summaries/liveness.hpp),
// from what every run of each node writes (always_written) and what it may read (node_reads).
#include "core/summaries/liveness.hpp"

#include <algorithm>

#include "core/semantics/tick.hpp"
#include "core/summaries/bits.hpp"
#include "core/summaries/execution_summary.hpp"

namespace cbt {

namespace {

// What every run of a node that ends with a status writes (execution), and whether a run can
// end with it at all: "cannot" is sure, "can" may be wrong, and a status no run ends with
// writes everything vacuously. Filled bottom-up, in flat arrays (one pass over 10,000 nodes).
class RunWrites {
 public:
  RunWrites(const Model& m, const SummaryVariables& vars)
      : m_(m),
        vars_(vars),
        w_(vars.words()),
        by_{std::vector<Word>(m.nodes.size() * w_, 0), std::vector<Word>(m.nodes.size() * w_, 0)},
        can_{std::vector<char>(m.nodes.size(), 1), std::vector<char>(m.nodes.size(), 1)},
        before_(w_) {}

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
      // a failing action writes nothing, or post_fail where it chose to fail (not every failure)
      can_[0][id] = !a.pre.empty() || (m_.choices && a.may_fail);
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
    const bool every = base_type(node.type) == NodeType::fallback;  // a plan runs one child, else all of them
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
    if (node.type == NodeType::action && m.choices && m.actions[node.action].may_fail)
      for (CondId c : m.failure_counter) set_bit(into, vars.bit(c));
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
    if (base_type(node.type) == NodeType::if_then_else) {
      if_then_else_live(node, reads, w, live, after);
      continue;
    }
    for (std::size_t j = node.children.size(); j-- > 0;) {
      const NodeId c = node.children[j];
      std::copy_n(after.begin(), w, &live[c * w]);
      if (ticked_again) add(&live[c * w], c);
      if (!execution && base_type(node.type) != NodeType::sequence) continue;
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

}  // namespace cbt
