// The plans of a CBT (section 3.3), in the paper's form and in the compact selector form.
// Both rely on the static timing of schedule.hpp: every node has one start step, so the formula
// of a node depends on the node alone and is built bottom-up (children have larger ids).
#include <algorithm>
#include <map>

#include "core/encode/encoding.hpp"

namespace cbt {

// Algorithm 1. An execution unit at t (an action, a condition's dummy action, a NoOp, or a
// parallel's set of children) is "exactly these actions at t": each a_t, and not b_t for
// every other action b of A.
void encode_plans_paper(Encoding& e) {
  const Model& m = e.model();
  const Schedule& s = e.sched();
  std::map<std::pair<std::uint32_t, std::vector<ActionId>>, z3::expr> exactly_cache;
  auto exactly = [&](std::uint32_t t, std::vector<ActionId> set) {
    std::sort(set.begin(), set.end());
    auto key = std::make_pair(t, set);
    if (auto it = exactly_cache.find(key); it != exactly_cache.end()) return it->second;
    z3::expr_vector lits(e.ctx());
    for (ActionId b = 0; b < s.actions.size(); ++b) {
      bool in = std::binary_search(set.begin(), set.end(), b);
      lits.push_back(in ? e.action(b, t) : !e.action(b, t));
    }
    z3::expr term = conjunction(e.ctx(), lits);
    exactly_cache.emplace(std::move(key), term);
    return term;
  };

  std::vector<z3::expr> f;
  f.reserve(m.nodes.size());
  for (NodeId id = 0; id < m.nodes.size(); ++id) f.push_back(e.ctx().bool_val(true));
  for (std::size_t i = m.nodes.size(); i-- > 0;) {
    const Node& n = m.nodes[i];
    const std::uint32_t t = s.start[i];
    z3::expr_vector parts(e.ctx());
    switch (base_type(n.type)) {
      case NodeType::action:
      case NodeType::condition: f[i] = exactly(t, {s.node_action[i]}); break;
      case NodeType::parallel: {
        std::vector<ActionId> set;
        for (NodeId c : n.children) set.push_back(s.node_action[c]);
        set.erase(std::unique((std::sort(set.begin(), set.end()), set.begin()), set.end()), set.end());
        f[i] = exactly(t, set);
        break;
      }
      case NodeType::sequence:
        for (NodeId c : n.children) parts.push_back(f[c]);
        f[i] = conjunction(e.ctx(), parts);
        break;
      case NodeType::fallback:
        for (NodeId c : n.children) {
          // The child is padded in front with NoOps up to the fallback's length.
          z3::expr_vector padded(e.ctx());
          for (std::uint32_t p = t; p < s.start[c]; ++p) padded.push_back(exactly(p, {s.noop}));
          padded.push_back(f[c]);
          parts.push_back(conjunction(e.ctx(), padded));
        }
        f[i] = disjunction(e.ctx(), parts);
        break;
      default:  // the decorators, the execution semantics' only: validate() refuses them under plans
        break;
    }
  }
  Family& fam = e.family("plans", "the plans of the tree (Algorithm 1)");
  fam.terms.push_back(f[0]);
  if (e.named()) fam.labels.push_back("plans");
}

// Selector form. sel(n) says "node n is part of the chosen plan": the root is, children of a
// sequence or parallel are exactly when their parent is, and a fallback that is chosen chooses
// exactly one child. A leaf (or a NoOp of a padded fallback child) that is chosen puts its
// action at its step, and an action is at a step only if some chosen leaf puts it there, so
// the actions at every step are exactly those of one plan, as in the paper form.
void encode_plans_selectors(Encoding& e) {
  const Model& m = e.model();
  const Schedule& s = e.sched();
  Family& fam = e.family("plans", "the plans of the tree (selector form)");
  std::vector<z3::expr> sel;
  sel.reserve(m.nodes.size());
  for (NodeId id = 0; id < m.nodes.size(); ++id) sel.push_back(e.ctx().bool_val(true));

  // (step, action) -> the selectors that put that action at that step.
  std::map<std::pair<std::uint32_t, ActionId>, z3::expr_vector> puts;
  auto put = [&](std::uint32_t t, ActionId a, const z3::expr& why) {
    auto it = puts.try_emplace({t, a}, e.ctx()).first;
    it->second.push_back(why);
  };

  for (NodeId id = 0; id < m.nodes.size(); ++id) {  // parents before children
    const Node& n = m.nodes[id];
    switch (base_type(n.type)) {
      case NodeType::action:
      case NodeType::condition: put(s.start[id], s.node_action[id], sel[id]); break;
      case NodeType::sequence:
      case NodeType::parallel:
        for (NodeId c : n.children) sel[c] = sel[id];
        break;
      case NodeType::fallback: {
        if (n.children.size() == 1) {
          sel[n.children[0]] = sel[id];
        } else {
          z3::expr_vector choice(e.ctx());
          for (NodeId c : n.children) {
            sel[c] = e.fresh("s:" + std::to_string(c));
            choice.push_back(sel[c]);
            fam.terms.push_back(z3::implies(sel[c], sel[id]));
          }
          fam.terms.push_back(z3::implies(sel[id], disjunction(e.ctx(), choice)));
          fam.terms.push_back(z3::atmost(choice, 1));
        }
        for (NodeId c : n.children)
          for (std::uint32_t p = s.start[id]; p < s.start[c]; ++p) put(p, s.noop, sel[c]);
        break;
      }
      default:  // the decorators, the execution semantics' only: validate() refuses them under plans
        break;
    }
  }

  std::vector<std::vector<ActionId>> slots(e.horizon());
  for (const auto& [key, why] : puts) slots[key.first].push_back(key.second);  // sorted by map order
  for (std::uint32_t t = 0; t < e.horizon(); ++t) e.add_slots(t, std::move(slots[t]));
  for (const auto& [key, why] : puts) fam.terms.push_back(e.action(key.second, key.first) == disjunction(e.ctx(), why));
  e.set_selected(std::move(sel));
}

}  // namespace cbt
