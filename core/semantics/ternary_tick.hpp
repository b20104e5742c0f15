// The tick of core/semantics/tick.hpp over partly known states: a condition is true, false or unknown,
// and a node answers with the state after its Success and the state after its Failure, each
// absent when no state of the start can end that way. Where a node may end either way, what
// follows it runs on the state of each branch, and where branches meet their states join:
// a condition stays known only where both agree. So the answer over-approximates every run
// from the start's states (abstract interpretation), and "no state fails" is certain while
// "some state may fail" is not.
//
// This is ternary simulation, as SAT-based model checkers use it to shrink cubes: a literal
// whose condition can be made unknown while the tick still surely succeeds is not needed, and
// telling that costs one pass over the tree instead of a solver check.
#pragma once

#include <optional>
#include <vector>

#include "core/model/model.hpp"
#include "core/summaries/bits.hpp"

namespace cbt {

class TernaryTick {
 public:
  // Requires: validate(model, Semantics::execution) is empty.
  explicit TernaryTick(const Model& model);

  // Whether the tick surely succeeds and surely ends in the goal from every state of `cube`:
  // true only when it does, false when it does not or the joins lost what would show it.
  bool surely_succeeds(const Cube& cube);

 private:
  using State = std::vector<Word>;  // a bit cube of the literals known to hold (core/summaries/bits.hpp)
  struct Ends {
    std::optional<State> success, failure;
  };

  // `fatal`: the node's Failure would be the root's, so a failure there ends the whole tick.
  Ends tick(NodeId id, State s, bool fatal);
  Ends tick_node(const Node& n, State s, bool fatal);
  Ends tick_action(const Action& a, State s);
  Ends tick_condition(Lit l, State s);
  Ends tick_chain(const Node& n, State s, bool fatal);  // sequence, fallback, repeat, retry
  Ends tick_if_then_else(const Node& n, State s, bool fatal);
  Ends tick_decorator(const Node& n, State s);  // inverter, force_success, force_failure
  Ends tick_parallel(const Node& n, State s);
  Ends tick_parallel_all(const Node& n, State s);
  // 1 when l is known to hold, 0 when known not to, -1 when unknown.
  int value(const State& s, Lit l) const;
  void assume(State& s, Lit l) const;  // l holds from now on (a write, or a branch that tests l)
  static void join(std::optional<State>& into, std::optional<State> from);

  const Model& m_;
  std::size_t w_;
  bool root_may_fail_ = false;  // a fatal node may fail: the answer is known, the rest of the tick is skipped
};

}  // namespace cbt
