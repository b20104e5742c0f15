// Domain assumptions (Model::assume, docs/input-format.md "Domain assumptions"): the states a CNF rules
// out are don't-cares. The minimizer may cover them or not (core/minimize/minimize.hpp); the check of a
// state, the witnesses and the examples of a comparison keep to allowed states. Ruled-out
// states are the disjunction of the clauses' negations, so every question about them is the
// minimizer's own tautology check.
#pragma once

#include <optional>
#include <vector>

#include "core/model/deadline.hpp"
#include "core/model/model.hpp"

namespace cbt {

// The message of a Status::unsatisfiable_assumption.
inline constexpr const char* kUnsatisfiableAssumption = "no state satisfies every clause of \"assume\"";

// The states the assumption rules out, as cubes: the negation of each clause.
std::vector<Cube> ruled_out(const Model& model);

// A state of `within` that no cube of `a` or of `b` holds, by condition (0..conditions-1;
// the conditions that need no value are false), or nullopt when they cover `within`. Throws
// TimeoutError past the deadline.
std::optional<std::vector<bool>> uncovered_state(std::size_t conditions, const std::vector<Cube>& a,
                                                 const std::vector<Cube>& b, const Cube& within,
                                                 const Deadline& deadline);

// Whether every state of the cubes `a` that the ruled-out cubes `ruled` allow lies in the cubes
// `b`, over the conditions 0..conditions-1. Throws TimeoutError past the deadline.
bool inside_allowed(const std::vector<Cube>& a, const std::vector<Cube>& b, const std::vector<Cube>& ruled,
                    std::size_t conditions, const Deadline& deadline);

// Whether some state of `within` is not ruled out (`ruled` as ruled_out() gives it); with
// `within` empty, whether the assumption is satisfiable.
bool allowed_within(const std::vector<Cube>& ruled, const Cube& within, const Deadline& deadline);

}  // namespace cbt
