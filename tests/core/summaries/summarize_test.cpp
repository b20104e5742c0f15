// summarize() (core/summaries/summarize.cpp), the dispatcher of the summaries: under either
// semantics it answers R exactly or not at all (nullopt past its limit, for the enumeration to
// answer); a `meanwhile` that never answers leaves the walk's answer as it was.
#include "core/internal.hpp"
#include "tests/support.hpp"

namespace cbt::test {
namespace {

std::optional<std::vector<Cube>> summarized_under(const Model& m, Semantics semantics, std::size_t limit,
                                                  const std::function<bool()>& meanwhile = nullptr) {
  Deadline deadline{kTestBudget};
  Stats stats;
  return summarize(m, semantics, deadline, limit, stats, meanwhile);
}

TEST(Summarize, EitherSemanticsAnswersExactly) {
  for (std::uint32_t i = 0; i < 100; ++i) {
    const Model plans = small_random_tree(8100, i, 16);
    const auto r = summarized_under(plans, Semantics::plans, 65'536);
    ASSERT_TRUE(r) << "tree " << i;
    const std::vector<bool> planned = simulate(plans);
    for (std::uint64_t s = 0; s < planned.size(); ++s)
      ASSERT_EQ(evaluate(*r, state_of(s, plans.conditions.size())), bool(planned[s])) << "tree " << i;
    const Model ticks = under_v3(larger_execution_tree(i));
    const auto e = summarized_under(circuit_form(ticks), Semantics::execution, 65'536);
    ASSERT_TRUE(e) << "tree " << i;
    const std::vector<bool> truth = simulate_ticks(ticks);
    for (std::uint64_t s = 0; s < truth.size(); ++s)
      ASSERT_EQ(evaluate(*e, state_of(s, ticks.conditions.size())), bool(truth[s])) << "execution tree " << i;
  }
}

// A chain of 6 fallbacks: R has 64 cubes, past a limit of 8 under both semantics.
TEST(Summarize, PastTheLimitThereIsNoAnswer) {
  const Model m = model_of(fallback_chain_document(6));
  EXPECT_FALSE(summarized_under(m, Semantics::plans, 8));
  EXPECT_FALSE(summarized_under(m, Semantics::execution, 8));
  ASSERT_TRUE(summarized_under(m, Semantics::plans, 64));
  EXPECT_EQ(summarized_under(m, Semantics::plans, 64)->size(), 64u);
}

TEST(Summarize, AMeanwhileThatNeverAnswersChangesNothing) {
  for (std::uint32_t i = 0; i < 40; ++i) {
    const Model m = circuit_form(under_v3(larger_execution_tree(i)));
    int turns = 0;
    const auto with = summarized_under(m, Semantics::execution, 65'536, [&] {
      ++turns;
      return false;
    });
    EXPECT_EQ(with, summarized_under(m, Semantics::execution, 65'536)) << "tree " << i << ", " << turns << " turns";
  }
}

}  // namespace
}  // namespace cbt::test
