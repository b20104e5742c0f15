// Internal to core/ (solve.cpp and the tests call these; api/ and server/ never do): the two
// engines, the summaries and the minimizer they share. Each engine returns cubes whose
// disjunction is exactly R; the minimizer turns them into an irredundant prime cover.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include <z3++.h>

#include "core/core.hpp"
#include "core/model/deadline.hpp"
#include "core/model/model.hpp"
#include "core/model/requirements.hpp"
#include "core/tuning.hpp"

namespace cbt {

// enumerate.cpp: while `s` has a model (under `assumptions`), `cubes_of` turns it into cubes
// of R, the first one satisfied by the model; they are kept and blocked over `initial` (the
// time-0 variable of each condition). Returns the cubes, or {{}} as soon as a cube is empty
// (R is true). Throws TooLargeError past max_cubes, TimeoutError past the deadline.
std::vector<Cube> enumerate_cubes(z3::solver& s, const z3::expr_vector& initial,
                                  const std::function<std::vector<Cube>(const z3::model&)>& cubes_of,
                                  const Deadline& deadline, std::uint64_t max_cubes, Stats& stats,
                                  const z3::expr_vector* assumptions = nullptr);

// enumerate.cpp: adds to `s` the clause that no state of `cube` (over `initial`) is found again.
void block(z3::solver& s, const z3::expr_vector& initial, const Cube& cube);

// What prime_implicant() may learn without a solver check, each test optional; false says
// nothing. outside(rest, l) true: it found a state of rest & !l that is not in R, so l stays.
// inside(c) true: every state of the cube c is in R.
struct ImplicantTests {
  std::function<bool(const Cube& rest, Lit dropped)> outside;
  std::function<bool(const Cube& cube)> inside;
};

// A solver check of a cube against the negation of R: the literals of `cube` but cube[skip] (or
// all, for skip >= cube.size()) in a refutation of them, in cube order; nullopt when some state
// of them is outside R (a refuter may tell an outside test of that state). Counts its checks
// in the stats, throws TimeoutError past the deadline.
using Refuter = std::function<std::optional<Cube>(const Cube& cube, std::size_t skip)>;

// enumerate.cpp: the refuter of `s`, which holds the negation of R under the assumptions
// `refuted` (if any), its cubes over `initial`; `learn` (optional) is told of each model's
// initial state (by CondId) outside R.
Refuter z3_refuter(z3::solver& s, const z3::expr_vector& initial, const z3::expr_vector& refuted,
                   const Deadline& deadline, Stats& stats,
                   std::function<void(const std::vector<bool>& outside)> learn = {});

// enumerate.cpp: a prime implicant of R inside `cube` (an implicant of it): the literals
// `inside` lets go of (from a refutation first, for a cube of more than 64 literals); then,
// when the literals `outside` shows needed are all or refute alone, those; else each literal
// left dropped while the rest still refutes (a refutation of it where it does), unless
// `outside` shows it needed, after a refutation of the whole cube unless `inside` already
// showed it is one. Throws std::logic_error when a check shows `cube` is not an implicant.
Cube prime_implicant(const Refuter& refute, const Cube& cube, const ImplicantTests& tests = {});

// enumerate.cpp: the error of a result with more than max_cubes cubes (before minimization).
TooManyCubesError too_many_cubes(std::uint64_t max_cubes);

// engines/allsat_plans.cpp: projected model enumeration over the compact form, inside a push/pop of
// `s` (a boolean_solver() of the context the terms are made in).
std::vector<Cube> enumerate_allsat(z3::solver& s, const Model& model, const Deadline& deadline, std::uint64_t max_cubes,
                                   Stats& stats);
// engines/allsat_execution.cpp: the same over the execution circuit (core/encode/execution.hpp),
// its terms made in `ctx` and its checks in CaDiCaL (core/engines/circuit_sat.hpp).
std::vector<Cube> enumerate_allsat_execution(z3::context& ctx, const Model& model, const Deadline& deadline,
                                             std::uint64_t max_cubes, Stats& stats);

// engines/allsat_execution.cpp: that enumeration as work that stops and goes on, for the execution walk to
// take turns with (solve.cpp). Its terms belong to `ctx`, which must outlive it; its solver is a
// CaDiCaL of its own. Throws TooLargeError past max_cubes and TimeoutError past the deadline.
class ExecutionEnumeration {
 public:
  ExecutionEnumeration(z3::context& ctx, const Model& model, const Deadline& deadline, std::uint64_t max_cubes,
                       Stats& stats);
  ~ExecutionEnumeration();
  ExecutionEnumeration(const ExecutionEnumeration&) = delete;
  ExecutionEnumeration& operator=(const ExecutionEnumeration&) = delete;
  // Enumerates until R_exec is complete (true) or `steps` more steps, each a solver check or a
  // prime found, have been taken (false; the next call goes on from there).
  bool run(std::uint64_t steps);
  bool complete() const;
  std::vector<Cube> take();  // R_exec's primes (or {{}} when R is true), once complete()

 private:
  struct Search;
  std::unique_ptr<Search> search_;
};

// summaries/summarize.cpp: R from per-node summaries composed up the tree and, above the nodes whose
// summary grew too large, requirements carried back from the goal, without a solver, under
// the plans or the execution semantics. Returns nullopt when a set of those requirements
// would hold more than `limit` rows (then enumeration has to run). Under the execution
// semantics, each time the walk has worked about as long as one solver check takes, it calls
// `meanwhile` (if given), and stops with nullopt as soon as that says the answer came from
// elsewhere. Requires under the execution semantics: one_tick_exact(model), and no node that
// one_tick_form() rewrites (core/semantics/tick.hpp), as find_cubes() gives it.
std::optional<std::vector<Cube>> summarize(const Model& model, Semantics semantics, const Deadline& deadline,
                                           std::size_t limit, Stats& stats, const std::function<bool()>& meanwhile);

// engines/qe.cpp: Z3's quantifier elimination over the paper form, then a cube cover of the
// quantifier-free result.
std::vector<Cube> eliminate_qe(z3::context& ctx, const Model& model, const Deadline& deadline, std::uint64_t max_cubes,
                               Stats& stats);
// engines/qe.cpp: the same over the execution circuit, whose intermediate variables are bound
// by an existential, and with Model::choices its choices too, or by a universal with
// `every_choice` (R then holds the states from which every combination succeeds).
std::vector<Cube> eliminate_qe_execution(z3::context& ctx, const Model& model, const Deadline& deadline,
                                         std::uint64_t max_cubes, Stats& stats, bool every_choice = false);

// solve.cpp: runs work() on the workspace's context under a Watchdog for the deadline. After an
// interrupt or an exception the context is discarded (a pending interrupt or a failed pop could
// break the next use); else the workspace counts the variables work() says it encoded.
void watched(Workspace& workspace, const Deadline& deadline, const std::function<std::uint64_t(z3::context&)>& work);

// solve.cpp: runs `work` and says how it ended: the status it returns (having set `message`
// unless it is solved), or timeout when a TimeoutError (or a Z3 exception once the deadline
// has passed: an interrupt) stopped it, too_large for a TooLargeError, with their messages
// (`budget_ms` names the budget). Another Z3 exception is a bug of cbtreq, thrown on as
// std::runtime_error.
Status guarded(const std::function<Status()>& work, const Deadline& deadline, std::uint64_t budget_ms,
               std::string& message);

// minimize.cpp: expands every cube to a prime implicant of R | DC (R = the disjunction of
// `cubes`, DC that of `dont_care`), drops duplicates and cubes covered by the others and DC
// (core/minimize/minimize.hpp: the two phases): a cover that agrees with R outside DC. The result is
// sorted by size, then by literal.
std::vector<Cube> minimize(std::vector<Cube> cubes, const std::vector<Cube>& dont_care, const Deadline& deadline,
                           Stats& stats);

// solve.cpp: R under the robust or possible outcomes from the runs of every combination of
// outcomes (for_each_run() choosing them), what solve() takes for trees whose runs are not one
// tick each; under robust, `fragile` gets cubes of nominal R outside R. Throws TooLargeError past
// kMostOutcomeRuns runs or max_cubes cubes, TimeoutError past the deadline.
std::vector<Cube> outcome_run_cubes(const Model& model, const Options& options, const std::vector<Cube>& dont_care,
                                    const Deadline& deadline, Stats& stats, std::vector<Cube>* fragile);

// solve.cpp: the answer whose cubes are `cubes`, up to the don't-cares: prime, irredundant,
// factored.
Requirements requirements_of(std::vector<Cube> cubes, const std::vector<Cube>& dont_care, const Deadline& deadline,
                             Stats& stats);

// complement.cpp: cubes whose disjunction is the negation of that of `cubes` (over the
// variables they mention; {{}} for no cube, {} when one is empty). Throws TooLargeError past
// max_cubes, TimeoutError past the deadline.
std::vector<Cube> complement(const std::vector<Cube>& cubes, const Deadline& deadline, std::uint64_t max_cubes);

}  // namespace cbt
