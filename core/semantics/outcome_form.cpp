#include "core/semantics/outcome_form.hpp"

#include <algorithm>
#include <string>

namespace cbt {
namespace {

// The model with its root under Inverter(Sequence(root, goal...)) and no goal: pre-order ids,
// the two new nodes first, the goal's conditions after the old tree.
void wrap_failing(Model& m) {
  const auto shift = NodeId(2);
  const auto old_nodes = static_cast<NodeId>(m.nodes.size());
  for (Node& n : m.nodes)
    for (NodeId& c : n.children) c += shift;
  Node inverter, sequence;
  inverter.type = NodeType::inverter;
  inverter.children = {1};
  sequence.type = NodeType::sequence;
  sequence.children = {shift};
  std::vector<Node> goal;
  for (Lit l : m.goal) {
    sequence.children.push_back(old_nodes + shift + static_cast<NodeId>(goal.size()));
    Node c;
    c.type = NodeType::condition;
    c.lit = l;
    goal.push_back(c);
  }
  m.nodes.insert(m.nodes.begin(), {inverter, sequence});
  m.nodes.insert(m.nodes.end(), goal.begin(), goal.end());
  m.goal.clear();
}

std::uint64_t add(std::uint64_t a, std::uint64_t b) { return a > UINT64_MAX - b ? UINT64_MAX : a + b; }

}  // namespace

OutcomeForm outcome_form(const Model& one_tick, std::optional<std::uint32_t> max_failures, bool failing) {
  OutcomeForm out{one_tick, one_tick.conditions.size()};
  Model& m = out.model;
  m.choices = true;
  for (std::uint32_t j = 1; max_failures && j <= *max_failures; ++j) {
    m.failure_counter.push_back(static_cast<CondId>(m.conditions.size()));
    m.conditions.push_back("failures>=" + std::to_string(j));
  }
  if (failing) wrap_failing(m);
  return out;
}

FailureBound failure_bound(const Model& one_tick, std::optional<std::uint32_t> max_failures) {
  const std::uint64_t ticks = may_fail_ticks(one_tick);
  const auto most = static_cast<std::uint32_t>(std::min<std::uint64_t>(ticks, max_failures.value_or(~0u)));
  return {most, most < ticks ? std::optional<std::uint32_t>(most) : std::nullopt};
}

std::uint64_t may_fail_ticks(const Model& m) {
  std::vector<std::uint64_t> ticks(m.nodes.size(), 0);
  for (std::size_t id = m.nodes.size(); id-- > 0;) {
    const Node& n = m.nodes[id];
    if (n.type == NodeType::action) ticks[id] = m.actions[n.action].may_fail ? 1 : 0;
    for (NodeId c : n.children) ticks[id] = add(ticks[id], ticks[c]);
    if (n.type == NodeType::repeat || n.type == NodeType::retry)
      ticks[id] = ticks[id] != 0 && n.count > UINT64_MAX / ticks[id] ? UINT64_MAX : ticks[id] * n.count;
  }
  return ticks.empty() ? 0 : ticks[0];
}

std::vector<Cube> at_no_failures(std::vector<Cube> cubes, const OutcomeForm& form) {
  const auto counted = [&](Lit l) { return l.cond >= form.conditions; };
  std::erase_if(cubes, [&](const Cube& c) {
    return std::any_of(c.begin(), c.end(), [&](Lit l) { return counted(l) && l.positive; });
  });
  for (Cube& c : cubes) std::erase_if(c, counted);
  return cubes;
}

}  // namespace cbt
