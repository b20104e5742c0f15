// The allsat engine under the execution semantics (core/engines/allsat_execution.cpp) on its
// own: every cube it blocks is a prime implicant of R_exec (brute force over every initial
// state), together they are R_exec, and the enumeration stopped after every step and gone on
// is the enumeration in one go.
#include "bench/generators.hpp"
#include "core/internal.hpp"
#include "tests/support.hpp"

namespace cbt::test {
namespace {

// The enumeration shrinks each run it finds to a prime of R_exec before blocking it, asking the
// solver only about the literals that no failing tick shows are needed: every cube it returns
// (before the minimizer) is still an implicant, and prime.
TEST(AllsatExecution, EveryCubeTheEnumerationBlocksIsAPrimeImplicant) {
  std::size_t cubes = 0;
  for (std::uint32_t i = 0; i < 300; ++i) {
    const Model m = under_v3(larger_execution_tree(i));
    const Model form = circuit_form(m);
    const std::vector<bool> truth = simulate_ticks(m);
    auto leaves_r = [&](const Cube& q) {
      for (std::uint64_t s = 0; s < truth.size(); ++s)
        if (!truth[s] && evaluate({q}, state_of(s, m.conditions.size()))) return true;
      return false;
    };
    z3::context ctx;
    Deadline deadline{kTestBudget};
    Stats stats;
    for (const Cube& q : enumerate_allsat_execution(ctx, form, deadline, 10'000, stats)) {
      ++cubes;
      ASSERT_FALSE(leaves_r(q)) << "tree " << i << ": a cube holds a state that fails";
      for (std::size_t k = 0; k < q.size(); ++k) {
        Cube rest = q;
        rest.erase(rest.begin() + static_cast<std::ptrdiff_t>(k));
        ASSERT_TRUE(leaves_r(rest)) << "tree " << i << ": literal " << k << " of a cube is not needed";
      }
    }
  }
  EXPECT_GT(cubes, 200u);
}

// The enumeration stopped after every step and gone on (as the execution walk's turns run it)
// takes the same steps as in one go: the same primes, in the same order, with the same checks.
// Tree 0 is left out: its 1,016 primes were 40% of the test's time (a minute under
// ThreadSanitizer), and trees 1-39 pause nearly 800 times.
TEST(AllsatExecution, TheEnumerationInStepsIsTheEnumerationInOneGo) {
  std::size_t paused = 0;
  for (std::uint32_t i = 1; i < 40; ++i) {
    const Model m = bench::random_tree(i, bench::load_params(300, 32));
    Deadline deadline{kTestBudget};
    z3::context whole_ctx;
    Stats whole_stats;
    const std::vector<Cube> whole = enumerate_allsat_execution(whole_ctx, m, deadline, 10'000, whole_stats);
    z3::context ctx;
    Stats stats;
    ExecutionEnumeration steps(ctx, m, deadline, 10'000, stats);
    while (!steps.run(1)) ++paused;
    ASSERT_TRUE(steps.complete());
    EXPECT_EQ(steps.take(), whole) << "tree " << i;
    EXPECT_EQ(stats.solver_checks, whole_stats.solver_checks) << "tree " << i;
  }
  EXPECT_GT(paused, 300u);
}

// Their disjunction is R_exec on random trees with decorators, thresholds and if_then_else.
TEST(AllsatExecution, TheCubesTogetherAreRExec) {
  for (std::uint32_t i = 0; i < 60; ++i) {
    const Model m = under_v3(larger_execution_tree(i));
    const Model form = circuit_form(m);
    const std::vector<bool> truth = simulate_ticks(m);
    z3::context ctx;
    Deadline deadline{kTestBudget};
    Stats stats;
    const std::vector<Cube> cubes = enumerate_allsat_execution(ctx, form, deadline, 10'000, stats);
    for (std::uint64_t s = 0; s < truth.size(); ++s)
      ASSERT_EQ(evaluate(cubes, state_of(s, m.conditions.size())), truth[s]) << "tree " << i << ", state " << s;
  }
}

// Past max_cubes primes the enumeration stops with TooLargeError, whether in one go or in steps.
TEST(AllsatExecution, PastMaxCubesItStops) {
  const Model m = model_of(fallback_chain_document(6, R"({"semantics": "execution"})"));  // 64 primes
  z3::context ctx;
  Deadline deadline{kTestBudget};
  Stats stats;
  EXPECT_THROW(enumerate_allsat_execution(ctx, m, deadline, 10, stats), TooLargeError);
  ExecutionEnumeration steps(ctx, m, deadline, 10, stats);
  EXPECT_THROW(while (!steps.run(1)){}, TooLargeError);
}

}  // namespace
}  // namespace cbt::test
