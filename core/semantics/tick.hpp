// The execution semantics: the tree as an application runs it with BehaviorTree.CPP's
// tickWhileRunning(), every leaf synchronous (it finishes within its tick), on one state
// threaded through the run. Each node is what its source in BehaviorTree.CPP 4.10 does
// (tests/conformance/ ticks the runtime itself and compares, state by state):
//  - action: Success and its post applied if every literal of its pre holds, else Failure and
//    the state unchanged; condition: Success iff its literal holds; always_success and
//    always_failure return that.
//  - sequence / fallback: the children in order from where a RUNNING child left it, Failure
//    (Success) at the first Failure (Success), else Success (Failure); earlier effects stay.
//  - sequence_with_memory: a sequence that, after a child's Failure, resumes at that child the
//    next time it is ticked; reactive_sequence / reactive_fallback: from the first child at
//    every tick, halting the others when one returns RUNNING.
//  - parallel: the children not yet finished, in order, Success as soon as success_threshold
//    of them succeeded, Failure as soon as failure_threshold failed or the success threshold
//    is out of reach (defaults: all children; k - M + 1), RUNNING when neither; parallel_all:
//    every child to its end, Success iff fewer than max_failures failed.
//  - if_then_else: the first child; its Success picks the second, its Failure the third
//    (Failure without one); while_do_else: the same, but the first child is ticked again at
//    every tick and a change of branch halts the other one.
//  - inverter swaps Success and Failure; force_success / force_failure tick the child and
//    return Success / Failure; repeat ticks the child up to `count` times, Failure at the first
//    Failure; retry up to `count` times, Success at the first Success.
//  - Nav2's nodes, as their sources in Nav2 for BehaviorTree.CPP 4: recovery ticks its first
//    child, on its Failure (while fewer than `count` retries were made) the second, and on that
//    one's Success the first again, resetting only the status of a child between turns, so a
//    child with memory resumes; pipeline_sequence ticks every child from the first at each tick,
//    going past a RUNNING one before the furthest child that returned RUNNING; round_robin goes
//    on from the child after the one that returned last, Success at the first Success (keeping
//    its place), Failure once every child failed or, without wrap_around, once its last child
//    returned, whatever that returned.
// Under btcpp_version 4, repeat, retry and sequence_with_memory return RUNNING after each
// iteration (child) but the last that started from IDLE (every node of a tree gets the wake-up
// signal in Tree::initialize()), and the root is ticked again while it returns RUNNING; a
// halted node keeps what BehaviorTree.CPP keeps (sequence_with_memory its index). Under 3 they
// loop within the tick. A run whose root returns RUNNING forever (its node memory and state
// come back) never returns: it does not succeed.
// R_exec is the set of initial states from which the run returns Success and the goal holds
// in the final state. tick_from() and for_each_run() below run exactly that; the circuit
// (core/encode/execution.cpp), the summaries and the ternary tick follow the rules of one tick
// without RUNNING (base_type()), which are the same wherever one_tick_exact() holds.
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

// Whether every run of the model is the run of one tick without RUNNING under base_type()'s
// rules: nothing that can return RUNNING (a repeat or retry of count 2 or more, a
// sequence_with_memory of two children or more, under btcpp_version 4) has a parallel,
// parallel_all, reactive node, while_do_else or pipeline_sequence above it, and no
// sequence_with_memory or round_robin of two children or more can be ticked again after it
// finished (a repeat or retry of count 2 or more, or a recovery with a retry, above it).
// Sufficient, not necessary: where it fails, only tick_from() and for_each_run() answer.
bool one_tick_exact(const Model& model);

// The model with each recovery and round_robin written as the nodes one tick of it ticks in
// turn, which the circuit, the summaries and the ternary tick know: recovery(A, R) with n
// retries as Fallback(A, Sequence(R, ... Fallback(A, Sequence(R, A)))), A n + 1 times;
// round_robin as Fallback, its last child under ForceFailure without wrap_around. Where
// one_tick_exact() holds, nothing ticks either of them twice with memory left, so the run of
// every state is the same; has_one_tick_form() says whether the model has either. nullopt when
// the form would have more than kMostOneTickNodes nodes (core/tuning.hpp).
bool has_one_tick_form(const Model& model);
std::optional<Model> one_tick_form(const Model& model);

// A node's status as BehaviorTree.CPP keeps it.
enum class TickStatus : std::uint8_t { idle, running, success, failure };

// How the root's run ended: Success, Failure, or RUNNING forever (its configuration repeats).
enum class Ending : std::uint8_t { success, failure, never };

// The run from the full state `initial`. `read` is every literal of `initial` the run looked
// at before writing its condition, so every state that agrees with it takes the same run: a
// cube of R_exec when `success`. Requires: validate(model, Semantics::execution) is empty.
struct TickRun {
  bool success = false;  // the root succeeded and the goal holds at the end
  Ending ending = Ending::failure;
  Cube read;                      // sorted
  std::vector<bool> final_state;  // when the run returned
  std::uint32_t root_ticks = 0;   // how many times the root was ticked
};
TickRun tick_from(const Model& model, const std::vector<bool>& initial);

// One node's tick in a traced run, in the order the ticks began: what it returned, in which
// tick of the root (from 0), in which retry of its nearest recovery ancestor (0: its first
// attempt, or no recovery above; k: after the k-th failure of that recovery's first child, its
// second child and then the first again), and, for a leaf that failed, the literal that was
// false (an action's first precondition that fails), or that a may_fail action whose pre held
// failed by its outcome (chosen_failure).
struct TickStep {
  NodeId node = 0;
  TickStatus status = TickStatus::failure;
  std::uint32_t root_tick = 0;
  std::uint32_t retry = 0;
  std::optional<Lit> false_literal;
  bool chosen_failure = false;
  bool success() const { return status == TickStatus::success; }
};

// A run that every state of `states` takes.
struct TracedRun {
  Cube states;                    // sorted
  bool success = false;           // the root succeeded and the goal holds at the end
  bool never_returns = false;     // the root returns RUNNING forever
  std::optional<Lit> false_goal;  // the root succeeded, but this goal literal is false at the end
  std::uint32_t failures = 0;     // ticks of may_fail actions that failed by their outcome
  std::vector<TickStep> trace;
};

// What for_each_run() chooses besides the conditions: with `on`, the outcome of each tick of a
// may_fail action whose pre holds (Success first, then Failure as another run), until
// `most_failures` have failed; the later ones succeed.
struct OutcomeChoice {
  bool on = false;
  std::uint32_t most_failures = ~std::uint32_t(0);
};

// The outcomes `options` asks for as for_each_run() chooses them (on whatever the mode: callers
// ask for them only under robust or possible).
inline OutcomeChoice outcome_choice(const Options& options) {
  return {true, options.max_failures.value_or(~std::uint32_t(0))};
}

// The runs of the tick from the states of `cube`, one after the other until visit() returns
// false: each is the run of a sub-cube of `cube`, and the sub-cubes partition it (a condition
// a run reads that neither `cube` fixes nor the run wrote before splits it in two: true is
// this run's, false another's). Throws TimeoutError past the deadline, also within a run. Requires:
// validate(model, Semantics::execution) is empty. Without `traced`, the runs' traces stay empty.
// With outcomes.on, each run is also that of one combination of outcomes (its trace marks the
// chosen failures), and the runs of one state are those of all combinations.
void for_each_run(const Model& model, const Cube& cube, const Deadline& deadline,
                  const std::function<bool(TracedRun&&)>& visit, bool traced = true, OutcomeChoice outcomes = {});

// The failure threshold a parallel node actually has: its own, lowered to where its success
// threshold is out of reach.
std::uint32_t failure_threshold(const Node& parallel);
std::uint32_t success_threshold(const Node& parallel);
// parallel_all: the failures at which it fails (1 by default).
inline std::uint32_t max_failures(const Node& parallel_all) {
  return parallel_all.failure_threshold ? parallel_all.failure_threshold : 1;
}

}  // namespace cbt
