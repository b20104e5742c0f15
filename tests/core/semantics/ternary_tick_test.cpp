// TernaryTick, the tick over partly known states: on a full state it is the tick; on a cube it
// says "surely succeeds" only when every state of the cube succeeds (by the brute-force tick,
// on the random execution trees of tests/support.hpp), and it does say so for many cubes with
// unknown conditions; where the joins lose what shows success it says nothing.
#include <gtest/gtest.h>

#include <random>

#include "core/semantics/ternary_tick.hpp"
#include "tests/support.hpp"

namespace cbt {
namespace {

using test::lit_named;
using test::model_of;

// The cube of the full state s.
Cube cube_of_state(std::uint64_t s, std::size_t conditions) {
  Cube c;
  for (CondId k = 0; k < conditions; ++k) c.push_back({k, bool(s >> k & 1)});
  return c;
}

TEST(TernaryTick, OnAFullStateItIsTheTick) {
  for (std::uint32_t i = 0; i < 200; ++i) {
    const Model m = test::under_v3(test::larger_execution_tree(i));
    const std::vector<bool> truth = test::simulate_ticks(m);
    const Model form = test::circuit_form(m);
    TernaryTick ternary(form);
    for (std::uint64_t s = 0; s < truth.size(); ++s)
      ASSERT_EQ(ternary.surely_succeeds(cube_of_state(s, m.conditions.size())), truth[s])
          << "tree " << i << " state " << s;
  }
}

// Random cubes leave each condition unknown with probability 1/2; every one it passes holds
// only states of R_exec.
TEST(TernaryTick, ACubeThatSurelySucceedsHoldsOnlyStatesThatSucceed) {
  std::mt19937 rng(7);
  std::size_t passed = 0;
  for (std::uint32_t i = 0; i < 200; ++i) {
    const Model m = test::under_v3(test::larger_execution_tree(i));
    const std::vector<bool> truth = test::simulate_ticks(m);
    const Model form = test::circuit_form(m);
    TernaryTick ternary(form);
    for (int k = 0; k < 100; ++k) {
      Cube q;
      for (CondId c = 0; c < m.conditions.size(); ++c)
        if (rng() & 1) q.push_back({c, bool(rng() & 1)});
      if (q.size() == m.conditions.size() || !ternary.surely_succeeds(q)) continue;
      ++passed;
      for (std::uint64_t s = 0; s < truth.size(); ++s) {
        ASSERT_TRUE(!test::in(q, s) || truth[s]) << "tree " << i << " state " << s;
      }
    }
  }
  EXPECT_GT(passed, 1000u);  // 5,116 of 20,000 when written
}

// A condition or an action with one unknown precondition splits the state: the branch that
// goes on knows the literal, the other its negation. So a fallback over a test and its
// negation surely succeeds from nothing.
TEST(TernaryTick, ABranchKnowsTheLiteralItTested) {
  Model m = model_of(R"({"actions": {"A": {"pre": ["a"]}},
    "tree": {"type": "fallback", "children": [{"type": "action", "action": "A"},
      {"type": "condition", "condition": "!a"}]}, "options": {"semantics": "execution"}})");
  EXPECT_TRUE(TernaryTick(m).surely_succeeds({}));
}

// Two branches that write the same literal agree on it where they meet; the check after them
// surely succeeds, and so does the goal.
TEST(TernaryTick, BranchesThatAgreeKeepWhatTheyWrote) {
  Model m = model_of(R"({"actions": {"SetC": {"pre": ["a"], "post": ["c"]}, "AlsoSetC": {"post": ["c"]}},
    "tree": {"type": "sequence", "children": [
      {"type": "fallback", "children": [{"type": "action", "action": "SetC"}, {"type": "action", "action": "AlsoSetC"}]},
      {"type": "condition", "condition": "c"}]}, "goal": ["c"], "options": {"semantics": "execution"}})");
  EXPECT_TRUE(TernaryTick(m).surely_succeeds({}));
}

// A failing action with two unknown preconditions may have failed on either, so what follows
// knows neither: R is every state (when A fails, !a or !b holds), but the tick over unknowns
// cannot show it, and says nothing rather than something wrong. With a known it can.
TEST(TernaryTick, WhatTheJoinsLoseItDoesNotClaim) {
  Model m = model_of(R"({"actions": {"A": {"pre": ["a", "b"]}},
    "tree": {"type": "fallback", "children": [{"type": "action", "action": "A"},
      {"type": "condition", "condition": "!a"}, {"type": "condition", "condition": "!b"}]},
    "options": {"semantics": "execution"}})");
  const std::vector<bool> truth = test::simulate_ticks(m);
  EXPECT_TRUE(std::all_of(truth.begin(), truth.end(), [](bool r) { return r; }));
  TernaryTick ternary(m);
  EXPECT_FALSE(ternary.surely_succeeds({}));
  EXPECT_TRUE(ternary.surely_succeeds({lit_named(m, "a")}));
}

// A parallel that needs one success of (a, !a) surely gets it; one that needs both never does.
TEST(TernaryTick, AParallelCountsTheSuccessesOfEachBranch) {
  const std::string children = R"("children": [{"type": "condition", "condition": "a"},
    {"type": "condition", "condition": "!a"}]}, "options": {"semantics": "execution"}})";
  Model one = model_of(R"({"tree": {"type": "parallel", "success_threshold": 1, )" + children);
  EXPECT_TRUE(TernaryTick(one).surely_succeeds({}));
  Model both = model_of(R"({"tree": {"type": "parallel", )" + children);
  EXPECT_FALSE(TernaryTick(both).surely_succeeds({}));
  EXPECT_FALSE(TernaryTick(both).surely_succeeds({lit_named(both, "a")}));
}

// An unknown goal literal is not a goal that surely holds.
TEST(TernaryTick, TheGoalMustBeKnownToHold) {
  Model m = model_of(R"({"actions": {"A": {"post": ["c"]}}, "tree": {"type": "action", "action": "A"},
    "goal": ["c", "d"], "options": {"semantics": "execution"}})");
  TernaryTick ternary(m);
  EXPECT_FALSE(ternary.surely_succeeds({}));
  EXPECT_TRUE(ternary.surely_succeeds({lit_named(m, "d")}));
  EXPECT_FALSE(ternary.surely_succeeds({lit_named(m, "d", false)}));
}

// A state of several words (300 conditions) follows the same rules. A fallback whose first
// branch reads conditions 0 and 299 and writes 150, and whose second reads 200.
TEST(TernaryTick, StatesOfManyConditionsTickAsSmallOnes) {
  std::string conditions;
  for (int c = 0; c < 300; ++c) conditions += std::string(c ? ", " : "") + "\"c" + std::to_string(c) + "\"";
  Model m = model_of(R"({"conditions": [)" + conditions + R"(], "actions": {"A": {"pre": ["c0"], "post": ["c150"]}},
    "tree": {"type": "fallback", "children": [
      {"type": "sequence", "children": [{"type": "condition", "condition": "c299"}, {"type": "action", "action": "A"}]},
      {"type": "condition", "condition": "c200"}]},
    "goal": ["c150"], "options": {"semantics": "execution"}})");
  TernaryTick ternary(m);
  EXPECT_TRUE(ternary.surely_succeeds({lit_named(m, "c299"), lit_named(m, "c0")}));
  EXPECT_FALSE(ternary.surely_succeeds({lit_named(m, "c299")}));
  EXPECT_TRUE(ternary.surely_succeeds({lit_named(m, "c299", false), lit_named(m, "c200"), lit_named(m, "c150")}));
  EXPECT_FALSE(ternary.surely_succeeds({lit_named(m, "c299", false), lit_named(m, "c200")}));  // the goal
  EXPECT_FALSE(ternary.surely_succeeds({lit_named(m, "c299", false), lit_named(m, "c150")}));
}

}  // namespace
}  // namespace cbt
