// Whether a cube q lies inside R is whether R's DNF restricted to q is a tautology, the
// minimizer's own question; when it is not, any state of q that no cube of R holds is a
// counterexample, and the tick from it fails (core/model/assumption.hpp, uncovered_state). Under an
// assumption the ruled-out cubes join R's: a counterexample is then an allowed state, and runs
// from ruled-out states only are not listed.
#include "core/explain/state_check.hpp"

#include <algorithm>
#include <stdexcept>

#include "core/core.hpp"
#include "core/internal.hpp"
#include "core/model/assumption.hpp"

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

// The full state `values` as a cube.
Cube full_cube(const std::vector<bool>& values) {
  Cube full;
  for (CondId c = 0; c < values.size(); ++c) full.push_back({c, values[c]});
  return full;
}

// The run from the full state `values`.
TracedRun run_from(const Model& m, const std::vector<bool>& values, const Deadline& deadline) {
  TracedRun out;
  for_each_run(m, full_cube(values), deadline, [&](TracedRun&& run) {
    out = std::move(run);
    return false;
  });
  return out;
}

// Under possible outcomes, for a state inside R: runs that succeed, each from states of the
// state that the runs before it left uncovered, until they cover its allowed completions or
// max_runs are listed (more_runs then).
void covering_runs(const Model& m, const Cube& state, const std::vector<Cube>& dont_care, const Options& options,
                   std::uint64_t max_runs, const Deadline& deadline, StateCheck& out) {
  std::vector<Cube> covered = dont_care;
  const std::size_t n = m.conditions.size();
  for_each_run(
      m, state, deadline,
      [&](TracedRun&& run) {
        if (!run.success || !uncovered_state(n, covered, {}, run.states, deadline)) return true;
        if (out.runs.size() == max_runs) {
          out.more_runs = true;
          return false;
        }
        covered.push_back(run.states);
        out.runs.push_back(std::move(run));
        return uncovered_state(n, covered, {}, state, deadline).has_value();
      },
      true, outcome_choice(options));
}

// Under robust outcomes, for a cube of R: the first run from it with a failure chosen whose
// states are allowed, or nullopt when no run has one (no may_fail tick with its pre true, or
// max_failures 0). Every combination succeeds from the cube, so that run succeeds: the tree
// recovers from its failures. The runs before it are those with no failure (Success is chosen
// first), so the search costs what listing the cube's runs does.
std::optional<TracedRun> recovering_run(const Model& m, const Cube& cube, const std::vector<Cube>& dont_care,
                                        const Options& options, const Deadline& deadline) {
  std::optional<TracedRun> out =
      first_allowed_run(m, cube, dont_care, options, deadline, [](const TracedRun& r) { return r.failures > 0; });
  if (out && !out->success) throw std::logic_error("a cube of robust R with a failing run");
  return out;
}

// The check from the runs alone, or nullopt past kCheckSteps trace steps.
std::optional<StateCheck> check_by_runs(const Model& m, const Cube& state, const std::vector<Cube>& dont_care,
                                        std::uint64_t max_runs, const Deadline& deadline, std::uint64_t& ticked) {
  StateCheck out;
  out.holds = true;
  std::uint64_t steps = 0;
  std::optional<TracedRun> failed;
  for_each_allowed_run(m, state, dont_care, deadline, [&](TracedRun&& run) {
    ++ticked;
    steps += run.trace.size();
    if (!run.success) failed = std::move(run);
    if (failed || steps > kCheckSteps) return false;
    if (out.runs.size() < max_runs)
      out.runs.push_back(std::move(run));
    else
      out.more_runs = true;
    return true;
  });
  if (failed) {
    out = {};
    out.counterexample = *uncovered_state(m.conditions.size(), dont_care, {}, failed->states, deadline);
    out.failing_run = run_from(m, out.counterexample, deadline);
    return out;
  }
  if (steps > kCheckSteps) return std::nullopt;
  return out;
}

}  // namespace

StateCheck check_state(const Model& m, const Cube& state, const std::vector<Cube>& dnf, std::uint64_t max_runs,
                       const Deadline& deadline, const Options& options) {
  StateCheck out;
  const std::vector<Cube> dont_care = ruled_out(m);
  if (!allowed_within(dont_care, state, deadline)) {
    out.ruled_out = true;
    return out;
  }
  if (std::optional<std::vector<bool>> bad = uncovered_state(m.conditions.size(), dnf, dont_care, state, deadline)) {
    out.counterexample = std::move(*bad);
    out.failing_run = options.outcomes == OutcomeMode::robust
                          ? breaking_run(m, full_cube(out.counterexample), dont_care, options, deadline)
                          : run_from(m, out.counterexample, deadline);
    return out;
  }
  out.holds = true;
  if (options.outcomes == OutcomeMode::possible) {
    covering_runs(m, state, dont_care, options, max_runs, deadline, out);
    return out;
  }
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

Witnesses witnesses(const Model& m, const std::vector<Cube>& dnf, std::uint64_t max_runs, const Deadline& deadline,
                    const Options& options) {
  Witnesses out;
  const std::vector<Cube> dont_care = ruled_out(m);
  std::uint64_t listed = 0;
  for (const Cube& cube : dnf) {
    std::vector<TracedRun> runs;
    bool fits = true;
    if (options.outcomes == OutcomeMode::possible) {
      StateCheck c;
      covering_runs(m, cube, dont_care, options, max_runs - listed, deadline, c);
      fits = !c.more_runs;
      runs = std::move(c.runs);
    } else {
      for_each_allowed_run(m, cube, dont_care, deadline, [&](TracedRun&& run) {
        fits = listed + runs.size() < max_runs;
        if (fits) runs.push_back(std::move(run));
        return fits;
      });
      if (fits && options.outcomes == OutcomeMode::robust)
        if (std::optional<TracedRun> r = recovering_run(m, cube, dont_care, options, deadline)) {
          fits = listed + runs.size() < max_runs;
          runs.push_back(std::move(*r));
        }
    }
    if (!fits) break;
    listed += runs.size();
    out.runs.push_back(std::move(runs));
  }
  out.cubes_left_out = dnf.size() - out.runs.size();
  return out;
}

StandaloneCheck check_state_alone(const Model& m, const Cube& state, const Options& options, Workspace& workspace) {
  StandaloneCheck out;
  const Deadline deadline{std::chrono::milliseconds(options.timeout_ms)};
  out.status = guarded(
      [&] {
        const std::vector<Cube> dont_care = ruled_out(m);
        if (!allowed_within(dont_care, {}, deadline)) {
          out.message = kUnsatisfiableAssumption;
          return Status::unsatisfiable_assumption;
        }
        if (!allowed_within(dont_care, state, deadline)) {
          out.check.ruled_out = true;
          return Status::solved;
        }
        if (options.outcomes == OutcomeMode::nominal)  // the runs alone answer the nominal outcomes
          if (std::optional<StateCheck> c =
                  check_by_runs(m, state, dont_care, options.max_witnesses, deadline, out.runs)) {
            out.check = std::move(*c);
            return Status::solved;
          }
        out.solved_r = true;
        Options rest = options;
        rest.timeout_ms = deadline.left_ms();
        Result r = solve(m, rest, workspace);
        out.message = std::move(r.message);
        if (r.status == Status::solved)
          out.check = check_state(m, state, r.requirements.dnf, options.max_witnesses, deadline, options);
        return r.status;
      },
      deadline, options.timeout_ms, out.message);
  out.time_ms = deadline.elapsed_ms();
  return out;
}

}  // namespace cbt
