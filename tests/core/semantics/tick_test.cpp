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

// Nav2's nodes as their sources say (tests/conformance/ ticks the sources themselves). A
// RoundRobin under a RecoveryNode goes on with its next child at each retry: clear, spin, back
// up, so that with wrap_around three retries get past Blocked and two do not; as a fallback
// (its first child every time) it never would, and without wrap_around neither: BackUp, its
// last child, succeeds, and the RoundRobin fails.
const std::string kNav2Recovery = R"({"conditions": ["MapClear", "Blocked"],
  "actions": {"FollowPath": {"pre": ["MapClear", "!Blocked"]}, "Clear": {"post": ["MapClear"]}, "Spin": {},
              "BackUp": {"post": ["!Blocked"]}},
  "tree": {"type": "recovery", "number_of_retries": RETRIES, "children": [{"type": "action", "action": "FollowPath"},
    {"type": KIND, "children": [{"type": "action", "action": "Clear"}, {"type": "action", "action": "Spin"},
                                  {"type": "action", "action": "BackUp"}]}]},
  "options": {"semantics": "execution"}})";

Model nav2_model(const std::string& retries, const std::string& kind) {
  std::string doc = kNav2Recovery;
  doc.replace(doc.find("RETRIES"), 7, retries);
  doc.replace(doc.find("KIND"), 4, kind);
  return model_of(doc);
}

// `kind`: what follows "type": in the recovery's second child, e.g. "fallback".
std::vector<Cube> nav2_answer(const std::string& retries, const std::string& kind) {
  const Model m = nav2_model(retries, kind);
  Options o;
  o.semantics = Semantics::execution;
  std::vector<Cube> dnf;
  for (const test::Method& method : test::every_method(o)) {
    const Result r = solve(m, method.options);
    EXPECT_EQ(r.status, Status::solved) << method.name;
    if (!dnf.empty()) {
      EXPECT_EQ(r.requirements.dnf, dnf) << method.name;
    }
    dnf = r.requirements.dnf;
  }
  return dnf;
}

TEST(Tick, ARoundRobinGoesOnWithItsNextChildAtEachRetry) {
  const std::string wraps = R"("round_robin", "wrap_around": true)";
  EXPECT_EQ(nav2_answer("3", wraps), (std::vector<Cube>{{}}));  // true
  const Model m =
      model_of(R"({"conditions": ["MapClear", "Blocked"], "tree": {"type": "condition", "condition": "!Blocked"}})");
  const std::vector<Cube> not_blocked{{lit_named(m, "Blocked", false)}};
  EXPECT_EQ(nav2_answer("2", wraps), not_blocked);
  EXPECT_EQ(nav2_answer("3", R"("round_robin")"), not_blocked);
  EXPECT_EQ(nav2_answer("3", R"("fallback")"), not_blocked);
}

// Without wrap_around a RoundRobin whose last child succeeds fails (round_robin_node.cpp leaves
// its loop before it looks at the status); with it, it succeeds.
TEST(Tick, ARoundRobinFailsWhenItsLastChildSucceedsUnlessItWrapsAround) {
  const char* doc = R"({"conditions": ["a"], "tree": {"type": "round_robin", WRAP "children": [
    {"type": "condition", "condition": "a"}, {"type": "always_success"}]}, "options": {"semantics": "execution"}})";
  for (const bool wrap : {false, true}) {
    std::string text = doc;
    text.replace(text.find("WRAP"), 4, wrap ? R"("wrap_around": true,)" : "");
    const Model m = model_of(text);
    EXPECT_TRUE(tick_from(m, {true}).success);
    EXPECT_EQ(tick_from(m, {false}).success, wrap);
  }
}

// Where nothing is ticked twice with memory, recovery and round_robin have a one-tick form of
// the nodes the circuit knows, and every state runs the same in it; a recovery ticks its first
// child once more than its second.
TEST(Tick, TheOneTickFormRunsAsTheNav2Nodes) {
  const Model m = nav2_model("2", R"("round_robin")");
  ASSERT_FALSE(one_tick_exact(m));  // the round_robin keeps its index across the retries
  const Model once = nav2_model("0", R"("round_robin")");
  ASSERT_TRUE(one_tick_exact(once));
  EXPECT_EQ(one_tick_form(once)->nodes.size(), 1u);  // FollowPath alone
  const Model s = nav2_model("2", R"("sequence")");
  ASSERT_TRUE(one_tick_exact(s));
  ASSERT_TRUE(has_one_tick_form(s));
  const std::optional<Model> form = one_tick_form(s);
  ASSERT_TRUE(form);
  EXPECT_FALSE(has_one_tick_form(*form));
  // Fallback(A, Sequence(R, Fallback(A, Sequence(R, A)))): 3 copies of A, 2 of R (4 nodes each)
  EXPECT_EQ(form->nodes.size(), 3u + 2 * 4 + 4);
  EXPECT_EQ(tick_lengths(s)[0], 3u * 1 + 2 * 3);
  for (std::uint64_t state = 0; state < 4; ++state) {
    const std::vector<bool> initial = test::state_of(state, 2);
    const TickRun a = tick_from(s, initial), b = tick_from(*form, initial);
    EXPECT_EQ(a.success, b.success) << state;
    EXPECT_EQ(a.final_state, b.final_state) << state;
  }
}

}  // namespace
}  // namespace cbt
