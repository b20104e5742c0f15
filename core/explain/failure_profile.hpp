// How many failures a tree survives (options.failure_profile): the size of robust R for
// max_failures k = 0, 1, 2, ... (docs/input-format.md, "Outcomes: actions that fail"). Robust R
// only shrinks as k grows and ends at the unbounded answer; the profile stops at the first k
// whose R is the unbounded one (from then on every k gives it), or after k = kMostProfiledFailures.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/core.hpp"

namespace cbt {

inline constexpr std::uint32_t kMostProfiledFailures = 8;

struct ProfileStep {
  std::uint32_t max_failures = 0;
  double states = 0;    // the allowed states in robust R (exact below 2^53; infinite past 2^1023)
  double fraction = 0;  // of the allowed states (0 when none is)
};

struct FailureProfile {
  Status status = Status::solved;  // as solve() gives it
  std::string message;
  std::vector<ProfileStep> steps;  // k = 0, 1, ... in order
  ProfileStep unbounded;           // its max_failures unused
  bool settled = false;            // the last step's R is the unbounded one
};

// Robust R under options (its outcomes and max_failures ignored) for each k, within
// options.timeout_ms in all. Requires: validate(model, Semantics::execution) is empty and
// options.semantics is execution.
FailureProfile failure_profile(const Model& model, const Options& options, Workspace& workspace);

// The share of the 2^conditions states that the cubes' disjunction holds, by splitting on the
// condition most cubes mention (exponential at worst; throws TimeoutError past the deadline).
double share_of_states(const std::vector<Cube>& cubes, std::size_t conditions, const Deadline& deadline);

}  // namespace cbt
