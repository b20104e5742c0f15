// Why a run fails, node by node (docs/input-format.md, "Why it fails"): from the root's last
// tick down to the deepest blockers, each failing node with what made it fail — a sequence's
// child that failed, a fallback's every child, a leaf's false literal — read off the run's
// trace. The trace is in the order the ticks began, so a node's tick is followed by those of
// its descendants within it: a tick's span ends at the first later step of a node no deeper.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "core/model/model.hpp"
#include "core/semantics/tick.hpp"

namespace cbt {

struct FailureReason {
  enum class Why : std::uint8_t {
    false_literal,    // a leaf: its literal (a condition's, an action's first failing pre) is false
    by_outcome,       // a may_fail action failed by its outcome
    always_fails,     // always_failure, force_failure
    child_succeeded,  // inverter
    child_failed,     // sequences, decorators, recovery: child `child` (from 0) failed
    every_child,      // fallbacks, round_robin: every child failed
    past_last,        // round_robin without wrap_around: its last child returned; `count` of its children failed
    children_failed,  // parallels: `count` children failed
    no_else,          // if_then_else / while_do_else: the condition failed and there is no else
    false_goal,       // the root succeeded, but the goal literal `lit` is false at the end
    never_returns,    // the root returns RUNNING forever
  };
  std::uint32_t depth = 0;  // 0: the root; a reason's causes are the deeper ones after it
  std::size_t step = 0;     // the failing node's tick, an index into the run's trace
  Why why = Why::child_failed;
  std::optional<Lit> lit;
  std::uint32_t child = 0;
  std::uint32_t count = 0;
};

// Requires: `run` is a traced run of `model` that does not succeed (TracedRun::success false)
// with its trace. The reasons in pre-order: each failing node, then the reasons of the
// children that made it fail.
std::vector<FailureReason> failure_reasons(const Model& model, const TracedRun& run);

}  // namespace cbt
