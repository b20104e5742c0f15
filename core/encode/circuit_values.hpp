// The execution circuit (core/encode/execution.hpp) evaluated without a solver, over three
// values: states and a choice of outcomes in, the target out. With every condition known the
// value is the tick's under those choices; with some unknown, true says that every state of
// the cube reaches the target under them (ternary simulation: unknown may be pessimistic,
// never wrong). The enumeration of the outcomes' forms asks it for the tests a tick answers
// under the nominal outcomes, since a tick takes no choices.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "core/encode/execution.hpp"

namespace cbt {

// The circuit as gates in the order of evaluation (arguments first), read from the encoding's
// terms: what CircuitValues evaluates and the SAT solver's clauses are written from
// (core/engines/circuit_sat.hpp).
struct CircuitGates {
  enum class Op : std::uint8_t { input, constant_false, constant_true, negation, conjunction, disjunction, ite };
  struct Gate {
    Op op;
    std::uint32_t first = 0, count = 0;  // its arguments in args
  };
  // Throws std::logic_error on an operator the circuit does not build.
  explicit CircuitGates(const ExecutionEncoding& e);
  CircuitGates() = default;  // no gates: for a circuit built otherwise (core/encode/answer_circuit.hpp)
  const std::uint32_t* arguments(const Gate& g) const { return args.data() + g.first; }
  std::uint32_t add(Op op, const std::vector<std::uint32_t>& arguments = {});  // a gate at the end

  std::vector<Gate> gates;
  std::vector<std::uint32_t> args;
  std::vector<std::uint32_t> initial, choices;  // the input gate of each condition and choice
  std::uint32_t target = 0;

 private:
  std::uint32_t gate_of(const z3::expr& term);
  std::unordered_map<unsigned, std::uint32_t> gate_;  // by AST id: the inputs', the defined variables', each term's
};

// Values of 64 states at once, lane i of each word the i-th state's, in two rails: `one` the
// lanes where a value is true, `zero` where it is false, neither where it is unknown.
struct Lanes {
  std::uint64_t one = 0, zero = 0;
};

class CircuitValues {
 public:
  explicit CircuitValues(const CircuitGates& circuit) : circuit_(circuit), values_(circuit.gates.size()) {}
  // The target's lanes from `state` (by CondId) under `choices` (by index of the circuit's choices; the
  // same in every lane).
  Lanes target(const std::vector<Lanes>& state, const std::vector<bool>& choices);

 private:
  const CircuitGates& circuit_;  // outlives it
  std::vector<Lanes> values_;
};

}  // namespace cbt
