// The circuit of the execution semantics (execution.cpp): what the allsat and qe
// engines solve when a document asks for "semantics": "execution".
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <z3++.h>

#include "core/encode/encoding.hpp"
#include "core/model/model.hpp"
#include "core/tuning.hpp"

namespace cbt {

// One tick of a node in the circuit (repeat and retry tick their child several times).
struct NodeTick {
  z3::expr ticked;  // the node is ticked here
  z3::expr result;  // its result, were it ticked
};

struct ExecutionEncoding {
  z3::expr_vector initial;      // the time-0 variable of each condition, by CondId
  z3::expr_vector defined;      // every intermediate variable
  z3::expr_vector definitions;  // defined[i] == its term, one per intermediate variable
  z3::expr target;              // the root's success and the goal in the final state
  // With Model::choices, one free variable per tick of a may_fail action (true: it fails if it
  // may), in the order of the ticks; else empty. The definitions then have one model per
  // initial state and choice.
  z3::expr_vector choices;
  // Only with encode_execution(..., true): every tick of each node, by NodeId; the root's
  // result (else false); each goal literal in the final state.
  std::vector<std::vector<NodeTick>> ticks;
  z3::expr root;
  std::vector<z3::expr> final_goal;
};

// Requires: validate(model, Semantics::execution) is empty. Throws TooLargeError when
// execution_size_estimate() passes kMaxPaperSize.
ExecutionEncoding encode_execution(z3::context& ctx, const Model& model, bool record_ticks = false);

// The circuit with the intermediate variables replaced by their terms (Z3 shares equal terms),
// except where a term would pass kInlineDepth: that variable keeps its definition and its
// term's readers read the variable. Z3's SAT solver checks such a circuit several times
// faster than the definitions, with fewer intermediate variables in its models to rebuild;
// but its simplifier revisits shared terms along every path, so an unbounded depth (a state
// threaded through thousands of nodes) costs it seconds. The enumeration checks the circuit in
// CaDiCaL instead (core/engines/circuit_sat.hpp); this is Z3's best form of it, the baseline
// bench/circuit_sat_bench.cpp measures CaDiCaL against.
struct InlinedCircuit {
  z3::expr_vector definitions;  // the variables kept, each == its (inlined) term
  z3::expr target;              // reads the time-0 variables and the variables kept
};
InlinedCircuit inlined(const ExecutionEncoding& e);

// An upper bound on the circuit's size (variables plus literal occurrences), computed without
// building it, saturating at UINT64_MAX: what encode_smtlib() and the qe engine refuse by.
std::uint64_t execution_size_estimate(const Model& model);

// smtlib.cpp: the circuit as an SMT-LIB2 script; throws as to_smtlib() of the paper form does.
std::string to_smtlib(const ExecutionEncoding& e, const Deadline& deadline, std::size_t max_bytes);

}  // namespace cbt
