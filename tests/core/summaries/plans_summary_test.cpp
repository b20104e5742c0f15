// The plans summaries (core/summaries/plans_summary.cpp): each node as a set of (requirement, effect) pairs.
#include <gtest/gtest.h>

#include "bench/generators.hpp"
#include "core/core.hpp"
#include "core/internal.hpp"
#include "core/summaries/liveness.hpp"
#include "core/summaries/plans_summary.hpp"
#include "tests/support.hpp"

namespace cbt {
namespace {

using test::lit_named;
using test::model_of;
using test::summarized;

TEST(PlansSummary, ALaterConditionSeesAnEarlierEffect) {
  Model m = model_of(R"({"actions": {"Open": {"post": ["door"]}},
    "tree": {"type": "sequence", "children": [{"type": "action", "action": "Open"},
                                              {"type": "condition", "condition": "door"}]}})");
  EXPECT_EQ(summarized(m), (std::vector<Cube>{{}}));
}

TEST(PlansSummary, AReadThatContradictsAnEarlierCheckCannotRun) {
  Model m = model_of(R"({"actions": {"Go": {"pre": ["door"]}},
    "tree": {"type": "sequence", "children": [{"type": "condition", "condition": "!door"},
                                              {"type": "action", "action": "Go"}]}})");
  EXPECT_EQ(summarized(m), (std::vector<Cube>{}));
}

TEST(PlansSummary, AFallbackIsTheUnionOfItsChildren) {
  Model m = model_of(R"({"tree": {"type": "fallback", "children": [{"type": "condition", "condition": "a"},
                                                               {"type": "condition", "condition": "b"}]}})");
  EXPECT_EQ(summarized(m), (std::vector<Cube>{{lit_named(m, "a")}, {lit_named(m, "b")}}));
}

TEST(PlansSummary, TheGoalIsReadAfterTheRoot) {
  Model m = model_of(R"({"conditions": ["g", "h"], "actions": {"Set": {"post": ["g"]}},
    "tree": {"type": "action", "action": "Set"}, "goal": ["g", "h"]})");
  EXPECT_EQ(summarized(m), (std::vector<Cube>{{lit_named(m, "h")}}));
}

}  // namespace
}  // namespace cbt
