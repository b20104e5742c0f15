// The map of core/: everything api/ and server/ may call, grouped by the file that implements it.
// Data flows model -> check -> schedule -> encode -> engine -> minimize -> formula.
#pragma once

#include <string>
#include <vector>

#include "core/check.hpp"         // check(): assumptions 3-5, structural rules
#include "core/model.hpp"         // Model, Node, Action, Lit, Cube
#include "core/options.hpp"       // Options, Engine, Semantics
#include "core/plans.hpp"         // node_lengths(), schedule(): timing of Algorithm 1
#include "core/requirements.hpp"  // Requirements, Formula, Stats, Result

namespace cbt {

// solve.cpp: the one entry point. Requires: check(model) is empty.
// Returns solved with R, or timeout / too_large with a message; never a partial answer.
Result solve(const Model& model, const Options& options);

// The paper form bigger than this (in variables plus literal occurrences) is refused by the qe
// engine and by encode_smtlib(): it is quadratic in the tree, and qe case-splits anyway.
inline constexpr std::uint64_t kMaxPaperSize = 20'000'000;

// solve.cpp: the paper form of the encoding as SMT-LIB2. Requires: check(model) is empty.
// Not ok (with a message) when the paper form would exceed kMaxPaperSize.
struct SmtlibResult { bool ok; std::string script; std::string message; };
SmtlibResult encode_smtlib(const Model& model);

// formula.cpp: a factored formula equivalent to an irredundant DNF.
Formula factor(const std::vector<Cube>& dnf);

// formula.cpp: the value of a formula / DNF under a full assignment of the conditions.
bool evaluate(const Formula& f, const std::vector<bool>& state);
bool evaluate(const std::vector<Cube>& dnf, const std::vector<bool>& state);

}  // namespace cbt
