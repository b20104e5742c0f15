// The qe engine (core/engines/qe.cpp) on its own: Z3's quantifier elimination over the paper
// form and over the execution circuit gives cubes whose disjunction is R, or R_exec (brute force
// over every initial state); past max_cubes it stops with TooLargeError.
#include "core/internal.hpp"
#include "tests/support.hpp"

namespace cbt::test {
namespace {

std::vector<Cube> eliminated(const Model& m, Semantics semantics, std::uint64_t max_cubes = 10'000) {
  z3::context ctx;
  Deadline deadline{kTestBudget};
  Stats stats;
  return semantics == Semantics::execution ? eliminate_qe_execution(ctx, m, deadline, max_cubes, stats)
                                           : eliminate_qe(ctx, m, deadline, max_cubes, stats);
}

void expect_truth(const Model& m, const std::vector<Cube>& cubes, const std::vector<bool>& truth,
                  const std::string& what) {
  for (std::uint64_t s = 0; s < truth.size(); ++s)
    ASSERT_EQ(evaluate(cubes, state_of(s, m.conditions.size())), truth[s]) << what << ", state " << s;
}

TEST(Qe, ThePaperFormEliminatesToR) {
  for (std::uint32_t i = 0; i < 60; ++i) {
    const Model m = small_random_tree(6100, i, 12);
    expect_truth(m, eliminated(m, Semantics::plans), simulate(m), "tree " + std::to_string(i));
  }
}

TEST(Qe, TheExecutionCircuitEliminatesToRExec) {
  for (std::uint32_t i = 0; i < 40; ++i) {
    const Model m = under_v3(larger_execution_tree(i));
    expect_truth(m, eliminated(circuit_form(m), Semantics::execution), simulate_ticks(m), "tree " + std::to_string(i));
  }
}

TEST(Qe, PastMaxCubesItStops) {
  const Model m = model_of(fallback_chain_document(6));  // R has 64 prime cubes
  EXPECT_THROW(eliminated(m, Semantics::plans, 10), TooLargeError);
}

}  // namespace
}  // namespace cbt::test
