// The CBT model as core sees it: dense ids, no JSON, no HTTP.
//
// Invariants (established by api/ when it builds a Model, relied on everywhere in core/):
//  - nodes are numbered in pre-order: every child id is greater than its parent's id, and the
//    root is node 0. Passes that need children first walk the ids downwards, passes that need
//    parents first walk them upwards; neither recurses, so tree depth never costs stack.
//  - every ActionId and CondId is in range.
// What validate() verifies (the paper's assumptions 3-5 and the structural rules: non-empty
// children, parallel children are leaves) is assumed only by code that runs after it.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace cbt {

using CondId = std::uint32_t;
using ActionId = std::uint32_t;
using NodeId = std::uint32_t;

// A literal over a state condition: the condition holds (positive) or does not.
struct Lit {
  CondId cond = 0;
  bool positive = true;
  Lit negated() const { return {cond, !positive}; }
  friend bool operator==(const Lit&, const Lit&) = default;
  friend auto operator<=>(const Lit&, const Lit&) = default;
};

using Cube = std::vector<Lit>;    // a conjunction of literals, sorted by condition, at most one per condition
using Clause = std::vector<Lit>;  // a disjunction of literals, sorted by condition, one per condition, not empty

// An action with its preconditions and postconditions (section 2 of the paper). Under the
// execution semantics with outcomes other than nominal (Options::outcomes), a `may_fail`
// action whose pre holds has two outcomes: Success with post applied, or Failure with
// post_fail applied (an error code); whose pre does not hold, Failure with the state unchanged.
struct Action {
  std::string name;
  std::vector<Lit> pre;
  std::vector<Lit> post;
  bool may_fail = false;
  std::vector<Lit> post_fail = {};
};

// The BehaviorTree.CPP vocabulary. Lengths are the plans semantics' (section 3.3 of the paper);
// the execution semantics ticks the same nodes (core/semantics/tick.hpp).
//  action     length 1; executes its action.
//  condition  length 1; a dummy action with Pre = {lit}, Post = {} (section 2).
//  sequence   length = sum of its children; child k starts where child k-1 ends.
//  fallback   length = max of its children; each child is padded in front with NoOps.
//  parallel   length 1; all its children (actions or conditions) execute at the same step.
//             Under the execution semantics its children are ticked in order until
//             success_threshold of them succeeded or failure_threshold failed.
//  inverter, force_success, force_failure, repeat, retry: decorators of exactly one child,
//             execution semantics only; repeat and retry tick their child up to `count` times.
//  always_success, always_failure: leaves that change nothing and return that status
//             (BehaviorTree.CPP's AlwaysSuccess, AlwaysFailure), execution semantics only.
//  if_then_else: two or three children: the first is ticked; if it succeeds, the second's
//             result, else the third's (Failure without one); execution semantics only.
//  parallel_all: every child ticked in order whatever the others returned; Success iff fewer
//             than `max_failures` (failure_threshold, 0 meaning 1) failed (BehaviorTree.CPP's
//             ParallelAll); execution semantics only.
//  reactive_sequence, reactive_fallback, sequence_with_memory: BehaviorTree.CPP's nodes of
//             those names; the plans semantics reads them as sequence, fallback, sequence.
//  while_do_else: BehaviorTree.CPP's WhileDoElse, two or three children; execution only.
//  recovery, pipeline_sequence, round_robin: Nav2's RecoveryNode (two children, `count` its
//             number_of_retries), PipelineSequence and RoundRobin (`wrap_around`); the plans
//             semantics reads pipeline_sequence as sequence and has no recovery or round_robin.
// Within one tick, when nothing returns RUNNING, the reactive nodes, sequence_with_memory,
// while_do_else and pipeline_sequence tick as base_type() says; they differ in what they do
// across the root's re-ticks (core/semantics/tick.hpp).
enum class NodeType {
  action,
  condition,
  sequence,
  fallback,
  parallel,
  inverter,
  force_success,
  force_failure,
  repeat,
  retry,
  always_success,
  always_failure,
  if_then_else,
  parallel_all,
  reactive_sequence,
  reactive_fallback,
  sequence_with_memory,
  while_do_else,
  recovery,
  pipeline_sequence,
  round_robin
};

inline bool is_decorator(NodeType t) { return t >= NodeType::inverter && t <= NodeType::retry; }

// The type whose rules `t` follows within one tick in which no node returns RUNNING.
inline NodeType base_type(NodeType t) {
  switch (t) {
    case NodeType::reactive_sequence:
    case NodeType::sequence_with_memory:
    case NodeType::pipeline_sequence: return NodeType::sequence;
    case NodeType::reactive_fallback: return NodeType::fallback;
    case NodeType::while_do_else: return NodeType::if_then_else;
    default: return t;
  }
}

// The types the plans semantics of the paper does not have.
inline bool execution_only(NodeType t) { return base_type(t) >= NodeType::inverter; }

// The node types' names in documents, by NodeType.
inline constexpr std::string_view kNodeTypeNames[] = {"action",
                                                      "condition",
                                                      "sequence",
                                                      "fallback",
                                                      "parallel",
                                                      "inverter",
                                                      "force_success",
                                                      "force_failure",
                                                      "repeat",
                                                      "retry",
                                                      "always_success",
                                                      "always_failure",
                                                      "if_then_else",
                                                      "parallel_all",
                                                      "reactive_sequence",
                                                      "reactive_fallback",
                                                      "sequence_with_memory",
                                                      "while_do_else",
                                                      "recovery",
                                                      "pipeline_sequence",
                                                      "round_robin"};
inline std::string_view to_string(NodeType t) { return kNodeTypeNames[static_cast<int>(t)]; }

struct Node {
  NodeType type = NodeType::action;
  ActionId action = 0;           // for NodeType::action
  Lit lit;                       // for NodeType::condition
  std::vector<NodeId> children;  // for sequence, fallback, parallel; a decorator's one child
  std::uint32_t count = 1;       // for repeat and retry: most ticks of the child; recovery: retries
  bool wrap_around = false;      // for round_robin
  // For parallel; 0 means the default: success when all children succeeded, failure as soon as
  // the success threshold is out of reach. parallel_all's max_failures is failure_threshold.
  std::uint32_t success_threshold = 0;
  std::uint32_t failure_threshold = 0;
};

struct Model {
  std::vector<std::string> conditions;  // name of every CondId
  std::vector<Action> actions;          // every defined action, used by the tree or not
  std::vector<Node> nodes;              // nodes[0] is the root
  std::vector<Lit> goal;                // must hold in the final state; empty: no goal
  // The states the domain allows: those satisfying every clause (core/model/assumption.hpp). The
  // others are don't-cares of the answer; empty: every state is allowed.
  std::vector<Clause> assume;
  // The BehaviorTree.CPP major version whose runtime ticks the tree under the execution
  // semantics: 4 (Repeat, RetryUntilSuccessful and SequenceWithMemory return RUNNING between
  // iterations and the root is ticked again) or 3 (they loop within one tick).
  std::uint8_t btcpp_version = 4;
  // Set by outcome_form() alone (core/semantics/outcome_form.hpp), never by a reader: with
  // `choices`, the circuit, the summaries and the qe engine let each tick of a may_fail action
  // whose pre holds fail, with post_fail applied, while the last condition of `failure_counter`
  // is false (always, when it is empty), and that failure sets the first of them that is false.
  // Without it those engines tick every action as under the nominal outcomes.
  bool choices = false;
  std::vector<CondId> failure_counter = {};
};

}  // namespace cbt
