// Under the robust outcomes: for each cube of the fragile states (nominal R outside robust R,
// Result::fragile), one combination of outcomes that breaks it: a run that fails from states of
// the cube, its chosen failures marked in its trace (docs/input-format.md, "Outcomes").
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "core/model/deadline.hpp"
#include "core/model/model.hpp"
#include "core/model/options.hpp"
#include "core/semantics/tick.hpp"

namespace cbt {

struct FailureSchedules {
  std::vector<TracedRun> runs;  // runs[i] breaks cubes[i]: its states lie in it, some allowed
  std::size_t cubes_left_out = 0;
};

// The first run of the tick from `cube`, under the outcomes of `options`, that `wanted` accepts
// and whose states the ruled-out cubes `dont_care` allow some of; nullopt when none is. Throws
// TimeoutError past the deadline.
std::optional<TracedRun> first_allowed_run(const Model& model, const Cube& cube, const std::vector<Cube>& dont_care,
                                           const Options& options, const Deadline& deadline,
                                           const std::function<bool(const TracedRun&)>& wanted);

// The first run of the tick from `cube`, under the outcomes of `options`, that fails from a
// state the ruled-out cubes `dont_care` allow. Requires: there is one (the cube holds an allowed
// state outside robust R). Throws TimeoutError past the deadline.
TracedRun breaking_run(const Model& model, const Cube& cube, const std::vector<Cube>& dont_care, const Options& options,
                       const Deadline& deadline);

// For the first `max_runs` cubes (the rest counted in cubes_left_out), the first run of the
// tick from the cube, under the outcomes of `options`, that fails from an allowed state.
// Requires: every cube holds an allowed state from which some combination fails (the cubes of
// Result::fragile); validate(model, Semantics::execution) is empty. Throws TimeoutError past
// the deadline.
FailureSchedules failure_schedules(const Model& model, const std::vector<Cube>& cubes, const Options& options,
                                   std::uint64_t max_runs, const Deadline& deadline);

}  // namespace cbt
