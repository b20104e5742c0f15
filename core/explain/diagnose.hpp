// Tree diagnostics (docs/input-format.md, "Diagnostics"; options.diagnose, cbtreq lint): what no run of
// the tick (execution semantics), or no plan (plans semantics), can use or tell apart. Each
// finding names a node (or an action, a condition, the goal), a stable code and a one-line
// reason.
//  - unused-action: defined, and no node uses it. unused-condition: declared, and neither the
//    tree (its condition nodes, the actions it uses), the goal nor the assumption mentions it.
//  - unreachable-child (execution): ticked from no allowed initial state although its parent
//    is (an earlier fallback child always succeeds there, an earlier sequence child always
//    fails, a parallel is always decided before it).
//  - dead-node: ticked, but by no run that succeeds (and reaches the goal); under plans, part
//    of no plan that runs from an allowed state (and reaches the goal).
//  - always-fails, always-succeeds (execution): a condition, or an action with a
//    precondition, whose result is the same from every allowed state that ticks it.
//  - goal-unreachable: R is false: the tree fails from every allowed state (no plan runs), or
//    no successful run (no plan) ends with this goal literal, or with all of them at once.
//  - round-robin-last-succeeds (execution): a round_robin without wrap_around whose last child
//    succeeds from some allowed state: Nav2's RoundRobin then returns Failure
//    (round_robin_node.cpp), which reads as a success of the recovery it runs.
//  - never-returns (execution): from some allowed states the root returns RUNNING forever
//    (BehaviorTree.CPP's tickWhileRunning() would not return): those states are not in R.
// Under the robust and possible outcomes (options.outcomes), "a run" above is a run under some
// combination of outcomes with at most options.max_failures failures, and two findings more
// (core/explain/outcome_findings.hpp): recovery-never-helps, single-point-of-failure.
// Only the topmost node of an unreachable or dead subtree is named (its descendants are so
// too), and a node is asked about only when none of its ancestors is flagged. Each question is
// one satisfiability check with the assumption, over the tick's circuit
// (core/encode/execution.hpp) or the compact plans encoding (core/encode/encoding.hpp); for a
// tree whose runs are not one tick (one_tick_exact() false), which the circuit does not
// follow, or with a node that the circuit knows only by its one-tick form (has_one_tick_form():
// a recovery, a round_robin, whose nodes the form copies), the answers come from every run from
// an allowed state instead (for_each_run()).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/core.hpp"

namespace cbt {

struct Finding {
  enum class Code {
    unused_action,
    unused_condition,
    unreachable_child,
    dead_node,
    always_fails,
    always_succeeds,
    goal_unreachable,
    never_returns,
    round_robin_last_succeeds,
    recovery_never_helps,
    single_point_of_failure
  };
  Code code;
  std::optional<NodeId> node;  // the node it is about, for the codes about nodes
  std::uint32_t item = 0;      // unused_action, single_point_of_failure: the ActionId; unused_condition: the CondId
  std::string reason;          // one line, with the model's names
};

// "unused-action", "dead-node", ...: the codes as documents and the linter write them.
std::string_view to_string(Finding::Code code);

struct Diagnosis {
  Status status = Status::solved;  // as solve() gives it: timeout, too_large, unsatisfiable_assumption
  std::string message;
  // unused actions, then conditions, then nodes in preorder, then the goal; under outcomes then
  // recovery-never-helps in preorder, then single-point-of-failure by action
  std::vector<Finding> findings;
  double time_ms = 0;
};

// Under options.semantics (execution, else plans). Requires:
// validate(model, options.semantics) is empty. options.timeout_ms bounds it; one Z3 context of
// `workspace`.
Diagnosis diagnose(const Model& model, const Options& options, Workspace& workspace);

}  // namespace cbt
