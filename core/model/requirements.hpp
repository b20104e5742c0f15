// What a solve returns: the initial requirements R as an irredundant prime DNF and a factored
// formula, plus statistics. Plain values; api/ renders them with the model's names.
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/model/model.hpp"
#include "core/model/options.hpp"

namespace cbt {

// A propositional formula over the time-0 conditions.
struct Formula {
  enum class Kind { constant, literal, conjunction, disjunction };
  Kind kind = Kind::constant;
  bool value = false;             // for constant
  Lit lit;                        // for literal
  std::vector<Formula> children;  // for conjunction and disjunction, at least two
  friend bool operator==(const Formula&, const Formula&) = default;
};

// R as a shared DAG over the conditions: the answer's form when its DNF would pass max_cubes
// (core/encode/answer_circuit.hpp). Each node's arguments come before it; the last is R.
struct Circuit {
  enum class Op : std::uint8_t { var, constant_false, constant_true, negation, conjunction, disjunction };
  struct Node {
    Op op = Op::constant_false;
    CondId var = 0;                   // for var
    std::vector<std::uint32_t> args;  // for negation (one), conjunction and disjunction (at least two)
    friend bool operator==(const Node&, const Node&) = default;
  };
  std::vector<Node> nodes;
};

// R up to the model's assumption: where it holds, the answer is R; elsewhere (don't-cares) it
// is whatever makes the cover simplest. Without an assumption, R itself. When R's DNF would
// pass max_cubes and R has a circuit (solve.cpp), `circuit` is R exactly and dnf and formula
// are empty.
struct Requirements {
  std::vector<Cube> dnf;     // prime implicants of R | DC, none covered by the others and DC; {} is false, {{}} true
  Formula formula;           // equivalent to dnf
  bool satisfiable = false;  // some allowed state is in R
  bool valid = false;        // every allowed state is
  std::optional<Circuit> circuit;  // R itself, in place of the DNF that would pass max_cubes
};

// The path a solve took to R (the engine is what was asked; this is what ran): the per-node
// summaries and the backward walk (no solver), allsat's blocking loop, qe, or the runs of the
// execution semantics themselves, one per decision (for trees whose nodes return RUNNING
// where one_tick_exact() does not hold, which the circuit does not model).
enum class Path { none, summaries, enumeration, elimination, runs };
std::string_view to_string(Path p);

// What a running solve has done so far, for another thread to read while it works: the command
// line's progress line and the service's metrics (a Workspace holds one). The solve writes it
// through Stats::progress; each field is read on its own, so a reader may see a path with the
// previous path's cubes for a moment.
struct Progress {
  std::atomic<Path> path{Path::none};
  std::atomic<std::uint64_t> cubes{0};  // cubes the engine running now has found (primes, from an enumeration)
  void reset() {
    path.store(Path::none, std::memory_order_relaxed);
    cubes.store(0, std::memory_order_relaxed);
  }
};

// Counters of one solve, sent as "stats" and reused by bench/.
struct Stats {
  Path path = Path::none;  // sent as "method"; set by take_path()
  double time_ms = 0;
  std::uint64_t solver_checks = 0;  // Z3 check-sat calls and tactic applications of the engine
  std::uint64_t cover_checks = 0;   // "is this cube covered?" questions of the minimizer
  std::uint64_t cubes_found = 0;    // cubes the engine produced
  std::uint64_t cubes_final = 0;    // cubes after prime expansion and redundancy removal
  std::uint64_t encoding_variables = 0;
  std::uint64_t encoding_assertions = 0;
  std::uint64_t summary_pairs = 0;  // most pairs one reduced set of the summaries held, kept or given up (0: not tried)
  std::uint32_t most_failures = 0;  // robust, possible: the most failures of one combination the runs met
  Progress* progress = nullptr;     // where path and cubes are published while the solve runs; null: nobody asks
};

// The solve goes on by path `p` (published).
inline void take_path(Stats& s, Path p) {
  s.path = p;
  if (s.progress) s.progress->path.store(p, std::memory_order_relaxed);
}
// The engine running now has found `n` cubes (published; not a field of Stats, which counts the
// solve's cubes once, in cubes_found).
inline void found_cubes(Stats& s, std::uint64_t n) {
  if (s.progress) s.progress->cubes.store(n, std::memory_order_relaxed);
}

// unsatisfiable_assumption: no state satisfies Model::assume, so nothing is asked.
enum class Status { solved, timeout, too_large, unsatisfiable_assumption };

struct Result {
  Status status = Status::solved;
  Requirements requirements;  // meaningful only when solved
  // Under the robust outcomes, when solved: the states of nominal R outside R (up to the
  // don't-cares, as R), from which some combination of outcomes fails.
  std::optional<Requirements> fragile;
  Stats stats;
  std::uint32_t horizon = 0;
  std::string message;  // why, when not solved
};

}  // namespace cbt
