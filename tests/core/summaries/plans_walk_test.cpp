// The backward walk of the plans semantics (core/summaries/plans_walk.cpp), which takes over above a node
// whose summary outgrew the limit.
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

// sequence(F1..F4, fallback(x1..x4)) with Fi = fallback(SetX_i, SetY_i): the sequence's
// summary has 2^4 pairs (every choice of writes is read later), past a limit of 4, so the
// walk carries {x1}..{x4} back from the last child; through F4 one alternative writes x4,
// which leaves nothing to require: R is true.
Model writes_then_reads(int k) {
  std::string actions, fallbacks, reads;
  for (int i = 1; i <= k; ++i) {
    const std::string n = std::to_string(i);
    actions += (i > 1 ? "," : "") + std::string(R"("SetX)") + n + R"(": {"post": ["x)" + n + R"("]}, "SetY)" + n +
               R"(": {"post": ["y)" + n + R"("]})";
    fallbacks += R"({"type": "fallback", "children": [{"type": "action", "action": "SetX)" + n +
                 R"("}, {"type": "action", "action": "SetY)" + n + R"("}]},)";
    reads += (i > 1 ? "," : "") + std::string(R"({"type": "condition", "condition": "x)") + n + R"("})";
  }
  return model_of(R"({"actions": {)" + actions + R"(}, "tree": {"type": "sequence", "children": [)" + fallbacks +
                  R"({"type": "fallback", "children": [)" + reads + "]}]}}");
}

TEST(Walk, TakesOverAboveANodeWhoseSummaryPassedTheLimit) {
  const Model m = writes_then_reads(4);
  Deadline deadline{test::kTestBudget};
  Stats stats;
  const SummaryVariables vars(m);
  const std::vector<Word> live = live_out(m, vars);
  PairAlgebra small(vars.words(), deadline, stats);
  small.set_limit(4);
  auto summaries = summarize_nodes(m, vars, live, small);
  ASSERT_TRUE(summaries);
  EXPECT_FALSE((*summaries)[0]);  // the root got none: the walk needs its children
  EXPECT_TRUE((*summaries)[1]);
  PairAlgebra large(vars.words(), deadline, stats);
  large.set_limit(100);
  auto whole = summarize_nodes(m, vars, live, large);
  ASSERT_TRUE(whole);
  EXPECT_TRUE((*whole)[0]);
  EXPECT_EQ(summarized(m, 4), (std::vector<Cube>{{}}));
  EXPECT_EQ(summarized(m, 100), (std::vector<Cube>{{}}));
}

TEST(Walk, GivesUpWhenARequirementSetPassesTheLimit) {
  const Model m = parse_ok(test::fallback_chain_document(4)).model;  // R has 16 cubes
  EXPECT_FALSE(summarized(m, 8));
  ASSERT_TRUE(summarized(m, 16));
  EXPECT_EQ(summarized(m, 16)->size(), 16u);
}

// Under the execution semantics, the answer of solve() on `m` agrees with the tick on random
// full states (an independent check: tick_from() is neither engine).
}  // namespace
}  // namespace cbt
