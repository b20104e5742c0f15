// What a solve returns: the initial requirements R as an irredundant prime DNF and a factored
// formula, plus statistics. Plain values; api/ renders them with the model's names.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/model.hpp"
#include "core/options.hpp"

namespace cbt {

// A propositional formula over the time-0 conditions.
struct Formula {
  enum class Kind { constant, literal, conjunction, disjunction };
  Kind kind = Kind::constant;
  bool value = false;             // for constant
  Lit lit;                        // for literal
  std::vector<Formula> children;  // for conjunction and disjunction, at least two
};

struct Requirements {
  std::vector<Cube> dnf;  // prime implicants of R, none covered by the others; {} is false, {{}} true
  Formula formula;        // equivalent to dnf
  bool satisfiable = false;
  bool valid = false;
};

// Counters of one solve, sent as "stats" and reused by bench/.
struct Stats {
  // How R was found: "summaries" (per-node summaries, no solver), "enumeration" (allsat's
  // blocking loop), "elimination" (qe).
  std::string method;
  double time_ms = 0;
  std::uint64_t solver_checks = 0;  // Z3 check-sat calls and tactic applications of the engine
  std::uint64_t cover_checks = 0;   // "is this cube covered?" questions of the minimizer
  std::uint64_t cubes_found = 0;    // cubes the engine produced
  std::uint64_t cubes_final = 0;    // cubes after prime expansion and redundancy removal
  std::uint64_t encoding_variables = 0;
  std::uint64_t encoding_assertions = 0;
  std::uint64_t summary_pairs = 0;  // most pairs one reduced set of the summaries held, kept or given up (0: not tried)
};

enum class Status { solved, timeout, too_large };

struct Result {
  Status status = Status::solved;
  Requirements requirements;  // meaningful only when solved
  Stats stats;
  std::uint32_t horizon = 0;
  std::string message;  // why, when not solved
};

}  // namespace cbt
