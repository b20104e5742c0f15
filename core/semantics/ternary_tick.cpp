// Each rule below is the concrete rule of core/semantics/tick.cpp applied to a set of states at once: a
// node's Success state covers every state its runs that succeed end in, likewise its Failure
// state, and an absent one means no run ends that way. Recursion as deep as the tree, which
// api/'s depth limit bounds, as for the concrete tick.
#include "core/semantics/ternary_tick.hpp"

#include <algorithm>

#include "core/semantics/tick.hpp"

namespace cbt {

TernaryTick::TernaryTick(const Model& m) : m_(m), w_(words_for(m.conditions.size())) {}

int TernaryTick::value(const State& s, Lit l) const {
  if (has_bit(s.data(), (l.positive ? 0 : 64 * w_) + l.cond)) return 1;
  if (has_bit(s.data(), (l.positive ? 64 * w_ : 0) + l.cond)) return 0;
  return -1;
}

void TernaryTick::assume(State& s, Lit l) const {
  const std::size_t k = l.cond / 64;
  const Word bit = Word(1) << (l.cond % 64);
  s[l.positive ? k : w_ + k] |= bit;
  s[l.positive ? w_ + k : k] &= ~bit;
}

void TernaryTick::join(std::optional<State>& into, std::optional<State> from) {
  if (!from) return;
  if (!into) {
    into = std::move(from);
    return;
  }
  for (std::size_t k = 0; k < into->size(); ++k) (*into)[k] &= (*from)[k];
}

bool TernaryTick::surely_succeeds(const Cube& cube) {
  State s(2 * w_, 0);
  for (Lit l : cube) assume(s, l);
  root_may_fail_ = false;
  Ends root = tick(0, std::move(s), true);
  if (root_may_fail_ || root.failure || !root.success) return false;
  return std::all_of(m_.goal.begin(), m_.goal.end(), [&](Lit l) { return value(*root.success, l) == 1; });
}

TernaryTick::Ends TernaryTick::tick_action(const Action& a, State s) {
  std::size_t unknown = 0;
  Lit only{};
  for (Lit l : a.pre) {
    const int v = value(s, l);
    if (v == 0) return {std::nullopt, std::move(s)};
    if (v < 0) {
      ++unknown;
      only = l;
    }
  }
  Ends out;
  if (unknown > 0) {
    out.failure = s;
    if (unknown == 1) assume(*out.failure, only.negated());  // the one literal it can fail on
    for (Lit l : a.pre) assume(s, l);
  }
  for (Lit l : a.post) assume(s, l);
  out.success = std::move(s);
  return out;
}

TernaryTick::Ends TernaryTick::tick_condition(Lit l, State s) {
  const int v = value(s, l);
  if (v == 1) return {std::move(s), std::nullopt};
  if (v == 0) return {std::nullopt, std::move(s)};
  Ends out{s, std::move(s)};
  assume(*out.success, l);
  assume(*out.failure, l.negated());
  return out;
}

// The chain goes on while its parts end `on`; each part that may stop it adds its state to
// the chain's other end.
TernaryTick::Ends TernaryTick::tick_chain(const Node& n, State s, bool fatal) {
  const bool on = base_type(n.type) == NodeType::sequence || n.type == NodeType::repeat;
  const bool counted = n.type == NodeType::repeat || n.type == NodeType::retry;
  const std::size_t parts = counted ? n.count : n.children.size();
  std::optional<State> stopped;
  for (std::size_t j = 0; j < parts; ++j) {
    Ends e = tick(n.children[counted ? 0 : j], std::move(s), fatal && (on || j + 1 == parts));
    join(stopped, std::move(on ? e.failure : e.success));
    std::optional<State>& going = on ? e.success : e.failure;
    if (!going) return on ? Ends{std::nullopt, std::move(stopped)} : Ends{std::move(stopped), std::nullopt};
    s = std::move(*going);
  }
  return on ? Ends{std::move(s), std::move(stopped)} : Ends{std::move(stopped), std::move(s)};
}

TernaryTick::Ends TernaryTick::tick_if_then_else(const Node& n, State s, bool fatal) {
  Ends test = tick(n.children[0], std::move(s), fatal && n.children.size() < 3);
  Ends out;
  if (test.success) out = tick(n.children[1], std::move(*test.success), fatal);
  if (!test.failure) return out;
  if (n.children.size() < 3) {
    join(out.failure, std::move(test.failure));
    return out;
  }
  Ends other = tick(n.children[2], std::move(*test.failure), fatal);
  join(out.success, std::move(other.success));
  join(out.failure, std::move(other.failure));
  return out;
}

TernaryTick::Ends TernaryTick::tick_decorator(const Node& n, State s) {
  Ends e = tick(n.children[0], std::move(s), false);
  if (n.type == NodeType::inverter) return {std::move(e.failure), std::move(e.success)};
  join(e.success, std::move(e.failure));
  if (n.type == NodeType::force_success) return {std::move(e.success), std::nullopt};
  return {std::nullopt, std::move(e.success)};  // force_failure
}

TernaryTick::Ends TernaryTick::tick(NodeId id, State s, bool fatal) {
  if (root_may_fail_) return {};
  Ends e = tick_node(m_.nodes[id], std::move(s), fatal);
  if (fatal && e.failure) root_may_fail_ = true;
  return e;
}

TernaryTick::Ends TernaryTick::tick_node(const Node& n, State s, bool fatal) {
  switch (base_type(n.type)) {
    case NodeType::action: return tick_action(m_.actions[n.action], std::move(s));
    case NodeType::condition: return tick_condition(n.lit, std::move(s));
    case NodeType::sequence:
    case NodeType::fallback:
    case NodeType::repeat:
    case NodeType::retry: return tick_chain(n, std::move(s), fatal);
    case NodeType::parallel: return tick_parallel(n, std::move(s));
    case NodeType::parallel_all: return tick_parallel_all(n, std::move(s));
    case NodeType::inverter:
    case NodeType::force_success:
    case NodeType::force_failure: return tick_decorator(n, std::move(s));
    case NodeType::always_success: return {std::move(s), std::nullopt};
    case NodeType::always_failure: return {std::nullopt, std::move(s)};
    case NodeType::if_then_else: return tick_if_then_else(n, std::move(s), fatal);
    default: break;  // none of the others: base_type() and one_tick_form() leave none
  }
  return {};
}

// The states before child j by the successes among children 0..j-1 (so j - s failed); a
// count reaching a threshold ends the parallel.
TernaryTick::Ends TernaryTick::tick_parallel(const Node& n, State s) {
  const std::uint32_t need = success_threshold(n), fail = failure_threshold(n);
  std::vector<std::optional<State>> before(need), next(need);
  before[0] = std::move(s);
  Ends out;
  for (std::uint32_t j = 0; j < n.children.size(); ++j) {
    for (std::uint32_t k = 0; k < need; ++k) {
      if (!before[k]) continue;
      Ends e = tick(n.children[j], std::move(*before[k]), false);
      before[k].reset();
      join(k + 1 == need ? out.success : next[k + 1], std::move(e.success));
      join(j - k + 1 == fail ? out.failure : next[k], std::move(e.failure));
    }
    std::swap(before, next);
  }
  return out;
}

// The states by the failures so far, counted up to max_failures; every child is ticked.
TernaryTick::Ends TernaryTick::tick_parallel_all(const Node& n, State s) {
  const std::uint32_t most = max_failures(n);
  std::vector<std::optional<State>> before(most + 1), next(most + 1);
  before[0] = std::move(s);
  for (NodeId c : n.children) {
    for (std::uint32_t f = 0; f <= most; ++f) {
      if (!before[f]) continue;
      Ends e = tick(c, std::move(*before[f]), false);
      before[f].reset();
      join(next[f], std::move(e.success));
      join(next[std::min(f + 1, most)], std::move(e.failure));
    }
    std::swap(before, next);
  }
  Ends out;
  for (std::uint32_t f = 0; f < most; ++f) join(out.success, std::move(before[f]));
  out.failure = std::move(before[most]);
  return out;
}

}  // namespace cbt
