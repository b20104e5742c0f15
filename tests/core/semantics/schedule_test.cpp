// The schedule: node lengths, start steps, condition checks and the NoOp, as the paper's
// definitions give them (not as Algorithm 1's pseudocode steps them).
#include <gtest/gtest.h>

#include <limits>

#include "core/semantics/schedule.hpp"
#include "tests/support.hpp"

namespace cbt {
namespace {

using test::model_of;

// sequence(fallback(A, sequence(B, C)), D): the fallback has length 2, so D starts at step 2,
// and A, the shorter child, is padded with one NoOp in front: it starts at step 1.
TEST(Schedule, ASequenceChildStartsWhereThePreviousOneEnds) {
  Model m = model_of(R"({"actions": {"A": {}, "B": {}, "C": {}, "D": {}},
    "tree": {"type": "sequence", "children": [
      {"type": "fallback", "children": [{"type": "action", "action": "A"},
        {"type": "sequence", "children": [{"type": "action", "action": "B"}, {"type": "action", "action": "C"}]}]},
      {"type": "action", "action": "D"}]}})");
  // Pre-order: 0 sequence, 1 fallback, 2 A, 3 sequence, 4 B, 5 C, 6 D.
  Schedule s = schedule(m);
  EXPECT_EQ(s.horizon, 3u);
  EXPECT_EQ(s.length, (std::vector<std::uint32_t>{3, 2, 1, 2, 1, 1, 1}));
  EXPECT_EQ(s.start, (std::vector<std::uint32_t>{0, 0, 1, 0, 0, 1, 2}));
  EXPECT_TRUE(s.has_noop);
  EXPECT_EQ(s.noop, s.actions.size() - 1);
  EXPECT_FALSE(s.is_check(s.noop));
  EXPECT_EQ(node_lengths(m), s.length);
}

TEST(Schedule, AParallelTakesOneStepAndItsChildrenStartTogether) {
  Model m = model_of(R"({"actions": {"A": {}, "B": {}, "C": {}},
    "tree": {"type": "sequence", "children": [{"type": "action", "action": "A"},
      {"type": "parallel", "children": [{"type": "action", "action": "B"}, {"type": "action", "action": "C"}]}]}})");
  Schedule s = schedule(m);
  EXPECT_EQ(s.horizon, 2u);
  EXPECT_EQ(s.start, (std::vector<std::uint32_t>{0, 0, 1, 1, 1}));
  EXPECT_FALSE(s.has_noop);  // no fallback, no padding
}

TEST(Schedule, ConditionNodesOfOneLiteralShareOneCheckAction) {
  Model m = model_of(R"({"actions": {"A": {}},
    "tree": {"type": "sequence", "children": [{"type": "condition", "condition": "x"},
      {"type": "action", "action": "A"}, {"type": "condition", "condition": "x"},
      {"type": "condition", "condition": "!x"}]}})");
  Schedule s = schedule(m);
  ASSERT_EQ(s.model_actions, 1u);
  ASSERT_EQ(s.actions.size(), 3u);  // A, (check x), (check !x)
  EXPECT_EQ(s.node_action[1], s.node_action[3]);
  EXPECT_NE(s.node_action[1], s.node_action[4]);
  EXPECT_EQ(s.node_action[2], 0u);
  EXPECT_TRUE(s.is_check(s.node_action[1]));
  EXPECT_FALSE(s.is_check(s.node_action[2]));
  const Action& check = s.actions[s.node_action[4]];
  EXPECT_EQ(check.pre, (std::vector<Lit>{test::lit_named(m, "x", false)}));
  EXPECT_TRUE(check.post.empty());
}

// node_lengths() adds and compares only, so a node listed twice among the children of each
// level stands for a tree of 2^33 leaves without building one.
TEST(Schedule, LengthsSaturateInsteadOfWrappingAround) {
  Model m;
  m.actions.push_back({"A", {}, {}});
  for (NodeId id = 0; id < 33; ++id) m.nodes.push_back({NodeType::sequence, 0, {}, {id + 1, id + 1}});
  m.nodes.push_back({NodeType::action, 0, {}, {}});
  std::vector<std::uint32_t> len = node_lengths(m);
  EXPECT_EQ(len[33], 1u);
  EXPECT_EQ(len[2], std::uint32_t(1) << 31);
  EXPECT_EQ(len[1], std::numeric_limits<std::uint32_t>::max());
  EXPECT_EQ(len[0], std::numeric_limits<std::uint32_t>::max());
}

}  // namespace
}  // namespace cbt
