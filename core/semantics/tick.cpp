#include "core/semantics/tick.hpp"

#include <algorithm>
#include <limits>

#include "core/semantics/schedule.hpp"

namespace cbt {
namespace {

std::uint32_t saturated(std::uint64_t v) {
  return static_cast<std::uint32_t>(std::min<std::uint64_t>(v, std::numeric_limits<std::uint32_t>::max()));
}

// The concrete tick, remembering which conditions of the initial state it read. A condition
// not `fixed` is decided true where the tick first reads it (for_each_run() takes the other
// value as another run); a trace, when given, gets one step per node ticked. Recursion as deep
// as the tree, which api/'s depth limit bounds.
class Ticker {
 public:
  Ticker(const Model& m, std::vector<bool> initial, std::vector<bool> fixed, std::vector<TickStep>* trace = nullptr)
      : m_(m), value_(std::move(initial)), fixed_(std::move(fixed)), known_(value_.size(), false), trace_(trace) {}

  bool holds(Lit l) {
    if (!known_[l.cond]) {
      known_[l.cond] = true;
      if (!fixed_[l.cond]) {
        value_[l.cond] = true;
        decided_.push_back(l.cond);
      }
      read_.push_back({l.cond, value_[l.cond]});
    }
    if (value_[l.cond] != l.positive) false_literal_ = l;
    return value_[l.cond] == l.positive;
  }
  void write(Lit l) {
    known_[l.cond] = true;
    value_[l.cond] = l.positive;
  }

  bool tick(NodeId id) {
    if (!trace_) return tick_node(id);
    const std::size_t at = trace_->size();
    trace_->push_back({id, false, std::nullopt});
    false_literal_.reset();
    const bool success = tick_node(id);
    (*trace_)[at].success = success;
    const NodeType t = m_.nodes[id].type;
    if (!success && (t == NodeType::action || t == NodeType::condition)) (*trace_)[at].false_literal = false_literal_;
    return success;
  }

  // The first literal of the goal that does not hold, if any.
  std::optional<Lit> false_goal() {
    for (Lit l : m_.goal)
      if (!holds(l)) return l;
    return std::nullopt;
  }

  Cube take_read() {
    std::sort(read_.begin(), read_.end());
    return std::move(read_);
  }
  const std::vector<CondId>& decided() const { return decided_; }  // in the order they were read

 private:
  bool tick_node(NodeId id) {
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
      case NodeType::always_success: return true;
      case NodeType::always_failure: return false;
      case NodeType::if_then_else:
        if (tick(n.children[0])) return tick(n.children[1]);
        return n.children.size() > 2 && tick(n.children[2]);
      case NodeType::parallel_all: return tick_parallel_all(n);
    }
    return false;
  }

  bool tick_parallel_all(const Node& n) {
    std::uint32_t failed = 0;
    for (NodeId c : n.children) failed += tick(c) ? 0 : 1;
    return failed < max_failures(n);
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

  const Model& m_;
  std::vector<bool> value_, fixed_, known_;
  std::vector<TickStep>* trace_;
  std::optional<Lit> false_literal_;  // the last literal read that was false
  std::vector<CondId> decided_;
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
  Ticker t(m, initial, std::vector<bool>(initial.size(), true));
  TickRun run;
  run.success = t.tick(0) && !t.false_goal();
  run.read = t.take_read();
  return run;
}

void for_each_run(const Model& m, const Cube& cube, const Deadline& deadline,
                  const std::function<bool(TracedRun&&)>& visit) {
  // A run took `true` for each condition it decided; the states with `false` at decision k
  // (and the earlier decisions as taken) are runs of their own: a Split, made into a cube only
  // when its turn comes, since a visit that stops early never needs most of them (making them
  // all at once cost a copy of the run's cube per decision).
  struct Decisions {
    Cube states;
    std::vector<CondId> decided;
  };
  struct Split {
    std::size_t of, k;
  };
  std::vector<Decisions> runs;
  std::vector<Split> pending;
  Cube states = cube;
  for (bool first = true; first || !pending.empty(); first = false) {
    deadline.throw_if_expired();
    if (!first) {
      const Split split = pending.back();
      pending.pop_back();
      Decisions& d = runs[split.of];
      states = d.states;
      for (std::size_t i = 0; i < split.k; ++i) states.push_back({d.decided[i], true});
      states.push_back({d.decided[split.k], false});
      std::sort(states.begin(), states.end());
      if (split.k == 0) d = {};  // its last split
    }
    std::vector<bool> value(m.conditions.size(), false), fixed(m.conditions.size(), false);
    for (Lit l : states) {
      value[l.cond] = l.positive;
      fixed[l.cond] = true;
    }
    TracedRun run;
    Ticker t(m, std::move(value), std::move(fixed), &run.trace);
    run.success = t.tick(0);
    if (run.success) run.false_goal = t.false_goal();
    run.success = run.success && !run.false_goal;
    const std::vector<CondId>& decided = t.decided();
    if (!decided.empty()) {
      for (std::size_t k = 0; k < decided.size(); ++k) pending.push_back({runs.size(), k});
      runs.push_back({states, decided});
      for (CondId c : decided) states.push_back({c, true});
      std::sort(states.begin(), states.end());
    }
    run.states = std::move(states);
    if (!visit(std::move(run))) return;
  }
}

}  // namespace cbt
