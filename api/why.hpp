// Why a check fails, in words that name nodes (docs/input-format.md, "Why it fails"): `fallback
// "enter the room" at step 2: every child failed`, then each child's reason, down to `action
// Unlock at step 3: needs HasKey`. Steps count from 1 (the run's trace, or the plan's time
// steps); XML input adds the node's line.
#pragma once

#include <string>

#include "api/request.hpp"
#include "core/explain/failure_reasons.hpp"
#include "core/explain/plan_witness.hpp"

namespace cbt::api {

// A node as the reasons name it: its type, its action or condition, its name in quotes, and
// its XML line: `condition ObjectNear "Is it near?" (line 7)`.
std::string node_words(NodeId id, const Request& req);

// One reason of failure_reasons() for `run`, as a sentence.
std::string reason_text(const FailureReason& reason, const TracedRun& run, const Request& req);

// How one top-level alternative's plans fail (PlanCheck::alternatives), as a sentence.
std::string plan_failure_text(const PlanFailure& failure, const Request& req);

}  // namespace cbt::api
