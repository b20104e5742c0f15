#include "core/engines/circuit_sat.hpp"

#include <cadical.hpp>

namespace cbt {
namespace {

// Stops a search once the deadline passes (CaDiCaL asks between its steps).
class DeadlineTerminator : public CaDiCaL::Terminator {
 public:
  explicit DeadlineTerminator(const Deadline& d) : deadline_(d) {}
  bool terminate() override { return deadline_.expired(); }

 private:
  const Deadline& deadline_;
};

}  // namespace

CircuitSat::CircuitSat(const CircuitGates& c) : solver_(std::make_unique<CaDiCaL::Solver>()) {
  using Op = CircuitGates::Op;
  std::vector<int> lit(c.gates.size(), 0);  // by gate: its literal
  int vars = 0;
  auto clause = [&](std::initializer_list<int> ls) {
    for (int l : ls) solver_->add(l);
    solver_->add(0);
  };
  for (std::size_t g = 0; g < c.gates.size(); ++g) {
    const CircuitGates::Gate& gate = c.gates[g];
    const std::uint32_t* a = c.arguments(gate);
    if (gate.op == Op::negation) {
      lit[g] = -lit[a[0]];
      continue;
    }
    const int v = lit[g] = ++vars;
    switch (gate.op) {
      case Op::input:
      case Op::negation: break;
      case Op::constant_false: clause({-v}); break;
      case Op::constant_true: clause({v}); break;
      case Op::conjunction:
      case Op::disjunction: {
        // and: v -> each argument, all of them -> v; or: the same on the negations
        const int sign = gate.op == Op::conjunction ? 1 : -1;
        for (std::uint32_t k = 0; k < gate.count; ++k) clause({-sign * v, sign * lit[a[k]]});
        solver_->add(sign * v);
        for (std::uint32_t k = 0; k < gate.count; ++k) solver_->add(-sign * lit[a[k]]);
        solver_->add(0);
        break;
      }
      case Op::ite: {
        const int i = lit[a[0]], t = lit[a[1]], f = lit[a[2]];
        clause({-i, -t, v});
        clause({-i, t, -v});
        clause({i, -f, v});
        clause({i, f, -v});
        clause({-t, -f, v});  // implied, but they let propagation see it without the condition
        clause({t, f, -v});
        break;
      }
    }
  }
  for (std::uint32_t g : c.initial) initial_.push_back(lit[g]);
  for (std::uint32_t g : c.choices) choices_.push_back(lit[g]);
  target_ = lit[c.target];
  // What is assumed and blocked is never eliminated: else each check would restore the
  // clauses of an eliminated variable it assumes.
  for (const std::vector<int>* frozen : {&initial_, &choices_})
    for (int l : *frozen) solver_->freeze(l);
  solver_->freeze(target_);
}

CircuitSat::~CircuitSat() = default;

void CircuitSat::rule_out(const Cube& cube) {
  std::vector<int> clause;
  for (Lit l : cube) clause.push_back(-literal(l));
  add_clause(clause);
}

void CircuitSat::add_clause(const std::vector<int>& literals) {
  for (int l : literals) solver_->add(l);
  solver_->add(0);
}

bool CircuitSat::solve(const std::vector<int>& assumptions, const Deadline& deadline) {
  deadline.throw_if_expired();
  for (int l : assumptions) solver_->assume(l);
  DeadlineTerminator stop(deadline);
  solver_->connect_terminator(&stop);
  const int result = solver_->solve();
  solver_->disconnect_terminator();
  if (result == 10) return true;
  if (result == 20) return false;
  throw TimeoutError();
}

bool CircuitSat::value(int literal) const { return solver_->val(literal) > 0; }
bool CircuitSat::failed(int literal) const { return solver_->failed(literal); }

}  // namespace cbt
