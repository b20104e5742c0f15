// The diagnostics of the robust and possible outcomes (docs/input-format.md, "Diagnostics"),
// each answered by solving the tree changed (solve(), robust R):
//  - recovery-never-helps: a fallback child after the first, or a recovery's second child,
//    whose removal (the fallback without it, the recovery replaced by its first child) leaves
//    robust R unchanged for every max_failures k from 0 to the one asked (to
//    kMostProfiledFailures, then the one asked itself; unbounded when none is asked): the
//    branch turns no failure into a success. A branch the node findings flagged (unreachable,
//    dead), or below one, is not asked about again.
//  - single-point-of-failure: a may_fail action that a node of the tree uses, and whose one failure, all
//    other actions succeeding as their preconditions say, breaks every state of nominal R
//    (robust R with that action alone may_fail and k = 1 is false while nominal R is not).
#pragma once

#include <vector>

#include "core/core.hpp"
#include "core/explain/diagnose.hpp"

namespace cbt {

// Appends the findings to `out`, whose node findings (unreachable_child, dead_node) it reads.
// Requires: validate(model, Semantics::execution) is empty. Returns the status of the first solve
// that did not answer (its message in `message`), else solved.
Status outcome_findings(const Model& model, const Options& options, Workspace& workspace, const Deadline& deadline,
                        std::vector<Finding>& out, std::string& message);

}  // namespace cbt
