// The map of core/: what api/ and server/ may call, and where each stage of a solve lives.
//
// A request's model goes through the stages in this order. solve() (solve.cpp) takes the
// summaries first; when they outgrow their limits it falls to an engine; the minimizer
// turns whatever cubes came back into the answer. The explanations ask the same stages again.
//
//   model/       what a solve is given and returns
//     model.hpp          Model, Node, Action, Lit, Cube: dense ids, children after parents
//     options.hpp        Options, Engine, Semantics, with defaults and ranges
//     requirements.hpp   Requirements (prime DNF, formula), Stats, Result, Status
//     validate.hpp       validate(): the paper's assumptions 3-5 and the structural rules
//     assumption.hpp     domain assumptions: the states a CNF rules out are don't-cares
//     deadline.hpp       Deadline, Watchdog: the time budget of one request
//   semantics/   what a tree means, without a solver
//     schedule.hpp       plans: the timing of Algorithm 1 (node lengths, step of each leaf)
//     tick.hpp           execution: one tick as BehaviorTree.CPP runs it, and its runs
//     ternary_tick.hpp   the tick over partly known states (true, false, unknown)
//   summaries/   1. R without a solver, while the behaviours stay few
//     bits.hpp           bit sets and bit cubes, shared with the minimizer
//     word_buffer.hpp    a word array with inline storage, under the pair sets
//     pair_set.hpp       a set of (requirement, effect) pairs
//     pair_algebra.hpp   compose, union, absorb: the operations summaries are built from
//     liveness.hpp       which variables a later node may read: effects keep only those
//     plans_summary.hpp  plans: each node's summary bottom-up, then the walk above (plans_walk.cpp)
//     execution_summary.hpp  execution: success and failure sets, then the walk (execution_walk.cpp)
//     (summarize.cpp)    summarize(): either semantics, the walk taking turns with the enumeration
//   encode/      the tree as Z3 terms, for the engines and `cbtreq encode`
//     encoding.hpp       plans: the time-indexed transition system, paper and compact forms
//                        (transition.cpp, plans.cpp), SMT-LIB2 (smtlib.cpp)
//     execution.hpp      execution: the tick as a circuit of definitions
//   engines/     2. R with a solver, when the summaries gave up (internal.hpp declares them)
//     (enumerate.cpp)    the blocking loop and the shrinking of cubes to primes, shared
//     (allsat_plans.cpp, allsat_execution.cpp)  projected AllSAT, the default engine
//     circuit_sat.hpp    the execution circuit as clauses in CaDiCaL, the execution AllSAT's solver
//     (qe.cpp)           quantifier elimination, `"engine": "qe"`
//     solver_for.hpp     the kept solver or one of its own
//   minimize/    3. the cubes to an irredundant prime cover and a factored formula
//     minimize.hpp       expand to primes (expand.cpp), drop redundant ones (irredundant.cpp)
//     cube_matrix.hpp, columns.hpp, tautology.hpp   the rows, their columns, the tautology check
//     (formula.cpp)      factor(), evaluate()
//   explain/     why: the answers about an answer
//     plan_witness.hpp   plans: the plans that serve each cube
//     state_check.hpp    execution: a state against R, with its runs; the runs of each cube
//     nearest_fixes.hpp  the fewest condition changes that put a state inside R
//     diagnose.hpp       what no run can use or tell apart (`cbtreq lint`)
//     compare.hpp        plans against execution: where the two R differ
//     fragile.hpp        robust outcomes: a combination of outcomes that breaks each fragile cube
//     failure_profile.hpp robust R's size for max_failures 0, 1, 2, ... (options.failure_profile)
//   internal.hpp  the engines, summarize() and minimize() as solve.cpp calls them
//   tuning.hpp    every constant that trades time or memory for completeness or speed
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/explain/fragile.hpp"
#include "core/explain/state_check.hpp"
#include "core/model/model.hpp"
#include "core/model/options.hpp"
#include "core/model/requirements.hpp"
#include "core/model/validate.hpp"
#include "core/semantics/schedule.hpp"
#include "core/semantics/tick.hpp"
#include "core/tuning.hpp"

namespace z3 {
class context;
class solver;
}  // namespace z3

namespace cbt {

// solve.cpp: a Z3 context and Boolean solver kept between the solves of one thread, because a
// fresh context per solve pays page faults and the QF_FD solver's parameter set-up each time
// (measured: bench/RESULTS.md, "Decisions measured along the way"). Not thread-safe: one per
// thread. Each solve works inside push/pop. After a solve that was interrupted or failed both
// are replaced (a pending interrupt could break the next call), and also after kRenewAfter
// solves or kRenewVariables encoding variables: popped assertions leave solver-internal
// variables behind, which slow the later solves of large trees. Its Progress is that of the
// solve running on it, for other threads to read (solve() resets it).
class Workspace {
 public:
  Workspace();
  ~Workspace();
  Workspace(const Workspace&) = delete;
  Workspace& operator=(const Workspace&) = delete;
  z3::context& context();              // created on first use
  z3::solver& solver();                // a boolean_solver() of context(), created on first use
  void discard();                      // the next context() is a new one
  void used(std::uint64_t variables);  // counts a clean solve and its encoding's size
  Progress& progress();

 private:
  std::unique_ptr<z3::solver> solver_;  // destroyed before the context it belongs to
  std::unique_ptr<z3::context> ctx_;
  unsigned uses_ = 0;
  std::uint64_t variables_ = 0;
  Progress progress_;
};

// solve.cpp: the one entry point. Requires: validate(model) is empty.
// Returns solved with R, or timeout / too_large with a message; never a partial answer.
Result solve(const Model& model, const Options& options, Workspace& workspace);
Result solve(const Model& model, const Options& options);  // with a workspace of its own

// state_check.cpp: POST /check, the check of `state` (check_state()) without R when the runs
// from it are few: they are ticked until one fails from an allowed state or all have
// succeeded (it holds: done). Past kCheckSteps trace steps, or for the nearest fixes of a state
// that fails, R is solved for after all and the check reads it; when R does not come, a
// failing state's check is the runs' without fixes (StateCheck::fixes_missing). Same budget
// and statuses as solve(). Requires:
// validate(model, Semantics::execution) is empty, options.semantics is execution.
struct StandaloneCheck {
  Status status = Status::solved;
  std::string message;
  StateCheck check;        // meaningful only when solved
  bool solved_r = false;   // R was computed (the runs were too many, or the state fails)
  std::uint64_t runs = 0;  // runs ticked
  double time_ms = 0;
};
StandaloneCheck check_state_alone(const Model& model, const Cube& state, const Options& options, Workspace& workspace);

// solve.cpp: the encoding of `semantics` as SMT-LIB2 (the paper form, or the execution
// circuit). Requires: validate(model, semantics) is empty. too_large (with a message) when the
// encoding would exceed kMaxEncodeSize or the script max_bytes; timeout when it is not written
// within timeout_ms; `unmodelled` (with a message, status too_large) for an execution tree whose
// runs are not one tick (one_tick_exact()), which the circuit does not follow. Never a partial
// script.
struct SmtlibResult {
  Status status;
  std::string script;
  std::string message;
  bool unmodelled = false;
};
SmtlibResult encode_smtlib(const Model& model, std::uint64_t timeout_ms, std::size_t max_bytes,
                           Semantics semantics = Semantics::plans);

// formula.cpp: a factored formula equivalent to an irredundant DNF. Throws TimeoutError past
// the deadline.
class Deadline;
Formula factor(const std::vector<Cube>& dnf, const Deadline& deadline);

// formula.cpp: the value of a formula / DNF under a full assignment of the conditions.
bool evaluate(const Formula& f, const std::vector<bool>& state);
bool evaluate(const std::vector<Cube>& dnf, const std::vector<bool>& state);

}  // namespace cbt
