// Liveness: the variables some node may read after a node ends. A pair's effects keep only live
// variables (core/summaries/plans_summary.hpp), so effects nobody looks at do not split pairs.
#pragma once

#include <vector>

#include "core/model/model.hpp"
#include "core/model/options.hpp"
#include "core/summaries/plans_summary.hpp"

namespace cbt {

// live[id * W .. id * W + W): the variables some node may read after node id ends, before
// anything that always runs in between has overwritten them. Under the plans semantics only the
// later siblings in a sequence run after a node; under the execution semantics every later
// sibling may be ticked, and the child of a repeat or retry again.
std::vector<Word> live_out(const Model& m, const SummaryVariables& vars, Semantics semantics = Semantics::plans);

}  // namespace cbt
