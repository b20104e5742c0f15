// "semantics": "compare": R under the plans and under the execution semantics, and where they
// differ: the states from which the paper's R promises success and the tick fails (only_plans),
// and those from which the tick succeeds although no plan does (only_execution, e.g. when a failed
// branch's effects enable a later sibling).
#pragma once

#include <optional>
#include <vector>

#include "core/core.hpp"

namespace cbt {

struct Difference {
  std::vector<Cube> dnf;  // prime, irredundant (up to the model's assumption); {} when the difference is empty
  Formula formula;        // equivalent to dnf
  // An allowed state of dnf's first cube, by condition (those it need not fix false); none
  // when the difference is empty.
  std::optional<std::vector<bool>> example;
};

struct Comparison {
  Status status = Status::solved;  // of the first solve that did not end solved, else solved
  std::string message;
  Result plans, execution;  // each as solve() gives it under that semantics
  Difference only_plans, only_execution;
  double time_ms = 0;
};

// Both solves share options.timeout_ms (the second gets what the first left). Requires:
// validate(model, Semantics::compare) is empty.
Comparison compare(const Model& model, const Options& options, Workspace& workspace);

// Cubes whose disjunction is (a | ...) & !(b | ...): the sharp product (the pieces cut from one
// cube of a are pairwise disjoint; pieces of overlapping cubes of a may overlap).
// Throws TooLargeError past max_cubes cubes, TimeoutError past the deadline.
std::vector<Cube> difference(const std::vector<Cube>& a, const std::vector<Cube>& b, const Deadline& deadline,
                             std::uint64_t max_cubes);

}  // namespace cbt
