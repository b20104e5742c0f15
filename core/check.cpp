// Model checks. Every defined action is checked, whether the tree uses it or not, because a
// contradictory action is a modelling error the designer wants to hear about before using it.
#include "core/check.hpp"

#include <unordered_map>

namespace cbt {
namespace {

std::string lit_text(const Model& m, Lit l) { return (l.positive ? "'" : "'!") + m.conditions[l.cond] + "'"; }

// Assumptions 3 and 4: no literal set holds c and !c. Reports the later of the two.
template <class Report>
void check_consistent(const Model& m, const std::vector<Lit>& lits, const char* what, Report report) {
  std::unordered_map<CondId, std::size_t> first;
  for (std::size_t i = 0; i < lits.size(); ++i) {
    auto [it, inserted] = first.emplace(lits[i].cond, i);
    if (!inserted && lits[it->second].positive != lits[i].positive)
      report(i, std::string(what) + " holds both " + lit_text(m, lits[it->second]) + " and " + lit_text(m, lits[i]));
  }
}

// Assumption 5 and the paper's restriction that a parallel's children are execution nodes.
void check_parallel(const Model& m, NodeId id, std::vector<CheckIssue>& out) {
  const Node& par = m.nodes[id];
  struct Writer {
    std::size_t child;
    bool positive;
  };
  std::unordered_map<CondId, Writer> writers;
  for (std::size_t k = 0; k < par.children.size(); ++k) {
    const Node& child = m.nodes[par.children[k]];
    if (child.type == NodeType::condition) continue;  // Post = {}: writes nothing
    if (child.type != NodeType::action) {
      out.push_back({CheckIssue::Where::node_child, id, k, "a parallel's children must be actions or conditions"});
      continue;
    }
    const Action& a = m.actions[child.action];
    for (Lit l : a.post) {
      auto [it, inserted] = writers.emplace(l.cond, Writer{k, l.positive});
      if (!inserted && it->second.positive != l.positive) {
        const Action& other = m.actions[m.nodes[par.children[it->second.child]].action];
        out.push_back({CheckIssue::Where::node_child, id, k,
                       "postcondition " + lit_text(m, l) + " of action '" + a.name + "' conflicts with " +
                           lit_text(m, l.negated()) + " of action '" + other.name + "' (child " +
                           std::to_string(it->second.child) + ") of the same parallel"});
      }
    }
  }
}

// What only the plans semantics asks: the paper's parallel (leaves that share one step,
// assumption 5) and no node the paper does not define.
void check_plans_only(const Model& m, NodeId id, std::vector<CheckIssue>& out) {
  const Node& n = m.nodes[id];
  const std::string needs = " needs \"semantics\": \"execution\" (the plans semantics of the paper has no ";
  if (is_decorator(n.type)) out.push_back({CheckIssue::Where::node, id, 0, "a decorator" + needs + "decorators)"});
  if (n.type != NodeType::parallel) return;
  if (n.success_threshold != 0 && n.success_threshold != n.children.size())
    out.push_back({CheckIssue::Where::node_field, id, 0, "a success threshold below the number of children" + needs +
                   "thresholds: all children run in one step)", "success_threshold"});
  if (n.failure_threshold != 0)
    out.push_back({CheckIssue::Where::node_field, id, 0, "a failure threshold" + needs +
                   "thresholds: all children run in one step)", "failure_threshold"});
  check_parallel(m, id, out);
}

}  // namespace

std::vector<CheckIssue> check(const Model& m, Semantics semantics) {
  std::vector<CheckIssue> out;
  for (std::uint32_t a = 0; a < m.actions.size(); ++a) {
    check_consistent(m, m.actions[a].pre, "pre", [&](std::size_t i, std::string d) {
      out.push_back({CheckIssue::Where::action_pre, a, i, std::move(d)});
    });
    check_consistent(m, m.actions[a].post, "post", [&](std::size_t i, std::string d) {
      out.push_back({CheckIssue::Where::action_post, a, i, std::move(d)});
    });
  }
  for (NodeId id = 0; id < m.nodes.size(); ++id) {
    const Node& n = m.nodes[id];
    bool inner = n.type == NodeType::sequence || n.type == NodeType::fallback || n.type == NodeType::parallel;
    if (inner && n.children.empty())
      out.push_back({CheckIssue::Where::node_children, id, 0, "children must not be empty"});
    if (is_decorator(n.type) && n.children.size() != 1)
      out.push_back({CheckIssue::Where::node, id, 0, "a decorator needs exactly one child"});
    if ((n.type == NodeType::repeat || n.type == NodeType::retry) && n.count == 0)
      out.push_back({CheckIssue::Where::node_field, id, 0, "count must be at least 1", "count"});
    if (n.type == NodeType::parallel)
      for (auto [value, field] : {std::pair{n.success_threshold, "success_threshold"},
                                  std::pair{n.failure_threshold, "failure_threshold"}})
        if (value > n.children.size())
          out.push_back({CheckIssue::Where::node_field, id, 0,
                         "must be at most the number of children (" + std::to_string(n.children.size()) + ")", field});
    if (semantics != Semantics::execution) check_plans_only(m, id, out);  // compare solves plans too
  }
  check_consistent(m, m.goal, "goal", [&](std::size_t i, std::string d) {
    out.push_back({CheckIssue::Where::goal, 0, i, std::move(d)});
  });
  return out;
}

}  // namespace cbt
