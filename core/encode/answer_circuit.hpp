// The execution circuit as an answer: R as a Circuit (core/model/requirements.hpp) over the
// conditions, for a tree whose DNF of R would pass max_cubes. The circuit of the tick
// (CircuitGates) holds every intermediate value of the tick; the answer keeps the target's
// cone only, with constants folded, if-then-else written as and/or, double negations and
// duplicate arguments dropped, a conjunction holding x and !x false (a disjunction true), and
// equal nodes shared (structural hashing). Simplified, not minimal: its size is about the
// tree's, whatever the size of R's DNF.
#pragma once

#include <vector>

#include "core/encode/circuit_values.hpp"
#include "core/model/requirements.hpp"

namespace cbt {

// Requires: the circuit has no choices (nominal outcomes). R = the target, over every condition.
Circuit answer_circuit(const CircuitGates& gates);

// The gates of a circuit over `conditions` conditions, the answer's own form of it, for
// CircuitValues and CircuitSat.
CircuitGates gates_of(const Circuit& circuit, std::size_t conditions);

// The circuit's value under a full assignment of the conditions (by CondId).
bool evaluate(const Circuit& circuit, const std::vector<bool>& state);

}  // namespace cbt
