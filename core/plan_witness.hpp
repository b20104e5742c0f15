// Why, under the plans semantics (README.md, "Witnesses"): the plans that serve each cube of R.
// A plan is one child chosen at each fallback it reaches, all children of a sequence or a
// parallel; its steps are the paper's time steps 0..N-1 (core/schedule.hpp), each with the
// leaves that execute there, or none (a NoOp of a fallback's padding).
#pragma once

#include <cstdint>
#include <vector>

#include "core/core.hpp"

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
// check(model) is empty. Throws TimeoutError past the deadline; one Z3 context of `workspace`.
PlanWitnesses plan_witnesses(const Model& model, const std::vector<Cube>& dnf, std::uint64_t max_plans,
                             const Deadline& deadline, Workspace& workspace);

}  // namespace cbt
