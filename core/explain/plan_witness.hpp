// Why, under the plans semantics (docs/input-format.md, "Witnesses"): the plans that serve each cube of R.
// A plan is one child chosen at each fallback it reaches, all children of a sequence or a
// parallel; its steps are the paper's time steps 0..N-1 (core/semantics/schedule.hpp), each with the
// leaves that execute there, or none (a NoOp of a fallback's padding).
#pragma once

#include <cstdint>
#include <vector>

#include "core/core.hpp"
#include "core/explain/nearest_fixes.hpp"

namespace cbt {

struct PlanWitness {
  Cube states;                             // every allowed state of it runs the plan to success (and the goal)
  std::vector<std::vector<NodeId>> steps;  // by time step, the leaves executed there; empty: a NoOp
};

// For cube i of R, plans[i] lists plans whose `states` (each the cube and the plan's weakest
// precondition) together cover the cube's allowed states. Cubes are taken in order while their
// plans fit within max_plans altogether; the rest get none and are counted in cubes_left_out.
struct PlanWitnesses {
  std::vector<std::vector<PlanWitness>> plans;
  std::size_t cubes_left_out = 0;
};

// Requires: `dnf` is R's DNF under the plans semantics (Requirements::dnf) of `model`;
// validate(model) is empty. Throws TimeoutError past the deadline; one Z3 context of `workspace`.
PlanWitnesses plan_witnesses(const Model& model, const std::vector<Cube>& dnf, std::uint64_t max_plans,
                             const Deadline& deadline, Workspace& workspace);

// How the plans of one top-level alternative (a child of a fallback root, or the root) fail
// from a state outside R: the leaf whose precondition (a condition's literal) is false at the
// latest step any of its plans reaches, or, when some complete, the goal literal false at the
// end of the first.
struct PlanFailure {
  NodeId alternative = 0;
  bool explained = true;  // false where the search gave up (the plans branch too much)
  std::optional<NodeId> leaf;
  std::optional<Lit> false_literal;
  std::uint32_t step = 0;  // the leaf's
  std::optional<Lit> false_goal;
};

// The check of a partial state under the plans semantics (docs/input-format.md, "Checking a state").
struct PlanCheck {
  bool ruled_out = false;          // the assumption rules out every completion of the state (nothing else is set)
  bool holds = false;              // every allowed completion is in R
  std::vector<PlanWitness> plans;  // holds: plans that cover the state's allowed completions, at most max_plans
  bool more_plans = false;         // ... and more would be needed
  // !holds: an allowed completion outside R (the conditions it need not fix false), and for
  // each top-level alternative, in order, how its plans fail there.
  std::vector<bool> counterexample;
  std::vector<PlanFailure> alternatives;
  // !holds: the nearest fixes (core/explain/nearest_fixes.hpp), at most max_plans, and for each
  // a plan from its state.
  Fixes fixes;
  std::vector<PlanWitness> fix_plans;
};

// Requires: as plan_witnesses(); `state` a cube.
PlanCheck check_state_plans(const Model& model, const Cube& state, const std::vector<Cube>& dnf,
                            std::uint64_t max_plans, const Deadline& deadline, Workspace& workspace);

}  // namespace cbt
