#include "core/tick.hpp"

#include <algorithm>
#include <limits>

#include "core/schedule.hpp"

namespace cbt {
namespace {

std::uint32_t saturated(std::uint64_t v) {
  return static_cast<std::uint32_t>(std::min<std::uint64_t>(v, std::numeric_limits<std::uint32_t>::max()));
}

// The concrete tick, remembering which conditions of the initial state it read. Recursion as
// deep as the tree, which api/'s depth limit bounds.
class Ticker {
 public:
  Ticker(const Model& m, const std::vector<bool>& initial)
      : m_(m), value_(initial), known_(initial.size(), false) {}

  bool holds(Lit l) {
    if (!known_[l.cond]) {
      known_[l.cond] = true;
      read_.push_back({l.cond, value_[l.cond]});
    }
    return value_[l.cond] == l.positive;
  }
  void write(Lit l) {
    known_[l.cond] = true;
    value_[l.cond] = l.positive;
  }

  bool tick(NodeId id) {
    const Node& n = m_.nodes[id];
    switch (n.type) {
      case NodeType::action: {
        const Action& a = m_.actions[n.action];
        for (Lit l : a.pre)
          if (!holds(l)) return false;  // the first literal that fails is all the run reads
        for (Lit l : a.post) write(l);
        return true;
      }
      case NodeType::condition: return holds(n.lit);
      case NodeType::sequence:
        return std::all_of(n.children.begin(), n.children.end(), [&](NodeId c) { return tick(c); });
      case NodeType::fallback:
        return std::any_of(n.children.begin(), n.children.end(), [&](NodeId c) { return tick(c); });
      case NodeType::parallel: return tick_parallel(n);
      case NodeType::inverter: return !tick(n.children[0]);
      case NodeType::force_success:
      case NodeType::force_failure: tick(n.children[0]); return n.type == NodeType::force_success;
      case NodeType::repeat:
        for (std::uint32_t i = 0; i < n.count; ++i)
          if (!tick(n.children[0])) return false;
        return true;
      case NodeType::retry:
        for (std::uint32_t i = 0; i < n.count; ++i)
          if (tick(n.children[0])) return true;
        return false;
    }
    return false;
  }

  bool tick_parallel(const Node& n) {
    const std::uint32_t need = success_threshold(n), fail = failure_threshold(n);
    std::uint32_t succeeded = 0, failed = 0;
    for (NodeId c : n.children) {
      (tick(c) ? succeeded : failed) += 1;
      if (succeeded >= need) return true;
      if (failed >= fail) return false;
    }
    return false;  // not reached: one of the thresholds is met by the last child
  }

  Cube take_read() {
    std::sort(read_.begin(), read_.end());
    return std::move(read_);
  }

 private:
  const Model& m_;
  std::vector<bool> value_, known_;
  Cube read_;
};

}  // namespace

std::uint32_t success_threshold(const Node& p) {
  return p.success_threshold ? p.success_threshold : static_cast<std::uint32_t>(p.children.size());
}

std::uint32_t failure_threshold(const Node& p) {
  const auto k = static_cast<std::uint32_t>(p.children.size());
  const std::uint32_t out_of_reach = k - success_threshold(p) + 1;
  return p.failure_threshold ? std::min(p.failure_threshold, out_of_reach) : out_of_reach;
}

std::vector<std::uint32_t> tick_lengths(const Model& m) {
  std::vector<std::uint32_t> len(m.nodes.size(), 1);
  for (std::size_t i = m.nodes.size(); i-- > 0;) {  // children have larger ids: seen first
    const Node& n = m.nodes[i];
    if (n.type == NodeType::action || n.type == NodeType::condition || n.children.empty()) continue;
    std::uint64_t sum = 0;
    for (NodeId c : n.children) sum += len[c];
    const bool counted = n.type == NodeType::repeat || n.type == NodeType::retry;
    const std::uint64_t times = counted ? std::max<std::uint32_t>(n.count, 1) : 1;
    const std::uint64_t most = std::numeric_limits<std::uint32_t>::max();
    len[i] = saturated(sum > most / times ? most : sum * times);
  }
  return len;
}

std::uint32_t horizon_of(const Model& m, Semantics semantics) {
  if (m.nodes.empty()) return 0;
  switch (semantics) {
    case Semantics::plans: return node_lengths(m)[0];
    case Semantics::execution: return tick_lengths(m)[0];
    case Semantics::compare: return std::max(node_lengths(m)[0], tick_lengths(m)[0]);
  }
  return 0;
}

TickRun tick_from(const Model& m, const std::vector<bool>& initial) {
  Ticker t(m, initial);
  TickRun run;
  run.success = t.tick(0) && std::all_of(m.goal.begin(), m.goal.end(), [&](Lit l) { return t.holds(l); });
  run.read = t.take_read();
  return run;
}

}  // namespace cbt
