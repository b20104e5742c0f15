// The solver of one engine's solve (internal to core/engines/): the Workspace's kept solver inside
// a push/pop, or a solver of its own for a large encoding.
#pragma once

#include <optional>

#include <z3++.h>

#include "core/tuning.hpp"

namespace cbt {

// Leaves a kept solver as it was found. A pop that fails (after an interrupt) needs no handling
// here: solve() then discards the whole workspace.
class SolverScope {
 public:
  explicit SolverScope(z3::solver& s) : s_(s) { s_.push(); }
  ~SolverScope() {
    try {
      s_.pop();
    } catch (const z3::exception&) {
    }
  }
  SolverScope(const SolverScope&) = delete;
  SolverScope& operator=(const SolverScope&) = delete;

 private:
  z3::solver& s_;
};

// The solver of one solve: the kept one inside a push/pop, or, for an encoding of more than
// kOwnSolverVariables variables, one of its own. The kept solver saves Z3's set-up on small
// encodings, but inside push/pop large ones run slower (docs/design.md, "Measured choices").
class SolverFor {
 public:
  SolverFor(z3::solver& kept, std::size_t variables) : kept_(kept) {
    if (variables > kOwnSolverVariables)
      own_.emplace(boolean_solver(kept.ctx()));
    else
      scope_.emplace(kept);
  }
  z3::solver& get() { return own_ ? *own_ : kept_; }

 private:
  z3::solver& kept_;
  std::optional<z3::solver> own_;
  std::optional<SolverScope> scope_;
};

}  // namespace cbt
