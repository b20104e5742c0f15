// Liveness (core/summaries/liveness.cpp): what later nodes and the goal read, and the writes that
// end it, seen in the summaries it keeps small.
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

TEST(Liveness, HoldsWhatLaterSiblingsAndTheGoalRead) {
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

// Which variables are live after node `id`, by name.
std::vector<bool> live_after(const Model& m, NodeId id, Semantics semantics, const std::vector<const char*>& names) {
  const SummaryVariables vars(m);
  const std::vector<Word> live = live_out(m, vars, semantics);
  std::vector<bool> out;
  for (const char* c : names) out.push_back(has_bit(&live[id * vars.words()], vars.bit(lit_named(m, c).cond)));
  return out;
}

// Set (node 1) writes x; Mid (2) writes x again before the condition (3) reads it: Set's write
// can never be seen, so it is not live after Set (under execution too: Mid has no pre, it
// always runs); y, which Mid leaves alone, is.
constexpr const char* kOverwritten = R"({"actions": {"Set": {"post": ["x", "y"]}, "Mid": {"post": ["!x"]}},
  "tree": {"type": "sequence", "children": [{"type": "action", "action": "Set"}, {"type": "action", "action": "Mid"},
    {"type": "fallback", "children": [{"type": "condition", "condition": "x"}, {"type": "condition", "condition": "y"}]}]}})";

TEST(Liveness, AWriteThatAlwaysComesBetweenEndsLiveness) {
  const Model m = model_of(kOverwritten);
  for (const Semantics s : {Semantics::plans, Semantics::execution}) {
    EXPECT_EQ(live_after(m, 1, s, {"x", "y"}), (std::vector<bool>{false, true}));
    EXPECT_EQ(live_after(m, 2, s, {"x", "y"}), (std::vector<bool>{true, true}));
  }
}

// Under execution a write that may fail to happen (Mid with a pre) or that a run may skip (a
// later sibling of a fallback's child that succeeds) does not end liveness; under plans a
// fallback ends it only where every child writes.
TEST(Liveness, AWriteThatMayNotHappenKeepsLiveness) {
  std::string guarded = kOverwritten;
  guarded.replace(guarded.find(R"("Mid": {)"), 8, R"("Mid": {"pre": ["z"], )");
  const Model m = model_of(guarded);
  EXPECT_EQ(live_after(m, 1, Semantics::plans, {"x"}), (std::vector<bool>{false}));     // every plan runs Mid
  EXPECT_EQ(live_after(m, 1, Semantics::execution, {"x"}), (std::vector<bool>{true}));  // Mid may fail
  // Set (1) writes x; the fallback (2) writes it again only when its condition c (3) fails
  // and Mid (4) runs, so x is live after Set under both semantics, and after c under
  // execution: when c succeeds the fallback ends without Mid and the last condition reads x.
  const Model f = model_of(R"({"actions": {"Set": {"post": ["x"]}, "Mid": {"post": ["!x"]}},
    "tree": {"type": "sequence", "children": [{"type": "action", "action": "Set"},
      {"type": "fallback", "children": [{"type": "condition", "condition": "c"}, {"type": "action", "action": "Mid"}]},
      {"type": "condition", "condition": "x"}]}})");
  for (const Semantics s : {Semantics::plans, Semantics::execution})
    EXPECT_EQ(live_after(f, 1, s, {"x"}), (std::vector<bool>{true}));
  EXPECT_EQ(live_after(f, 3, Semantics::execution, {"x"}), (std::vector<bool>{true}));
}

// The overwrite family of bench/ (issue 11's cliff: 7 s and 65,536 pairs at k = 13, m = 16
// while liveness ignored overwrites): by summaries of a few pairs under both semantics, and R
// the three (g_c | h_c) terms whatever k is.
// Also when the writers are fallbacks over parallels or over partly run sequences, and when
// Mid is a sequence, a fallback or a parallel (under execution, a composite writes for sure
// what each way a run can take through it writes; before, only its first child counted, and
// the partly run writers of 20 fallbacks ran out of the 10 s budget).
TEST(Liveness, WritesOverwrittenBeforeAnyReadDoNotSplitTheSummaries) {
  using bench::Overwriter, bench::Writers;
  struct Shape {
    std::size_t k, m;
    Writers writers;
    Overwriter overwriter;
  };
  std::vector<Shape> shapes = {{3, 5, Writers::actions, Overwriter::action},
                               {13, 16, Writers::actions, Overwriter::action},
                               {20, 24, Writers::actions, Overwriter::action}};
  for (const Writers wr : {Writers::actions, Writers::parallels, Writers::partial_runs})
    for (const Overwriter ov : {Overwriter::action, Overwriter::sequence, Overwriter::fallback, Overwriter::parallel})
      shapes.push_back({20, 24, wr, ov});
  for (const auto& [k, m, writers, overwriter] : shapes) {
    const Model model = bench::overwritten_writes(k, m, writers, overwriter);
    std::vector<Cube> expected;
    for (int choice = 0; choice < 8; ++choice) {
      Cube c;
      for (std::size_t t = 0; t < 3; ++t)
        c.push_back({static_cast<CondId>((choice >> t & 1 ? k + 5 : 0) + k + 2 + t), true});
      std::sort(c.begin(), c.end());
      expected.push_back(c);
    }
    std::sort(expected.begin(), expected.end());
    for (const Semantics s : {Semantics::plans, Semantics::execution}) {
      Options o;
      o.semantics = s;
      Result r = solve(model, o);
      ASSERT_EQ(r.status, Status::solved) << k << " " << m;
      EXPECT_EQ(r.stats.path, Path::summaries);
      EXPECT_LE(r.stats.summary_pairs, 16u)
          << "k " << k << " " << to_string(s) << " shape " << static_cast<int>(writers) << static_cast<int>(overwriter);
      std::vector<Cube> got = r.requirements.dnf;
      std::sort(got.begin(), got.end());
      EXPECT_EQ(got, expected) << "k " << k << " " << to_string(s);
    }
  }
}

}  // namespace
}  // namespace cbt
