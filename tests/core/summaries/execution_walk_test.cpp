// The backward walk of the execution semantics (core/summaries/execution_walk.cpp) and its turns
// with the enumeration (core/summaries/summarize.cpp).
#include <gtest/gtest.h>

#include <cstdint>
#include <random>

#include "bench/generators.hpp"
#include "core/internal.hpp"
#include "core/semantics/tick.hpp"
#include "core/summaries/liveness.hpp"
#include "core/summaries/plans_summary.hpp"
#include "tests/support.hpp"

namespace cbt {
namespace {

using test::model_of;
using test::parse_ok;
using test::summarized;
void expect_agrees_with_ticks(const Model& m, const Result& res) {
  std::mt19937_64 rng(7);
  std::vector<bool> state(m.conditions.size());
  for (int i = 0; i < 3000; ++i) {
    for (std::size_t c = 0; c < state.size(); ++c) state[c] = rng() & 1;
    ASSERT_EQ(evaluate(res.requirements.dnf, state), tick_from(m, state).success) << "sample " << i;
  }
}

// `summary_limit` 0: by enumeration alone. Seed 46's walk to 32,768 rows takes 0.8 s in
// Release, 15 s under ASan and about a minute in TSan's Debug build while other tests run
// beside it, within kTestBudget in each.
Result solved_under_execution(const Model& m, std::size_t summary_limit = Options{}.summary_limit) {
  Options o;
  o.semantics = Semantics::execution;
  o.timeout_ms = test::kTestBudget.count();
  o.summary_limit = summary_limit;
  Workspace workspace;
  return solve(m, o, workspace);
}

// cbtreq_gen random 1000 64 5: no state's tick succeeds, which the walk alone learns only after
// its sets have grown to thousands of rows (0.3 s, against 0.06 s with the check, in a Release
// build); once it has worked about as long as one solver check takes, the enumeration's first
// turn makes that check, which answers.
TEST(ExecutionWalk, AnEmptyAnswerComesFromOneSolverCheckOnceTheWalkHasWorkedAsLong) {
  const Model m = bench::random_tree(5, bench::load_params(1000, 64));
  const Result res = solved_under_execution(m);
  ASSERT_EQ(res.status, Status::solved) << res.message;
  EXPECT_TRUE(res.requirements.dnf.empty());
  EXPECT_EQ(res.stats.path, Path::enumeration);
  EXPECT_EQ(res.stats.solver_checks, 1u);
  EXPECT_GT(res.stats.summary_pairs, 256u);  // the walk had grown before the check
  const Result enumerated = solved_under_execution(m, 0);
  ASSERT_EQ(enumerated.status, Status::solved) << enumerated.message;
  EXPECT_TRUE(enumerated.requirements.dnf.empty());
  expect_agrees_with_ticks(m, res);
}

// Solves cbtreq_gen random 1000 64 `seed` under execution and expects the walk to give a
// non-empty answer that agrees with the tick.
Result expect_walked(std::uint32_t seed) {
  const Model m = bench::random_tree(seed, bench::load_params(1000, 64));
  Result res = solved_under_execution(m);
  EXPECT_EQ(res.status, Status::solved) << res.message;
  EXPECT_EQ(res.stats.path, Path::summaries);
  EXPECT_FALSE(res.requirements.dnf.empty());
  expect_agrees_with_ticks(m, res);
  return res;
}

// Seed 89: the walk ends (798 primes, 0.2 s in a Release build) while the enumeration, which
// would take about 1 s, has had its first turns; the walk's answer stands.
TEST(ExecutionWalk, AWalkThatEndsFirstAnswersAfterTheEnumerationsTurns) {
  EXPECT_GT(expect_walked(89).stats.solver_checks, 1u);
}

// Seed 4: a walk that ends before it has worked as long as one check would take gives the
// enumeration no turn.
TEST(ExecutionWalk, AShortWalkMakesNoSolverCheck) { EXPECT_EQ(expect_walked(4).stats.solver_checks, 0u); }

// Seed 52: R_exec is one prime, which the enumeration finds in its first turns (0.05 s in a
// Release build), while the walk alone grew past 32,768 rows for 2-3 s before it gave up. The
// walk stops there, well below its limit, and the same document gives the same answer by the
// same steps again.
TEST(ExecutionWalk, TheEnumerationAnswersWhileTheWalkGoesOn) {
  const Model m = bench::random_tree(52, bench::load_params(1000, 64));
  const Result res = solved_under_execution(m);
  ASSERT_EQ(res.status, Status::solved) << res.message;
  EXPECT_EQ(res.stats.path, Path::enumeration);
  EXPECT_GT(res.stats.summary_pairs, 256u);
  EXPECT_LT(res.stats.summary_pairs, 32'768u);
  EXPECT_EQ(res.requirements.dnf.size(), 1u);
  expect_agrees_with_ticks(m, res);
  const Result again = solved_under_execution(m);
  EXPECT_EQ(again.requirements.dnf, res.requirements.dnf);
  EXPECT_EQ(again.stats.solver_checks, res.stats.solver_checks);
}

// Seed 46 under a summary_limit of 4,000: the walk gives up after the enumeration has had 8
// turns, and the enumeration goes on from where it stopped: the same checks and the same
// answer (72 primes) as the enumeration alone, not a second start.
TEST(ExecutionWalk, AfterTheWalkGivesUpTheEnumerationGoesOnWhereItStopped) {
  const Model m = bench::random_tree(46, bench::load_params(1000, 64));
  const Result res = solved_under_execution(m, 4'000);
  ASSERT_EQ(res.status, Status::solved) << res.message;
  EXPECT_EQ(res.stats.path, Path::enumeration);
  EXPECT_GT(res.stats.summary_pairs, 4'000u);  // the walk gave up
  const Result alone = solved_under_execution(m, 0);
  ASSERT_EQ(alone.status, Status::solved) << alone.message;
  EXPECT_EQ(res.stats.solver_checks, alone.stats.solver_checks);
  EXPECT_EQ(res.requirements.dnf, alone.requirements.dnf);
  EXPECT_EQ(res.requirements.dnf.size(), 72u);
  expect_agrees_with_ticks(m, res);
}

// Seed 46's walk alone (no enumeration taking turns) gives up under the default limit of
// 65,536 rows: the execution walk's own is 32,768 (it used to answer at 43,930 rows after 4.1 s
// in a Release build).
TEST(ExecutionWalk, GivesUpPast32768Rows) {
  const Model m = bench::random_tree(46, bench::load_params(1000, 64));
  const Deadline deadline{test::kTestBudget};
  Stats stats;
  EXPECT_FALSE(summarize(m, Semantics::execution, deadline, Options{}.summary_limit, stats, nullptr));
  EXPECT_GT(stats.summary_pairs, 256u);  // the walk had grown before it gave up
}

// A random tree of 14 nodes over 6 conditions whose walk ends in 7 cubes where R_exec has 2
// primes: under max_cubes 2 the enumeration answers instead of a 422.
TEST(ExecutionWalk, AWalkPastMaxCubesLeavesTheAnswerToTheEnumeration) {
  bench::RandomParams p;
  p.conditions = 6;
  p.actions = 5;
  p.nodes = 14;
  p.decorator_share = 0.2;
  const Model m = bench::random_tree(175, p);
  Options o;
  o.semantics = Semantics::execution;
  Workspace workspace;
  const Result walked = solve(m, o, workspace);
  ASSERT_EQ(walked.status, Status::solved) << walked.message;
  ASSERT_EQ(walked.stats.path, Path::summaries);
  ASSERT_EQ(walked.stats.cubes_found, 7u);
  o.max_cubes = 2;
  const Result res = solve(m, o, workspace);
  ASSERT_EQ(res.status, Status::solved) << res.message;
  EXPECT_EQ(res.stats.path, Path::enumeration);
  EXPECT_EQ(res.stats.cubes_found, 2u);
  EXPECT_EQ(res.requirements.dnf, walked.requirements.dnf);
  o.max_cubes = 1;  // past it, R's circuit
  const Result circuit = solve(m, o, workspace);
  ASSERT_EQ(circuit.status, Status::solved);
  EXPECT_TRUE(circuit.requirements.circuit);
  EXPECT_TRUE(circuit.requirements.dnf.empty());
}

}  // namespace
}  // namespace cbt
