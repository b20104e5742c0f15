// The execution summaries on their own (core/summaries/execution_summary.cpp), before any walk:
// where the root keeps a summary, its success set covers exactly the start states from which the
// brute-force tick succeeds, and the effect of a pair covering a state gives the goal's
// conditions their values at the tick's end (effects keep only what is read later, and after
// the root that is the goal).
#include "core/summaries/execution_summary.hpp"
#include "core/summaries/liveness.hpp"
#include "tests/support.hpp"

namespace cbt::test {
namespace {

TEST(ExecutionSummary, TheRootsSuccessesAreTheTicksThatSucceedAndTheirEffectsTheGoalsEnd) {
  std::size_t checked = 0;
  for (std::uint32_t i = 0; i < 150; ++i) {
    const Model m = circuit_form(larger_execution_tree(i));
    const SummaryVariables vars(m);
    const std::size_t w = vars.words();
    const std::vector<Word> live = live_out(m, vars, Semantics::execution);
    Deadline deadline{kTestBudget};
    Stats stats;
    PairAlgebra algebra(w, deadline, stats);
    algebra.set_limit(65'536);
    const std::optional<TickSummaries> summary = summarize_ticks(m, vars, live, algebra);
    if (!summary || !(*summary)[0]) continue;
    ++checked;
    const PairSet& success = (*summary)[0]->success;
    for (std::uint64_t s0 = 0; s0 < (std::uint64_t(1) << m.conditions.size()); ++s0) {
      std::uint64_t end = s0;
      const bool succeeds = tick_brute(m, 0, end);
      std::optional<Cube> effect;
      for (std::size_t r = 0; r < success.rows() && !effect; ++r)
        if (success.alive(r) && in(vars.cube_of(success.row(r)), s0)) effect = vars.cube_of(success.row(r) + 2 * w);
      ASSERT_EQ(effect.has_value(), succeeds) << "tree " << i << ", state " << s0;
      if (!effect) continue;
      for (Lit g : m.goal) {
        bool value = (s0 >> g.cond) & 1;
        for (Lit l : *effect)
          if (l.cond == g.cond) value = l.positive;
        ASSERT_EQ(value, bool((end >> g.cond) & 1))
            << "tree " << i << ", state " << s0 << ", goal condition " << g.cond;
      }
    }
  }
  EXPECT_GT(checked, 100u);
}

// An action alone under an inverter: the inverter succeeds where the action fails, one pair for
// each precondition that may be false, and changes nothing then.
TEST(ExecutionSummary, AnInvertedActionSucceedsWhereAPreconditionFails) {
  const Model m = model_of(R"({"actions": {"A": {"pre": ["p", "q"], "post": ["r"]}},
    "tree": {"type": "inverter", "child": {"type": "action", "action": "A"}}, "goal": ["r"],
    "options": {"semantics": "execution"}})");
  const SummaryVariables vars(m);
  Deadline deadline{kTestBudget};
  Stats stats;
  PairAlgebra algebra(vars.words(), deadline, stats);
  algebra.set_limit(64);
  const auto summary = summarize_ticks(m, vars, live_out(m, vars, Semantics::execution), algebra);
  ASSERT_TRUE(summary && (*summary)[0]);
  std::vector<Cube> requirements, effects;
  const PairSet& success = (*summary)[0]->success;
  for (std::size_t r = 0; r < success.rows(); ++r) {
    if (!success.alive(r)) continue;
    requirements.push_back(vars.cube_of(success.row(r)));
    effects.push_back(vars.cube_of(success.row(r) + 2 * vars.words()));
  }
  std::sort(requirements.begin(), requirements.end());
  EXPECT_EQ(requirements, (std::vector<Cube>{{lit_named(m, "p", false)}, {lit_named(m, "q", false)}}));
  EXPECT_EQ(effects, (std::vector<Cube>{{}, {}}));
}

}  // namespace
}  // namespace cbt::test
