// The execution circuit (core/encode/circuit_values.hpp, CircuitGates) as clauses in CaDiCaL, an
// incremental SAT solver: one variable per gate (Tseitin, both directions, so the target may be
// assumed true or false), written once per solve. Checks under assumptions, the model's values,
// and the assumptions in the refutation (CaDiCaL's failed(): the unsat core); blocking clauses
// added between checks stay. Literals are CaDiCaL's: variable v > 0 true, -v false.
#pragma once

#include <memory>
#include <vector>

#include "core/encode/circuit_values.hpp"
#include "core/model/deadline.hpp"
#include "core/model/model.hpp"

namespace CaDiCaL {
class Solver;
}

namespace cbt {

class CircuitSat {
 public:
  explicit CircuitSat(const CircuitGates& circuit);
  ~CircuitSat();
  CircuitSat(const CircuitSat&) = delete;
  CircuitSat& operator=(const CircuitSat&) = delete;

  int literal(Lit l) const { return l.positive ? initial_[l.cond] : -initial_[l.cond]; }  // at time 0
  int choice(std::size_t i) const { return choices_[i]; }
  int target() const { return target_; }

  void add_clause(const std::vector<int>& literals);
  void rule_out(const Cube& cube);  // the clause that no state of the cube (at time 0) satisfies
  // Whether the clauses have a model under `assumptions` (each holds in it); throws TimeoutError
  // once the deadline passes, during the search too.
  bool solve(const std::vector<int>& assumptions, const Deadline& deadline);
  bool value(int literal) const;   // after solve() said true: its value in the model
  bool failed(int literal) const;  // after solve() said false: the assumption is in the refutation

 private:
  std::unique_ptr<CaDiCaL::Solver> solver_;
  std::vector<int> initial_, choices_;  // the variable of each condition at time 0, of each choice
  int target_ = 0;
};

}  // namespace cbt
