// The robust and possible outcomes as models that the one-tick engines solve (the circuit, the
// summaries, qe), each engine treating a may_fail action as a choice (Model::choices):
//   possible  R = the states from which some combination of outcomes succeeds, what an engine
//             that keeps every combination (an existential over the choices) gives directly;
//   robust    R = the complement of F, the states from which some combination does not
//             succeed: F is the possible answer of the failing form, the root under
//             Inverter(Sequence(root, the goal's literals as conditions)) with no goal.
// A bound k on the failures is a unary counter of k conditions added to the model, all false
// at the start: a failure sets the first one that is false, and none is chosen once the last
// is set. k + 1 values, not a copy of the tree per k; at_no_failures() then keeps the states
// where the counter starts at 0. A bound of at least may_fail_ticks() changes nothing and is
// left out.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "core/model/model.hpp"

namespace cbt {

struct OutcomeForm {
  Model model;
  std::size_t conditions = 0;  // the given model's; model.conditions has the counter's after them
};

// Requires: one_tick_exact(one_tick) and no node that one_tick_form() rewrites (the form).
// `max_failures`: the counter's length, nullopt for none (unbounded).
OutcomeForm outcome_form(const Model& one_tick, std::optional<std::uint32_t> max_failures, bool failing);

// How many ticks of may_fail actions one tick of the root makes at most (every branch taken,
// repeat and retry `count` times), saturating at UINT64_MAX.
std::uint64_t may_fail_ticks(const Model& one_tick);

// The failures a combination may have under `max_failures` (nullopt: unbounded): `most`, at most
// may_fail_ticks() (0: the nominal answer), and the counter's length for outcome_form(): nullopt
// where no combination could exceed the bound.
struct FailureBound {
  std::uint32_t most = 0;
  std::optional<std::uint32_t> counter;
};
FailureBound failure_bound(const Model& one_tick, std::optional<std::uint32_t> max_failures);

// Cubes over form.model's conditions as cubes over the given model's, the counter at 0.
std::vector<Cube> at_no_failures(std::vector<Cube> cubes, const OutcomeForm& form);

}  // namespace cbt
