// Whether a cube q lies inside R is whether R's DNF restricted to q is a tautology, the
// minimizer's own question (core/minimize.hpp); when it is not, the tautology check's witness
// is a cube that no cube of R meets, so q with it is a sub-cube outside R: any state there is a
// counterexample, and the tick from it fails.
#include "core/state_check.hpp"

#include <algorithm>

#include "core/minimize.hpp"
#include "core/tautology.hpp"

namespace cbt {
namespace {

// A state outside R inside `state`, or nullopt when `state` lies inside R.
std::optional<std::vector<bool>> outside(const Model& m, const Cube& state, const std::vector<Cube>& dnf,
                                         const Deadline& deadline) {
  std::vector<bool> values(m.conditions.size(), false);
  for (Lit l : state) values[l.cond] = l.positive;
  if (dnf.empty()) return values;
  if (std::any_of(dnf.begin(), dnf.end(), [](const Cube& c) { return c.empty(); })) return std::nullopt;
  const BitIndex index(dnf);
  const CubeMatrix rows = index.matrix(dnf).restrict_to(index.bits(state).data());
  TautologyCheck tautology(index.words(), deadline);
  std::vector<Word> witness;
  if (tautology.holds(rows, &witness)) return std::nullopt;
  for (Lit l : index.cube(witness.data())) values[l.cond] = l.positive;
  for (Lit l : state) values[l.cond] = l.positive;
  return values;
}

}  // namespace

StateCheck check_state(const Model& m, const Cube& state, const std::vector<Cube>& dnf, std::uint64_t max_runs,
                       const Deadline& deadline) {
  StateCheck out;
  if (std::optional<std::vector<bool>> bad = outside(m, state, dnf, deadline)) {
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
  for_each_run(m, state, deadline, [&](TracedRun&& run) {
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
  std::uint64_t listed = 0;
  for (const Cube& cube : dnf) {
    std::vector<TracedRun> runs;
    bool fits = true;
    for_each_run(m, cube, deadline, [&](TracedRun&& run) {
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
