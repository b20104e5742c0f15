// Why, under the execution semantics (docs/input-format.md, "Checking a state", "Witnesses"): whether every
// state that agrees with a partial state is in R, the runs that serve it, or one state that
// fails and the run that fails there; and the runs that serve each cube of R. The runs are
// ticks (core/semantics/tick.hpp).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/explain/nearest_fixes.hpp"
#include "core/model/deadline.hpp"
#include "core/model/model.hpp"
#include "core/model/options.hpp"
#include "core/model/requirements.hpp"
#include "core/semantics/tick.hpp"

namespace cbt {

struct StateCheck {
  bool ruled_out = false;  // the assumption rules out every completion of the state (nothing else is set)
  bool holds = false;      // every allowed completion of the state is in R
  // holds: the runs from the state, their sub-cubes a partition of it (less those the
  // assumption rules out entirely), at most max_runs of them; more_runs when there are others.
  std::vector<TracedRun> runs;
  bool more_runs = false;
  // !holds: an allowed completion of the state outside R (the conditions it leaves free and
  // the counterexample does not need set false) and its run, which fails.
  std::vector<bool> counterexample;
  std::optional<TracedRun> failing_run;
  // !holds: the nearest fixes (core/explain/nearest_fixes.hpp), at most max_runs, and for each
  // the first run from its state (under robust outcomes, with no failure; under possible, one
  // that succeeds); fixes_missing says why there are none when R was not found (the runs alone
  // decided the check, and R did not come within the budget).
  Fixes fixes;
  std::vector<TracedRun> fix_runs;
  std::string fixes_missing;
};

// Requires: `dnf` is R's DNF under the execution semantics (Requirements::dnf) and the
// outcomes of `options` (nominal when not given); `state` a cube; validate(model,
// Semantics::execution) is empty. Throws TimeoutError past the deadline. Under robust outcomes
// the failing run is one under a combination of outcomes that breaks the counterexample, and
// the runs of a state that holds are those without a failure; under possible, the runs of a
// state that holds succeed under some combination each, their states together covering the
// state's allowed completions (not a partition), and the failing run is the nominal one (every
// combination fails there).
StateCheck check_state(const Model& model, const Cube& state, const std::vector<Cube>& dnf, std::uint64_t max_runs,
                       const Deadline& deadline, const Options& options = {});
// The same against R as solve() gave it: its DNF, or its circuit (Requirements::circuit, under
// the nominal outcomes) when it has one, which CaDiCaL answers.
StateCheck check_state(const Model& model, const Cube& state, const Requirements& r, std::uint64_t max_runs,
                       const Deadline& deadline, const Options& options = {});

// The runs that serve each cube of R (options.explain): for cube i, runs[i] lists the runs of
// the tick from its states, their sub-cubes a partition of it (less those the assumption
// rules out entirely; all succeed). Cubes are taken in
// order while their runs fit within max_runs altogether; the rest get none and are counted in
// cubes_left_out, so every list given is complete.
struct Witnesses {
  std::vector<std::vector<TracedRun>> runs;
  std::size_t cubes_left_out = 0;
};

// Requires: `dnf` is R's DNF under the execution semantics and options.outcomes;
// validate(model, Semantics::execution) is empty. Throws TimeoutError past the deadline. Under
// robust outcomes, each cube's runs without a failure are followed by one with a failure that
// the tree recovers from, where there is one; under possible, its runs are runs that succeed
// under some combination each, covering the cube (a cover, not a partition).
Witnesses witnesses(const Model& model, const std::vector<Cube>& dnf, std::uint64_t max_runs, const Deadline& deadline,
                    const Options& options = {});

}  // namespace cbt
