// The execution semantics: one tick of the tree as BehaviorTree.CPP runs it, every action
// atomic (it finishes within the tick; there is no Running status), on one state threaded
// through the tick:
//  - action: Success and its post applied if every literal of its pre holds, else Failure and
//    the state unchanged; condition: Success iff its literal holds.
//  - sequence: the children in order, Failure at the first Failure (earlier effects stay),
//    else Success; fallback: in order, Success at the first Success, else Failure.
//  - parallel: the children in order, Success as soon as success_threshold of them succeeded
//    (the rest are not ticked), Failure as soon as failure_threshold failed or the success
//    threshold is out of reach. Defaults: all children; k - M + 1.
//  - inverter swaps Success and Failure; force_success / force_failure tick the child and
//    return Success / Failure; repeat ticks the child up to `count` times, Failure at the first
//    Failure; retry up to `count` times, Success at the first Success.
// R_exec is the set of initial states from which the tick returns Success and the goal holds
// in the final state. Both the circuit (core/encode/execution.cpp) and tick_from() below follow these
// rules; the tests hold them against a simulator of their own.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "core/model/deadline.hpp"
#include "core/model/model.hpp"
#include "core/model/options.hpp"

namespace cbt {

// The most leaves one tick of each node can tick (decorators multiply by their count),
// saturating at UINT32_MAX: the horizon of the execution semantics.
std::vector<std::uint32_t> tick_lengths(const Model& model);

// The root's length under `semantics`: node_lengths() for plans, tick_lengths() for execution,
// the larger of the two for compare.
std::uint32_t horizon_of(const Model& model, Semantics semantics);

// The tick from the full state `initial`. `read` is every literal of `initial` the run looked
// at before writing its condition, so every state that agrees with it takes the same run: a
// cube of R_exec when `success`. Requires: validate(model, Semantics::execution) is empty.
struct TickRun {
  bool success = false;  // the root succeeded and the goal holds at the end
  Cube read;             // sorted
};
TickRun tick_from(const Model& model, const std::vector<bool>& initial);

// One node's tick in a traced run, in the order the ticks began: what it returned and, for a
// leaf that failed, the literal that was false (an action's first precondition that fails).
struct TickStep {
  NodeId node = 0;
  bool success = false;
  std::optional<Lit> false_literal;
};

// A run of the tick that every state of `states` takes.
struct TracedRun {
  Cube states;                    // sorted
  bool success = false;           // the root succeeded and the goal holds at the end
  std::optional<Lit> false_goal;  // the root succeeded, but this goal literal is false at the end
  std::vector<TickStep> trace;
};

// The runs of the tick from the states of `cube`, one after the other until visit() returns
// false: each is the run of a sub-cube of `cube`, and the sub-cubes partition it (a condition
// a run reads that neither `cube` fixes nor the run wrote before splits it in two: true is
// this run's, false another's). Throws TimeoutError past the deadline. Requires:
// validate(model, Semantics::execution) is empty.
void for_each_run(const Model& model, const Cube& cube, const Deadline& deadline,
                  const std::function<bool(TracedRun&&)>& visit);

// The failure threshold a parallel node actually has: its own, lowered to where its success
// threshold is out of reach.
std::uint32_t failure_threshold(const Node& parallel);
std::uint32_t success_threshold(const Node& parallel);
// parallel_all: the failures at which it fails (1 by default).
inline std::uint32_t max_failures(const Node& parallel_all) {
  return parallel_all.failure_threshold ? parallel_all.failure_threshold : 1;
}

}  // namespace cbt
