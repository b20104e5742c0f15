// Every constant of core/ that trades time or memory for completeness or speed, in one table
// (CaDiCaL's options.hpp is the model): its value and what it bounds. Why each has its value,
// with the measurements that chose it: docs/design.md, "Tuning constants".
#pragma once

#include <cstddef>
#include <cstdint>

namespace cbt {

// A table, aligned by hand:
// clang-format off
// Z3 and the kept workspace (core.hpp, engines/solver_for.hpp, solve.cpp)
inline constexpr unsigned kOwnSolverVariables = 1'000;  // encodings past this many variables get a solver of their own
inline constexpr unsigned kRenewAfter = 256;             // solves before a kept workspace is replaced
inline constexpr std::uint64_t kRenewVariables = 50'000;  // encoding variables before it is replaced

// Sizes refused up front (core.hpp)
inline constexpr std::uint64_t kMaxPaperSize = 20'000'000;  // the paper form's size (qe, SMT-LIB): variables + literals
inline constexpr std::uint64_t kMaxEncodeSize = 400'000;    // the same for /encode, which does not look at the clock

// The summaries and the walks (core/summaries/)
inline constexpr std::size_t kMaxLivenessWords = 4'000'000;  // liveness bit words; past them no summaries are tried
inline constexpr std::size_t kNodeLimit = 4096;              // pairs of a node's summary (plans) before the walk takes over
inline constexpr std::size_t kExecutionNodeLimit = 256;      // the same under the execution semantics
inline constexpr std::size_t kExecutionWalkLimit = 32'768;   // rows of the execution walk's sets before it gives up
inline constexpr std::size_t kMaxHeldSummaryBytes = std::size_t(256) << 20;  // summaries kept at once
inline constexpr std::size_t kPrimePast = 512;  // rows of a walk's set past which it is replaced by its prime cover
inline constexpr std::size_t kCheckWords = std::size_t(1) << 14;  // words of pair-algebra work between looks at the clock
inline constexpr std::size_t kRawFactor = 4;   // a set being built may hold this many times its limit before a reduction
inline constexpr std::size_t kMaxSummaryBytes = std::size_t(64) << 20;  // and never more bytes than this
inline constexpr std::size_t kDirectGroup = 16;  // groups of equal effect up to this size are compared pair by pair

// The execution walk's turns with the enumeration (summaries/summarize.cpp, solve.cpp)
inline constexpr std::size_t kCheckSetupWords = 600'000;  // a solver check's cost in walk words: its set-up
inline constexpr std::size_t kCheckWordsPerTerm = 120;    // and its share per term of the execution circuit
inline constexpr std::uint64_t kTurnSteps = 16;           // enumeration steps (checks, primes) per turn

// The enumeration (engines/, encode/execution.hpp)
inline constexpr std::size_t kLetGoAtOnce = 64;     // a cube of more literals is cut by an unsat core before the tree is asked
inline constexpr std::size_t kExecutionTicks = 16;  // ticks from varied states tried before the solver is asked
inline constexpr std::size_t kMostFailing = 1 << 14;  // failing cubes kept to answer states without the solver
inline constexpr unsigned kInlineDepth = 32;          // levels of the execution circuit inlined into one term

// Witnesses and checks (explain/plan_witness.cpp, explain/state_check.cpp)
inline constexpr std::size_t kSearchLeaves = 200'000;  // leaves a plan search visits before it gives up
inline constexpr std::size_t kSearchStates = 256;      // states it keeps per leaf
inline constexpr std::uint64_t kCheckSteps = 1'000'000;  // trace steps of a state check's runs before R is computed instead
inline constexpr std::uint64_t kMostFixNodes = 100'000;  // points of the nearest fixes' search before it stops
inline constexpr std::uint64_t kWidenRuns = 16;  // runs a failing cube's widening ticks per literal (the fixes by runs)

// The runs path (solve.cpp)
inline constexpr std::size_t kMostRunCubes = 1 << 18;  // successful runs kept before the answer is refused as too large
inline constexpr std::size_t kMostOutcomeRuns = 1 << 20;  // runs over the combinations of outcomes (robust, possible)

// The one-tick form of Nav2's RecoveryNode and RoundRobin (semantics/tick.cpp)
inline constexpr std::size_t kMostOneTickNodes = 1 << 20;  // nodes of the form before the runs path answers instead

// clang-format on

}  // namespace cbt
