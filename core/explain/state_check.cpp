// Whether a cube q lies inside R is whether R's DNF restricted to q is a tautology, the
// minimizer's own question; when it is not, any state of q that no cube of R holds is a
// counterexample, and the tick from it fails (core/model/assumption.hpp, uncovered_state). Under an
// assumption the ruled-out cubes join R's: a counterexample is then an allowed state, and runs
// from ruled-out states only are not listed.
#include "core/explain/state_check.hpp"

#include <algorithm>
#include <functional>
#include <stdexcept>

#include "core/core.hpp"
#include "core/encode/answer_circuit.hpp"
#include "core/engines/circuit_sat.hpp"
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

// Thrown by the runs' question to the nearest fixes past kCheckSteps trace steps: R answers.
struct TooManySteps {};

// The first run from `cube` whose states are not all ruled out.
TracedRun first_allowed(const Model& m, const Cube& cube, const std::vector<Cube>& dont_care,
                        const Deadline& deadline) {
  std::optional<TracedRun> out;
  for_each_allowed_run(m, cube, dont_care, deadline, [&](TracedRun&& run) {
    out = std::move(run);
    return false;
  });
  return std::move(out.value());
}

// The part of `cube` around its allowed state s as a cube without ruled-out states: s's
// literals added while a ruled-out cube meets it, each one that the ruled-out cube contradicts.
Cube narrowed(Cube cube, const std::vector<bool>& s, const std::vector<Cube>& dont_care) {
  auto meets = [&](const Cube& d) {
    return std::none_of(d.begin(), d.end(), [&](Lit l) {
      return std::any_of(cube.begin(), cube.end(), [&](Lit c) { return c == l.negated(); });
    });
  };
  for (auto d = std::find_if(dont_care.begin(), dont_care.end(), meets); d != dont_care.end();
       d = std::find_if(dont_care.begin(), dont_care.end(), meets)) {
    const Lit against = *std::find_if(d->begin(), d->end(), [&](Lit l) { return s[l.cond] != l.positive; });
    cube.insert(std::lower_bound(cube.begin(), cube.end(), against.negated()), against.negated());
  }
  return cube;
}

// A failing state's nearest fixes from the runs alone (nominal outcomes): the cube of F that
// meets q' is that of a failing run from q', widened (a literal dropped where every allowed run
// from the cube fails, when they are at most kWidenRuns) and narrowed to allowed states.
// Throws TooManySteps past kCheckSteps trace steps in all.
void fixes_by_runs(const Model& m, const Cube& state, const std::vector<Cube>& dont_care, std::uint64_t max_fixes,
                   const Deadline& deadline, std::uint64_t& ticked, StateCheck& out) {
  std::uint64_t steps = 0;
  const std::size_t n = m.conditions.size();
  auto count = [&](const TracedRun& run) {
    ++ticked;
    steps += run.trace.size();
    if (steps > kCheckSteps) throw TooManySteps{};
  };
  auto surely_fails = [&](const Cube& cube) {
    bool fails = true;
    std::uint64_t seen = 0;
    for_each_allowed_run(m, cube, dont_care, deadline, [&](TracedRun&& run) {
      count(run);
      fails = !run.success && ++seen <= kWidenRuns;
      return fails;
    });
    return fails;
  };
  const FailingCube failing = [&](const Cube& q) {
    std::optional<Cube> f;
    for_each_allowed_run(m, q, dont_care, deadline, [&](TracedRun&& run) {
      count(run);
      if (!run.success) f = std::move(run.states);
      return !f;
    });
    if (!f) return f;
    const std::vector<bool> s = *uncovered_state(n, dont_care, {}, *f, deadline);  // in q'
    for (std::size_t i = 0; i < f->size();) {
      Cube wider = *f;
      wider.erase(wider.begin() + static_cast<std::ptrdiff_t>(i));
      if (surely_fails(wider))
        *f = std::move(wider);
      else
        ++i;
    }
    return std::optional<Cube>(narrowed(std::move(*f), s, dont_care));
  };
  out.fixes = nearest_fixes(n, state, failing, dont_care, max_fixes, deadline);
  for (const Fix& f : out.fixes.fixes) out.fix_runs.push_back(first_allowed(m, f.state, dont_care, deadline));
}

}  // namespace

namespace {

// What a check asks of R: an allowed completion of a cube outside it (nullopt: none), the
// nearest fixes of a state outside it, and the run to show from a fix's state.
struct Questions {
  std::function<std::optional<std::vector<bool>>(const Cube&)> outside;
  std::function<Fixes(const Cube&)> fixes;
  std::function<TracedRun(const Cube&)> fix_run;
};

StateCheck check_against(const Model& m, const Cube& state, const Questions& r, const std::vector<Cube>& dont_care,
                         std::uint64_t max_runs, const Deadline& deadline, const Options& options) {
  StateCheck out;
  if (!allowed_within(dont_care, state, deadline)) {
    out.ruled_out = true;
    return out;
  }
  if (std::optional<std::vector<bool>> bad = r.outside(state)) {
    out.counterexample = std::move(*bad);
    out.failing_run = options.outcomes == OutcomeMode::robust
                          ? breaking_run(m, full_cube(out.counterexample), dont_care, options, deadline)
                          : run_from(m, out.counterexample, deadline);
    out.fixes = r.fixes(state);
    for (const Fix& f : out.fixes.fixes) out.fix_runs.push_back(r.fix_run(f.state));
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

// R's circuit as the check's questions, in CaDiCaL with the assumption's clauses: a state
// outside R is a model of the cube and !R; the cube of F around it that the fixes' search
// needs is the state's literals in the refutation of the state and R (the unsat core; every
// allowed state of it is outside R), shrunk to a prime of that and narrowed to allowed states.
class CircuitQuestions {
 public:
  CircuitQuestions(const Circuit& circuit, std::size_t conditions, const std::vector<Cube>& dont_care,
                   const Deadline& deadline)
      : gates_(gates_of(circuit, conditions)), sat_(gates_), dont_care_(dont_care), deadline_(deadline) {
    for (const Cube& d : dont_care) sat_.rule_out(d);
  }

  std::optional<std::vector<bool>> outside(const Cube& cube) {
    if (!solve(cube, -sat_.target())) return std::nullopt;
    std::vector<bool> s(gates_.initial.size());
    for (CondId c = 0; c < s.size(); ++c) s[c] = sat_.value(sat_.literal({c, true}));
    return s;
  }

  std::optional<Cube> failing(const Cube& q) {
    const std::optional<std::vector<bool>> s = outside(q);
    if (!s) return std::nullopt;
    const Cube full = full_cube(*s);
    if (solve(full, sat_.target())) throw std::logic_error("a state outside R's circuit is inside it");
    Cube core;
    for (Lit l : full)
      if (sat_.failed(sat_.literal(l))) core.push_back(l);
    // a literal dropped while the rest still refutes R: a prime of !R among the allowed states
    for (std::size_t i = 0; i < core.size();) {
      Cube rest = core;
      rest.erase(rest.begin() + static_cast<std::ptrdiff_t>(i));
      if (solve(rest, sat_.target()))
        ++i;
      else
        core = std::move(rest);
    }
    return narrowed(std::move(core), *s, dont_care_);
  }

  bool any_allowed() { return solve({}, sat_.target()); }

 private:
  bool solve(const Cube& cube, int also) {
    std::vector<int> assumptions{also};
    for (Lit l : cube) assumptions.push_back(sat_.literal(l));
    return sat_.solve(assumptions, deadline_);
  }

  CircuitGates gates_;
  CircuitSat sat_;
  const std::vector<Cube>& dont_care_;
  const Deadline& deadline_;
};

}  // namespace

StateCheck check_state(const Model& m, const Cube& state, const std::vector<Cube>& dnf, std::uint64_t max_runs,
                       const Deadline& deadline, const Options& options) {
  const std::vector<Cube> dont_care = ruled_out(m);
  const std::size_t n = m.conditions.size();
  const Questions r{[&](const Cube& q) { return uncovered_state(n, dnf, dont_care, q, deadline); },
                    [&](const Cube& q) { return nearest_fixes(n, q, dnf, dont_care, max_runs, deadline); },
                    [&](const Cube& f) { return std::move(check_state(m, f, dnf, 1, deadline, options).runs.at(0)); }};
  return check_against(m, state, r, dont_care, max_runs, deadline, options);
}

StateCheck check_state(const Model& m, const Cube& state, const Requirements& req, std::uint64_t max_runs,
                       const Deadline& deadline, const Options& options) {
  if (!req.circuit) return check_state(m, state, req.dnf, max_runs, deadline, options);
  const std::vector<Cube> dont_care = ruled_out(m);
  CircuitQuestions circuit(*req.circuit, m.conditions.size(), dont_care, deadline);
  const Questions r{[&](const Cube& q) { return circuit.outside(q); },
                    [&](const Cube& q) {
                      if (!circuit.any_allowed()) return Fixes{};
                      return nearest_fixes(
                          m.conditions.size(), q, [&](const Cube& c) { return circuit.failing(c); }, dont_care,
                          max_runs, deadline);
                    },
                    [&](const Cube& f) { return first_allowed(m, f, dont_care, deadline); }};
  return check_against(m, state, r, dont_care, max_runs, deadline, options);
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
        // The runs alone answer the nominal outcomes, a failing state's fixes too while the
        // runs they tick stay within kCheckSteps.
        std::optional<StateCheck> by_runs;
        if (options.outcomes == OutcomeMode::nominal)
          by_runs = check_by_runs(m, state, dont_care, options.max_witnesses, deadline, out.runs);
        if (by_runs && by_runs->holds) {
          out.check = std::move(*by_runs);
          return Status::solved;
        }
        if (by_runs) try {
            fixes_by_runs(m, state, dont_care, options.max_witnesses, deadline, out.runs, *by_runs);
            out.check = std::move(*by_runs);
            return Status::solved;
          } catch (const TooManySteps&) {  // R answers; the verdict stays for when it does not come
            by_runs->fixes = {};
            by_runs->fix_runs.clear();
          }
        Options rest = options;
        rest.timeout_ms = deadline.left_ms();
        Result r = solve(m, rest, workspace);
        if (r.status != Status::solved && by_runs) {
          out.check = std::move(*by_runs);
          out.check.fixes_missing = "no nearest fixes: R, which they need, did not come: " + r.message;
          return Status::solved;
        }
        out.solved_r = true;
        out.message = std::move(r.message);
        if (r.status == Status::solved)
          out.check = check_state(m, state, r.requirements, options.max_witnesses, deadline, options);
        return r.status;
      },
      deadline, options.timeout_ms, out.message);
  out.time_ms = deadline.elapsed_ms();
  return out;
}

}  // namespace cbt
