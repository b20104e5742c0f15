// The summaries on their own: the pair algebra, liveness, the node summaries, and the backward
// walk that takes over above a node whose summary outgrew the limit.
#include <gtest/gtest.h>

#include "core/internal.hpp"
#include "core/node_summary.hpp"
#include "support.hpp"

namespace cbt {
namespace {

using test::parse_ok;

Model model(const std::string& json) { return parse_ok(json).model; }

std::optional<std::vector<Cube>> run(const Model& m, std::size_t limit = 65'536) {
  Deadline deadline{std::chrono::milliseconds(10'000)};
  Stats stats;
  std::optional<std::vector<Cube>> cubes = summarize(m, deadline, limit, stats);
  if (cubes) std::sort(cubes->begin(), cubes->end());
  return cubes;
}

Lit lit(const Model& m, const std::string& name, bool positive = true) {
  const auto at = std::find(m.conditions.begin(), m.conditions.end(), name) - m.conditions.begin();
  return {static_cast<CondId>(at), positive};
}

TEST(Summaries, ALaterConditionSeesAnEarlierEffect) {
  Model m = model(R"({"actions": {"Open": {"post": ["door"]}},
    "tree": {"type": "sequence", "children": [{"type": "action", "action": "Open"},
                                              {"type": "condition", "condition": "door"}]}})");
  EXPECT_EQ(run(m), (std::vector<Cube>{{}}));
}

TEST(Summaries, AReadThatContradictsAnEarlierCheckCannotRun) {
  Model m = model(R"({"actions": {"Go": {"pre": ["door"]}},
    "tree": {"type": "sequence", "children": [{"type": "condition", "condition": "!door"},
                                              {"type": "action", "action": "Go"}]}})");
  EXPECT_EQ(run(m), (std::vector<Cube>{}));
}

TEST(Summaries, AFallbackIsTheUnionOfItsChildren) {
  Model m = model(R"({"tree": {"type": "fallback", "children": [{"type": "condition", "condition": "a"},
                                                               {"type": "condition", "condition": "b"}]}})");
  EXPECT_EQ(run(m), (std::vector<Cube>{{lit(m, "a")}, {lit(m, "b")}}));
}

TEST(Summaries, TheGoalIsReadAfterTheRoot) {
  Model m = model(R"({"conditions": ["g", "h"], "actions": {"Set": {"post": ["g"]}},
    "tree": {"type": "action", "action": "Set"}, "goal": ["g", "h"]})");
  EXPECT_EQ(run(m), (std::vector<Cube>{{lit(m, "h")}}));
}

TEST(Summaries, LivenessHoldsWhatLaterSiblingsAndTheGoalRead) {
  Model m = model(R"({"conditions": ["x", "y", "g"], "actions": {"A": {"post": ["x", "y"]}},
    "tree": {"type": "sequence", "children": [{"type": "action", "action": "A"},
                                              {"type": "condition", "condition": "x"}]}, "goal": ["g"]})");
  const SummaryVariables vars(m);
  const std::vector<Word> live = live_out(m, vars);
  const std::size_t w = vars.words();
  auto is_live = [&](NodeId id, const char* c) { return has_bit(&live[id * w], vars.bit(lit(m, c).cond)); };
  EXPECT_TRUE(is_live(1, "x"));   // the condition after A reads x
  EXPECT_FALSE(is_live(1, "y"));  // nobody reads y: A's write of y is left out of its summary
  EXPECT_TRUE(is_live(1, "g"));
  EXPECT_FALSE(is_live(2, "x"));
  EXPECT_TRUE(is_live(2, "g"));
}

TEST(PairAlgebra, ReductionMergesPairsThatDifferInOneVariableOfR) {
  Deadline deadline{std::chrono::milliseconds(10'000)};
  Stats stats;
  PairAlgebra algebra(1, deadline, stats);
  algebra.set_limit(100);
  PairSet s(1);
  // (x & v, {}) and (x & !v, {}) merge into (x, {}); (x & y & v, {}) is inside (x & v, {}).
  auto row = [](Word pos, Word neg) { return std::vector<Word>{pos, neg, 0, 0}; };
  s.insert(row(0b011, 0).data());
  s.insert(row(0b001, 0b010).data());
  s.insert(row(0b111, 0).data());
  std::optional<PairSet> r = algebra.reduced(std::move(s));
  ASSERT_TRUE(r);
  ASSERT_EQ(r->live(), 1u);
  EXPECT_EQ(std::vector<Word>(r->row(0), r->row(0) + 4), row(0b001, 0));
  EXPECT_EQ(stats.summary_pairs, 1u);
}

TEST(PairAlgebra, ComposeReadsThroughEarlierEffectsAndDropsClashes) {
  Deadline deadline{std::chrono::milliseconds(10'000)};
  Stats stats;
  PairAlgebra algebra(1, deadline, stats);
  algebra.set_limit(100);
  PairSet a(1), b(1);
  const std::vector<Word> writes_x = {0, 0, 0b01, 0};  // ({}, x)
  const std::vector<Word> reads_x_and_y = {0b11, 0, 0, 0};
  const std::vector<Word> reads_not_x = {0, 0b01, 0, 0};
  a.insert(writes_x.data());
  b.insert(reads_x_and_y.data());
  b.insert(reads_not_x.data());
  const std::vector<Word> live = {~Word(0)};
  std::optional<PairSet> c = algebra.compose(a, b, live.data());
  ASSERT_TRUE(c);
  ASSERT_EQ(c->live(), 1u);  // x written, so only y is required; !x cannot follow
  EXPECT_EQ(std::vector<Word>(c->row(0), c->row(0) + 4), (std::vector<Word>{0b10, 0, 0b01, 0}));
}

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
  return model(R"({"actions": {)" + actions + R"(}, "tree": {"type": "sequence", "children": [)" + fallbacks +
               R"({"type": "fallback", "children": [)" + reads + "]}]}}");
}

TEST(Walk, TakesOverAboveANodeWhoseSummaryPassedTheLimit) {
  const Model m = writes_then_reads(4);
  Deadline deadline{std::chrono::milliseconds(10'000)};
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
  EXPECT_EQ(run(m, 4), (std::vector<Cube>{{}}));
  EXPECT_EQ(run(m, 100), (std::vector<Cube>{{}}));
}

TEST(Walk, GivesUpWhenARequirementSetPassesTheLimit) {
  const Model m = parse_ok(test::fallback_chain_document(4)).model;  // R has 16 cubes
  EXPECT_FALSE(run(m, 8));
  ASSERT_TRUE(run(m, 16));
  EXPECT_EQ(run(m, 16)->size(), 16u);
}

}  // namespace
}  // namespace cbt
