#include "core/explain/fragile.hpp"

#include <stdexcept>

#include "core/model/assumption.hpp"

namespace cbt {

std::optional<TracedRun> first_allowed_run(const Model& model, const Cube& cube, const std::vector<Cube>& dont_care,
                                           const Options& options, const Deadline& deadline,
                                           const std::function<bool(const TracedRun&)>& wanted) {
  std::optional<TracedRun> out;
  for_each_run(
      model, cube, deadline,
      [&](TracedRun&& run) {
        if (wanted(run) && allowed_within(dont_care, run.states, deadline)) out = std::move(run);
        return !out;
      },
      true, outcome_choice(options));
  return out;
}

TracedRun breaking_run(const Model& model, const Cube& cube, const std::vector<Cube>& dont_care, const Options& options,
                       const Deadline& deadline) {
  std::optional<TracedRun> breaking =
      first_allowed_run(model, cube, dont_care, options, deadline, [](const TracedRun& r) { return !r.success; });
  if (!breaking) throw std::logic_error("a cube outside robust R without a run that fails from an allowed state");
  return std::move(*breaking);
}

FailureSchedules failure_schedules(const Model& model, const std::vector<Cube>& cubes, const Options& options,
                                   std::uint64_t max_runs, const Deadline& deadline) {
  const std::vector<Cube> dont_care = ruled_out(model);
  FailureSchedules out;
  for (const Cube& cube : cubes) {
    if (out.runs.size() == max_runs)
      ++out.cubes_left_out;
    else
      out.runs.push_back(breaking_run(model, cube, dont_care, options, deadline));
  }
  return out;
}

}  // namespace cbt
