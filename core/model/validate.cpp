// Model checks. Every defined action is checked, whether the tree uses it or not, because a
// contradictory action is a modelling error the designer wants to hear about before using it.
#include "core/model/validate.hpp"

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>

namespace cbt {
namespace {

std::string lit_text(const Model& m, Lit l) { return (l.positive ? "'" : "'!") + m.conditions[l.cond] + "'"; }

// The first literal of each condition in one literal set, as (index << 1 | positive) + 1 by
// CondId (0: not met yet); one array for all the sets of a check, cleared after each.
class FirstLiterals {
 public:
  explicit FirstLiterals(std::size_t conditions) : first_(conditions, 0) {}
  // The index and sign of the first literal of `l.cond` met, after noting `l` at `index` if it is the first.
  std::pair<std::size_t, bool> meet(Lit l, std::size_t index) {
    std::uint64_t& f = first_[l.cond];
    if (f == 0) {
      f = (std::uint64_t{index} << 1 | l.positive) + 1;
      met_.push_back(l.cond);
    }
    return {static_cast<std::size_t>((f - 1) >> 1), ((f - 1) & 1) != 0};
  }
  void clear() {
    for (CondId c : met_) first_[c] = 0;
    met_.clear();
  }

 private:
  std::vector<std::uint64_t> first_;
  std::vector<CondId> met_;
};

// Assumptions 3 and 4: no literal set holds c and !c. Reports the later of the two.
template <class Report>
void check_consistent(const Model& m, const std::vector<Lit>& lits, const char* what, FirstLiterals& first,
                      Report report) {
  for (std::size_t i = 0; i < lits.size(); ++i) {
    auto [at, positive] = first.meet(lits[i], i);
    if (positive != lits[i].positive)
      report(i, std::string(what) + " holds both " + lit_text(m, lits[at]) + " and " + lit_text(m, lits[i]));
  }
  first.clear();
}

// Assumption 5 and the paper's restriction that a parallel's children are execution nodes.
void check_parallel(const Model& m, NodeId id, FirstLiterals& writers, std::vector<ValidationIssue>& out) {
  const Node& par = m.nodes[id];
  for (std::size_t k = 0; k < par.children.size(); ++k) {
    const Node& child = m.nodes[par.children[k]];
    if (child.type == NodeType::condition) continue;  // Post = {}: writes nothing
    if (child.type != NodeType::action) {
      out.push_back({ValidationIssue::Where::node_child, id, k, "a parallel's children must be actions or conditions"});
      continue;
    }
    const Action& a = m.actions[child.action];
    for (Lit l : a.post) {
      auto [writer, positive] = writers.meet(l, k);
      if (positive != l.positive) {
        const Action& other = m.actions[m.nodes[par.children[writer]].action];
        out.push_back({ValidationIssue::Where::node_child, id, k,
                       "postcondition " + lit_text(m, l) + " of action '" + a.name + "' conflicts with " +
                           lit_text(m, l.negated()) + " of action '" + other.name + "' (child " +
                           std::to_string(writer) + ") of the same parallel"});
      }
    }
  }
  writers.clear();
}

// What only the plans semantics asks: the paper's parallel (leaves that share one step,
// assumption 5) and no node the paper does not define.
void check_plans_only(const Model& m, NodeId id, FirstLiterals& writers, std::vector<ValidationIssue>& out) {
  const Node& n = m.nodes[id];
  static const std::string needs = " needs \"semantics\": \"execution\" (the plans semantics of the paper has no ";
  if (is_decorator(n.type)) out.push_back({ValidationIssue::Where::node, id, 0, "a decorator" + needs + "decorators)"});
  if (execution_only(n.type) && !is_decorator(n.type)) {
    const std::string type(to_string(n.type));
    const char* article = std::string_view("aeiou").find(type[0]) != std::string_view::npos ? "an " : "a ";
    out.push_back({ValidationIssue::Where::node, id, 0, article + type + needs + "such node)"});
  }
  if (n.type != NodeType::parallel) return;
  if (n.success_threshold != 0 && n.success_threshold != n.children.size())
    out.push_back(
        {ValidationIssue::Where::node_field, id, 0,
         "a success threshold below the number of children" + needs + "thresholds: all children run in one step)",
         "success_threshold"});
  if (n.failure_threshold != 0)
    out.push_back({ValidationIssue::Where::node_field, id, 0,
                   "a failure threshold" + needs + "thresholds: all children run in one step)", "failure_threshold"});
  check_parallel(m, id, writers, out);
}

// The structural rules: children where a node needs them, counts and thresholds in range.
void check_shape(const Model& m, NodeId id, std::vector<ValidationIssue>& out) {
  const Node& n = m.nodes[id];
  const NodeType t = base_type(n.type);
  const bool inner = t == NodeType::sequence || t == NodeType::fallback || t == NodeType::parallel ||
                     t == NodeType::parallel_all || t == NodeType::round_robin;
  if (inner && n.children.empty())
    out.push_back({ValidationIssue::Where::node_children, id, 0, "children must not be empty"});
  if (is_decorator(n.type) && n.children.size() != 1)
    out.push_back({ValidationIssue::Where::node, id, 0, "a decorator needs exactly one child"});
  if (t == NodeType::if_then_else && (n.children.size() < 2 || n.children.size() > 3))
    out.push_back(
        {ValidationIssue::Where::node_children, id, 0,
         "an if_then_else needs two or three children (if, then, else), not " + std::to_string(n.children.size())});
  if (t == NodeType::recovery && n.children.size() != 2)
    out.push_back(
        {ValidationIssue::Where::node_children, id, 0,
         "a recovery needs two children (the action and its recovery), not " + std::to_string(n.children.size())});
  if ((n.type == NodeType::repeat || n.type == NodeType::retry) && n.count == 0)
    out.push_back({ValidationIssue::Where::node_field, id, 0, "count must be at least 1", "count"});
  if (n.type == NodeType::parallel_all && n.failure_threshold > n.children.size())
    out.push_back({ValidationIssue::Where::node_field, id, 0,
                   "must be at most the number of children (" + std::to_string(n.children.size()) + ")",
                   "max_failures"});
  if (n.type == NodeType::parallel)
    for (auto [value, field] :
         {std::pair{n.success_threshold, "success_threshold"}, std::pair{n.failure_threshold, "failure_threshold"}})
      if (value > n.children.size())
        out.push_back({ValidationIssue::Where::node_field, id, 0,
                       "must be at most the number of children (" + std::to_string(n.children.size()) + ")", field});
}

}  // namespace

std::vector<ValidationIssue> validate(const Model& m, Semantics semantics) {
  std::vector<ValidationIssue> out;
  FirstLiterals first(m.conditions.size());
  for (std::uint32_t a = 0; a < m.actions.size(); ++a) {
    check_consistent(m, m.actions[a].pre, "pre", first, [&](std::size_t i, std::string d) {
      out.push_back({ValidationIssue::Where::action_pre, a, i, std::move(d)});
    });
    check_consistent(m, m.actions[a].post, "post", first, [&](std::size_t i, std::string d) {
      out.push_back({ValidationIssue::Where::action_post, a, i, std::move(d)});
    });
    check_consistent(m, m.actions[a].post_fail, "post_fail", first, [&](std::size_t i, std::string d) {
      out.push_back({ValidationIssue::Where::action_post_fail, a, i, std::move(d)});
    });
  }
  for (NodeId id = 0; id < m.nodes.size(); ++id) {
    check_shape(m, id, out);
    if (semantics != Semantics::execution) check_plans_only(m, id, first, out);  // compare solves plans too
  }
  check_consistent(m, m.goal, "goal", first, [&](std::size_t i, std::string d) {
    out.push_back({ValidationIssue::Where::goal, 0, i, std::move(d)});
  });
  return out;
}

}  // namespace cbt
