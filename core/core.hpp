// The map of core/: everything api/ and server/ may call, grouped by the file that implements it.
// Data flows model -> check -> schedule -> encode -> engine -> minimize -> formula.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/check.hpp"         // check(): assumptions 3-5, structural rules
#include "core/model.hpp"         // Model, Node, Action, Lit, Cube
#include "core/options.hpp"       // Options, Engine, Semantics
#include "core/requirements.hpp"  // Requirements, Formula, Stats, Result
#include "core/schedule.hpp"      // node_lengths(), schedule(): timing of Algorithm 1
#include "core/state_check.hpp"   // check_state(): a given initial state against R, with its runs
#include "core/tick.hpp"          // tick_lengths(), horizon_of(), tick_from(), for_each_run(): the execution semantics
#include "core/tuning.hpp"        // every constant that trades time or memory for completeness or speed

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
// variables behind, which slow the later solves of large trees.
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

 private:
  std::unique_ptr<z3::solver> solver_;  // destroyed before the context it belongs to
  std::unique_ptr<z3::context> ctx_;
  unsigned uses_ = 0;
  std::uint64_t variables_ = 0;
};

// solve.cpp: the one entry point. Requires: check(model) is empty.
// Returns solved with R, or timeout / too_large with a message; never a partial answer.
Result solve(const Model& model, const Options& options, Workspace& workspace);
Result solve(const Model& model, const Options& options);  // with a workspace of its own

// state_check.cpp: POST /check, the check of `state` (check_state()) without R when the runs
// from it are few: they are ticked until one fails from an allowed state (a counterexample:
// done) or all have succeeded (it holds). Past kCheckSteps trace steps R is solved for after
// all, and the check reads it. Same budget and statuses as solve(). Requires:
// check(model, Semantics::execution) is empty, options.semantics is execution.
struct StandaloneCheck {
  Status status = Status::solved;
  std::string message;
  StateCheck check;      // meaningful only when solved
  bool solved_r = false;  // the runs were too many, so R was computed
  std::uint64_t runs = 0;   // runs ticked
  double time_ms = 0;
};
StandaloneCheck check_state_alone(const Model& model, const Cube& state, const Options& options,
                                  Workspace& workspace);


// solve.cpp: the encoding of `semantics` as SMT-LIB2 (the paper form, or the execution
// circuit). Requires: check(model, semantics) is empty. too_large (with a message) when the
// encoding would exceed kMaxEncodeSize or the script max_bytes; timeout when it is not written
// within timeout_ms. Never a partial script.
struct SmtlibResult {
  Status status;
  std::string script;
  std::string message;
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
