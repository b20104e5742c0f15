#include "core/semantics/schedule.hpp"

#include <algorithm>
#include <limits>
#include <map>

namespace cbt {

std::vector<std::uint32_t> node_lengths(const Model& m) {
  std::vector<std::uint32_t> len(m.nodes.size(), 1);
  // Children have larger ids than their parent: walking down the ids sees children first.
  for (std::size_t i = m.nodes.size(); i-- > 0;) {
    const Node& n = m.nodes[i];
    if (base_type(n.type) == NodeType::sequence) {
      std::uint64_t sum = 0;
      for (NodeId c : n.children) sum += len[c];
      len[i] = static_cast<std::uint32_t>(std::min<std::uint64_t>(sum, std::numeric_limits<std::uint32_t>::max()));
    } else if (base_type(n.type) == NodeType::fallback) {
      std::uint32_t mx = 0;
      for (NodeId c : n.children) mx = std::max(mx, len[c]);
      len[i] = std::max<std::uint32_t>(mx, 1);
    }
  }
  return len;
}

Schedule schedule(const Model& m) {
  Schedule s;
  s.actions = m.actions;
  s.model_actions = m.actions.size();
  s.length = node_lengths(m);
  s.horizon = m.nodes.empty() ? 0 : s.length[0];
  s.start.assign(m.nodes.size(), 0);
  s.node_action.assign(m.nodes.size(), 0);

  std::map<Lit, ActionId> checks;
  for (NodeId id = 0; id < m.nodes.size(); ++id) {  // parents before children
    const Node& n = m.nodes[id];
    switch (base_type(n.type)) {
      case NodeType::action: s.node_action[id] = n.action; break;
      case NodeType::condition: {
        auto [it, inserted] = checks.emplace(n.lit, static_cast<ActionId>(s.actions.size()));
        if (inserted)
          s.actions.push_back(
              {"(check " + std::string(n.lit.positive ? "" : "!") + m.conditions[n.lit.cond] + ")", {n.lit}, {}});
        s.node_action[id] = it->second;
        break;
      }
      case NodeType::sequence: {
        std::uint32_t t = s.start[id];
        for (NodeId c : n.children) {
          s.start[c] = t;
          t += s.length[c];
        }
        break;
      }
      case NodeType::fallback:
        for (NodeId c : n.children) {
          s.start[c] = s.start[id] + s.length[id] - s.length[c];
          if (s.length[c] < s.length[id]) s.has_noop = true;
        }
        break;
      case NodeType::parallel:
        for (NodeId c : n.children) s.start[c] = s.start[id];
        break;
      default:  // the decorators, the execution semantics' only: validate() refuses them under plans
        break;
    }
  }
  if (s.has_noop) {
    s.noop = static_cast<ActionId>(s.actions.size());
    s.actions.push_back({"(noop)", {}, {}});
  }
  return s;
}

}  // namespace cbt
