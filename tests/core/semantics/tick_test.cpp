// The execution semantics' own pieces: tick lengths (the horizon) and tick_from(), the concrete
// tick that tells which initial literals a run read.
#include <gtest/gtest.h>

#include <limits>

#include "core/semantics/tick.hpp"
#include "tests/support.hpp"

namespace cbt {
namespace {

using test::lit_named;
using test::model_of;

const char* kFallbackEffects = R"({"conditions": ["p", "q", "r"],
  "actions": {"A": {"pre": ["p"], "post": ["!r"]}, "B": {"pre": ["q"]}, "C": {"pre": ["r"]}},
  "tree": {"type": "fallback", "children": [
    {"type": "sequence", "children": [{"type": "action", "action": "A"}, {"type": "action", "action": "B"}]},
    {"type": "action", "action": "C"}]}, "options": {"semantics": "execution"}})";

TEST(Tick, AFailedBranchsEffectsStayAndWhatWasWrittenIsNotRead) {
  Model m = model_of(kFallbackEffects);
  const Lit p = lit_named(m, "p"), q = lit_named(m, "q");
  // p & !q & r: A runs and clears r, B fails, C finds r false. The run read p and q only: r
  // was written before C looked at it, so the initial r does not matter.
  TickRun run = tick_from(m, {true, false, true});
  EXPECT_FALSE(run.success);
  EXPECT_EQ(run.read, (Cube{p, q.negated()}));
  TickRun other = tick_from(m, {true, false, false});
  EXPECT_FALSE(other.success);
  EXPECT_EQ(other.read, run.read);
}

TEST(Tick, AFailingActionReadsOnlyItsFirstFalseLiteral) {
  Model m = model_of(R"({"actions": {"A": {"pre": ["a", "b", "c"]}}, "tree": {"type": "action", "action": "A"},
    "options": {"semantics": "execution"}})");
  TickRun run = tick_from(m, {true, false, false});
  EXPECT_FALSE(run.success);
  EXPECT_EQ(run.read, (Cube{lit_named(m, "a"), lit_named(m, "b", false)}));
  TickRun ok = tick_from(m, {true, true, true});
  EXPECT_TRUE(ok.success);
  EXPECT_EQ(ok.read.size(), 3u);
}

TEST(Tick, TheGoalIsReadAfterTheTick) {
  Model m = model_of(R"({"conditions": ["g", "h"], "actions": {"SetG": {"post": ["g"]}},
    "tree": {"type": "action", "action": "SetG"}, "goal": ["g", "h"], "options": {"semantics": "execution"}})");
  TickRun run = tick_from(m, {false, true});
  EXPECT_TRUE(run.success);
  EXPECT_EQ(run.read, (Cube{lit_named(m, "h")}));
}

TEST(Tick, LengthsCountEveryLeafATickMayTickAndMultiplyByCounts) {
  Model m = model_of(R"({"tree": {"type": "repeat", "count": 3, "child": {"type": "fallback", "children": [
    {"type": "condition", "condition": "a"},
    {"type": "parallel", "children": [{"type": "condition", "condition": "b"}, {"type": "condition", "condition": "c"}]}]}},
    "options": {"semantics": "execution"}})");
  std::vector<std::uint32_t> len = tick_lengths(m);
  EXPECT_EQ(len, (std::vector<std::uint32_t>{9, 3, 1, 2, 1, 1}));
  EXPECT_EQ(horizon_of(m, Semantics::execution), 9u);
  m.nodes[0].count = std::numeric_limits<std::uint32_t>::max();
  EXPECT_EQ(tick_lengths(m)[0], std::numeric_limits<std::uint32_t>::max());  // saturated, not wrapped
}

TEST(Tick, ThresholdsDefaultToAllAndToSuccessOutOfReach) {
  Node p{NodeType::parallel, 0, {}, {1, 2, 3, 4}};
  EXPECT_EQ(success_threshold(p), 4u);
  EXPECT_EQ(failure_threshold(p), 1u);
  p.success_threshold = 2;
  EXPECT_EQ(failure_threshold(p), 3u);
  p.failure_threshold = 5;  // never reached before success is out of reach
  EXPECT_EQ(failure_threshold(p), 3u);
  p.failure_threshold = 1;
  EXPECT_EQ(failure_threshold(p), 1u);
}

}  // namespace
}  // namespace cbt
