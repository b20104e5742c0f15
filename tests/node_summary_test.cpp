// The node summaries: each node as a set of (requirement, effect) pairs, and liveness.
#include <gtest/gtest.h>

#include "core/internal.hpp"
#include "core/node_summary.hpp"
#include "tests/support.hpp"

namespace cbt {
namespace {

using test::summarized;
using test::lit_named;
using test::model_of;

TEST(NodeSummary, ALaterConditionSeesAnEarlierEffect) {
  Model m = model_of(R"({"actions": {"Open": {"post": ["door"]}},
    "tree": {"type": "sequence", "children": [{"type": "action", "action": "Open"},
                                              {"type": "condition", "condition": "door"}]}})");
  EXPECT_EQ(summarized(m), (std::vector<Cube>{{}}));
}

TEST(NodeSummary, AReadThatContradictsAnEarlierCheckCannotRun) {
  Model m = model_of(R"({"actions": {"Go": {"pre": ["door"]}},
    "tree": {"type": "sequence", "children": [{"type": "condition", "condition": "!door"},
                                              {"type": "action", "action": "Go"}]}})");
  EXPECT_EQ(summarized(m), (std::vector<Cube>{}));
}

TEST(NodeSummary, AFallbackIsTheUnionOfItsChildren) {
  Model m = model_of(R"({"tree": {"type": "fallback", "children": [{"type": "condition", "condition": "a"},
                                                               {"type": "condition", "condition": "b"}]}})");
  EXPECT_EQ(summarized(m), (std::vector<Cube>{{lit_named(m, "a")}, {lit_named(m, "b")}}));
}

TEST(NodeSummary, TheGoalIsReadAfterTheRoot) {
  Model m = model_of(R"({"conditions": ["g", "h"], "actions": {"Set": {"post": ["g"]}},
    "tree": {"type": "action", "action": "Set"}, "goal": ["g", "h"]})");
  EXPECT_EQ(summarized(m), (std::vector<Cube>{{lit_named(m, "h")}}));
}

TEST(NodeSummary, LivenessHoldsWhatLaterSiblingsAndTheGoalRead) {
  Model m = model_of(R"({"conditions": ["x", "y", "g"], "actions": {"A": {"post": ["x", "y"]}},
    "tree": {"type": "sequence", "children": [{"type": "action", "action": "A"},
                                              {"type": "condition", "condition": "x"}]}, "goal": ["g"]})");
  const SummaryVariables vars(m);
  const std::vector<Word> live = live_out(m, vars);
  const std::size_t w = vars.words();
  auto is_live = [&](NodeId id, const char* c) { return has_bit(&live[id * w], vars.bit(lit_named(m, c).cond)); };
  EXPECT_TRUE(is_live(1, "x"));   // the condition after A reads x
  EXPECT_FALSE(is_live(1, "y"));  // nobody reads y: A's write of y is left out of its summary
  EXPECT_TRUE(is_live(1, "g"));
  EXPECT_FALSE(is_live(2, "x"));
  EXPECT_TRUE(is_live(2, "g"));
}

}  // namespace
}  // namespace cbt
