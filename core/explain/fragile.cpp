#include "core/explain/fragile.hpp"

#include <stdexcept>

#include "core/model/assumption.hpp"

namespace cbt {

FailureSchedules failure_schedules(const Model& model, const std::vector<Cube>& cubes, const Options& options,
                                   std::uint64_t max_runs, const Deadline& deadline) {
  const std::vector<Cube> dont_care = ruled_out(model);
  const OutcomeChoice outcomes{true, options.max_failures.value_or(~std::uint32_t(0))};
  FailureSchedules out;
  for (const Cube& cube : cubes) {
    if (out.runs.size() == max_runs) {
      ++out.cubes_left_out;
      continue;
    }
    std::optional<TracedRun> breaking;
    for_each_run(
        model, cube, deadline,
        [&](TracedRun&& run) {
          if (run.success || !allowed_within(dont_care, run.states, deadline)) return true;
          breaking = std::move(run);
          return false;
        },
        true, outcomes);
    if (!breaking) throw std::logic_error("a fragile cube without a run that fails from an allowed state");
    out.runs.push_back(std::move(*breaking));
  }
  return out;
}

}  // namespace cbt
