// Whether a cube q lies inside R is whether R's DNF restricted to q is a tautology, the
// minimizer's own question; when it is not, any state of q that no cube of R holds is a
// counterexample, and the tick from it fails (core/assumption.hpp, uncovered_state). Under an
// assumption the ruled-out cubes join R's: a counterexample is then an allowed state, and runs
// from ruled-out states only are not listed.
#include "core/state_check.hpp"

#include <algorithm>

#include "core/assumption.hpp"

namespace cbt {
namespace {

// The runs from `cube` whose states are not all ruled out, to `visit` (for_each_run's protocol).
template <typename Visit>
void for_each_allowed_run(const Model& m, const Cube& cube, const std::vector<Cube>& dont_care,
                          const Deadline& deadline, Visit visit) {
  for_each_run(m, cube, deadline, [&](TracedRun&& run) {
    return !allowed_within(dont_care, run.states, deadline) || visit(std::move(run));
  });
}

}  // namespace

StateCheck check_state(const Model& m, const Cube& state, const std::vector<Cube>& dnf, std::uint64_t max_runs,
                       const Deadline& deadline) {
  StateCheck out;
  const std::vector<Cube> dont_care = ruled_out(m);
  if (!allowed_within(dont_care, state, deadline)) {
    out.ruled_out = true;
    return out;
  }
  if (std::optional<std::vector<bool>> bad = uncovered_state(m.conditions.size(), dnf, dont_care, state, deadline)) {
    out.counterexample = std::move(*bad);
    Cube full;
    for (CondId c = 0; c < m.conditions.size(); ++c) full.push_back({c, out.counterexample[c]});
    for_each_run(m, full, deadline, [&](TracedRun&& run) {
      out.failing_run = std::move(run);
      return false;
    });
    return out;
  }
  out.holds = true;
  for_each_allowed_run(m, state, dont_care, deadline, [&](TracedRun&& run) {
    if (out.runs.size() == max_runs) {
      out.more_runs = true;
      return false;
    }
    out.runs.push_back(std::move(run));
    return true;
  });
  return out;
}

Witnesses witnesses(const Model& m, const std::vector<Cube>& dnf, std::uint64_t max_runs, const Deadline& deadline) {
  Witnesses out;
  const std::vector<Cube> dont_care = ruled_out(m);
  std::uint64_t listed = 0;
  for (const Cube& cube : dnf) {
    std::vector<TracedRun> runs;
    bool fits = true;
    for_each_allowed_run(m, cube, dont_care, deadline, [&](TracedRun&& run) {
      fits = listed + runs.size() < max_runs;
      if (fits) runs.push_back(std::move(run));
      return fits;
    });
    if (!fits) break;
    listed += runs.size();
    out.runs.push_back(std::move(runs));
  }
  out.cubes_left_out = dnf.size() - out.runs.size();
  return out;
}

}  // namespace cbt
