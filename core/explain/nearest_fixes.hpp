// The nearest fixes of a state outside R (docs/input-format.md, "Nearest fixes"): the fewest
// changes to a partial state q (a literal of q flipped, or a condition q leaves free fixed)
// after which every allowed completion is in R and some completion is allowed. The changed
// state q' is an implicant of R | DC, so every fix contains a prime implicant of R | DC — any
// of them, not only the cubes of R's irredundant DNF. The search is a hitting set: q' must
// conflict with every cube of F = !(R | DC), and the cubes of F are found as the search needs
// them (a counterexample widened to a prime of F), so F is never complemented whole.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "core/model/deadline.hpp"
#include "core/model/model.hpp"
#include "core/tuning.hpp"

namespace cbt {

struct Fix {
  Cube changes;  // the literals set, sorted by condition: each flips a literal of q or fixes a free one
  Cube state;    // q with the changes
};

struct Fixes {
  std::vector<Fix> fixes;  // every fix of `size` changes, ordered by their changes, at most max_fixes
  std::uint32_t size = 0;  // the fewest changes of any fix (0 with no fix: R has no allowed state)
  bool more = false;       // there are fixes of that size past max_fixes
  // The search stopped at its budget (kMostFixNodes, core/tuning.hpp): no fix has fewer than `size`
  // changes, and those listed have `size`, but others of that size may be missing, or, with
  // none listed, the fewest is more than `size`.
  bool stopped = false;
};

// What the search asks of R: for a cube q', a cube of F = !(R | DC) that meets it, or nullopt
// when q' lies inside R | DC. Any such cube will do; larger ones prune more.
using FailingCube = std::function<std::optional<Cube>(const Cube&)>;

// Requires: `dont_care` is the states the assumption rules out (ruled_out()), over
// `conditions` conditions; `state` a cube with an allowed state outside R. Throws TimeoutError
// past the deadline, and what `failing` throws. `most_nodes` is the search's budget (tests
// lower it). When R has no allowed state the search tries every change set, or stops.
Fixes nearest_fixes(std::size_t conditions, const Cube& state, const FailingCube& failing,
                    const std::vector<Cube>& dont_care, std::uint64_t max_fixes, const Deadline& deadline,
                    std::uint64_t most_nodes = kMostFixNodes);

// The same with R's DNF `dnf` to ask (a state outside it widened to a prime cube of F), and
// no fix at once when R has no allowed state.
Fixes nearest_fixes(std::size_t conditions, const Cube& state, const std::vector<Cube>& dnf,
                    const std::vector<Cube>& dont_care, std::uint64_t max_fixes, const Deadline& deadline,
                    std::uint64_t most_nodes = kMostFixNodes);

}  // namespace cbt
