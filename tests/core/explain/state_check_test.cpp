// Checking a given state (core/explain/state_check.hpp) and the traced runs under it (for_each_run),
// held against tick_brute, the tests' own simulator: every run replays, the runs partition the
// cube, and the check's verdict is membership in R by brute force.
#include <gtest/gtest.h>

#include <random>

#include "bench/generators.hpp"
#include "core/explain/state_check.hpp"
#include "server/handlers.hpp"
#include "tests/support.hpp"

namespace cbt {
namespace {

using test::expect_replays;
using test::in;

bench::RandomParams small_trees(std::uint32_t seed) {
  bench::RandomParams p;
  p.conditions = 3 + seed % 6;
  p.nodes = 5 + seed % 40;
  p.decorator_share = 0.3;
  p.btcpp_share = seed % 3 == 0 ? 0.25 : 0;  // if_then_else, always_success, always_failure
  p.nav2_share = seed % 4 == 1 ? 0.2 : 0;    // recovery (whose retries the runs' steps name), and the others
  return p;
}

// A random partial state over m's conditions: each condition fixed with probability 1/3.
Cube random_cube(const Model& m, std::mt19937& rng) {
  Cube c;
  for (CondId v = 0; v < m.conditions.size(); ++v)
    if (rng() % 3 == 0) c.push_back({v, rng() % 2 == 0});
  return c;
}

// force_success over a chain of k fallbacks (a_i | b_i): R is every state, and the tick from a
// state that fixes nothing splits on each a_i and b_i it reads.
Model forced_chain(int k) {
  const std::string chain = test::fallback_chain_document(k);
  return test::model_of(R"({"tree": {"type": "force_success", "child": )" + chain.substr(9, chain.size() - 10) +
                        R"(}, "options": {"semantics": "execution"}})");
}

TEST(StateCheck, RunsPartitionTheCubeAndEachReplays) {
  std::mt19937 rng(7);
  const Deadline deadline{test::kTestBudget};
  for (std::uint32_t seed = 1; seed <= 500; ++seed) {
    const Model m = bench::random_tree(seed, small_trees(seed));
    const Cube cube = random_cube(m, rng);
    std::vector<TracedRun> runs;
    for_each_run(m, cube, deadline, [&](TracedRun&& r) {
      runs.push_back(std::move(r));
      return true;
    });
    for (std::uint64_t s = 0; s < (std::uint64_t(1) << m.conditions.size()); ++s) {
      std::size_t holders = 0;
      for (const TracedRun& r : runs)
        if (in(r.states, s)) {
          ++holders;
          expect_replays(m, r, s, "seed " + std::to_string(seed) + " state " + std::to_string(s));
        }
      EXPECT_EQ(holders, in(cube, s) ? 1u : 0u) << "seed " << seed << " state " << s;
    }
  }
}

TEST(StateCheck, HoldsExactlyWhenEveryCompletionIsInR) {
  std::mt19937 rng(11);
  const Deadline deadline{test::kTestBudget};
  Options options;
  options.semantics = Semantics::execution;
  std::size_t held = 0, failed = 0;
  for (std::uint32_t seed = 1; seed <= 500; ++seed) {
    const Model m = bench::random_tree(seed, small_trees(seed));
    const std::vector<bool> r = test::simulate_ticks(m);
    const Result res = solve(m, options);
    ASSERT_EQ(res.status, Status::solved);
    const Cube state = random_cube(m, rng);
    const StateCheck check = check_state(m, state, res.requirements.dnf, 1'000, deadline);
    bool all = true;
    for (std::uint64_t s = 0; s < r.size(); ++s) all = all && (!in(state, s) || r[s]);
    ASSERT_EQ(check.holds, all) << "seed " << seed;
    if (check.holds) {
      ++held;
      EXPECT_FALSE(check.more_runs);
      for (const TracedRun& run : check.runs) EXPECT_TRUE(run.success) << "seed " << seed;
      continue;
    }
    ++failed;
    std::uint64_t ce = 0;
    for (CondId c = 0; c < m.conditions.size(); ++c) ce |= std::uint64_t(check.counterexample[c]) << c;
    EXPECT_TRUE(in(state, ce)) << "seed " << seed;
    EXPECT_FALSE(r[ce]) << "seed " << seed;
    ASSERT_TRUE(check.failing_run) << "seed " << seed;
    EXPECT_FALSE(check.failing_run->success);
    expect_replays(m, *check.failing_run, ce, "seed " + std::to_string(seed));
  }
  EXPECT_GT(held, 20u);  // both verdicts are exercised
  EXPECT_GT(failed, 20u);
}

TEST(StateCheck, RunsStopAtTheLimitAndSayThereAreMore) {
  // The forced chain of 4 has more than 5 runs from the state that fixes nothing.
  const Model m = forced_chain(4);
  Options options;
  options.semantics = Semantics::execution;
  const Result res = solve(m, options);
  ASSERT_EQ(res.requirements.dnf, std::vector<Cube>{Cube{}});
  const Deadline deadline{test::kTestBudget};
  const StateCheck few = check_state(m, {}, res.requirements.dnf, 5, deadline);
  EXPECT_TRUE(few.holds);
  EXPECT_EQ(few.runs.size(), 5u);
  EXPECT_TRUE(few.more_runs);
  // Without the decorator, the state with every condition false is outside R.
  const Model bare = test::model_of(test::fallback_chain_document(4, R"({"semantics": "execution"})"));
  const StateCheck none = check_state(bare, {}, solve(bare, options).requirements.dnf, 5, deadline);
  EXPECT_FALSE(none.holds);
  ASSERT_TRUE(none.failing_run);
  EXPECT_FALSE(none.failing_run->success);
}

TEST(Witnesses, EveryCubesRunsPartitionItSucceedAndReplay) {
  const Deadline deadline{test::kTestBudget};
  Options options;
  options.semantics = Semantics::execution;
  std::size_t runs_seen = 0;
  for (std::uint32_t seed = 1; seed <= 500; ++seed) {
    const Model m = bench::random_tree(seed, small_trees(seed));
    const Result res = solve(m, options);
    ASSERT_EQ(res.status, Status::solved);
    const std::vector<Cube>& dnf = res.requirements.dnf;
    const Witnesses w = witnesses(m, dnf, 100'000, deadline);
    ASSERT_EQ(w.runs.size(), dnf.size()) << "seed " << seed;
    EXPECT_EQ(w.cubes_left_out, 0u);
    for (std::size_t i = 0; i < dnf.size(); ++i)
      for (std::uint64_t s = 0; s < (std::uint64_t(1) << m.conditions.size()); ++s) {
        std::size_t holders = 0;
        for (const TracedRun& run : w.runs[i])
          if (in(run.states, s)) {
            ++holders;
            EXPECT_TRUE(run.success) << "seed " << seed;
            expect_replays(m, run, s, "seed " + std::to_string(seed) + " cube " + std::to_string(i));
          }
        EXPECT_EQ(holders, in(dnf[i], s) ? 1u : 0u) << "seed " << seed << " cube " << i << " state " << s;
        runs_seen += holders;
      }
  }
  EXPECT_GT(runs_seen, 1'000u);
}

TEST(Witnesses, CubesPastTheLimitAreLeftOutWhole) {
  const Model m = test::model_of(test::fallback_chain_document(3, R"({"semantics": "execution"})"));
  Options options;
  options.semantics = Semantics::execution;
  const std::vector<Cube> dnf = solve(m, options).requirements.dnf;  // 8 cubes a_i|b_i, 1 to 3 runs each
  const Deadline deadline{test::kTestBudget};
  const Witnesses all = witnesses(m, dnf, 1'000, deadline);
  std::size_t total = 0;
  for (const auto& runs : all.runs) total += runs.size();
  for (std::uint64_t limit : {std::uint64_t(1), std::uint64_t(3), total - 1, total}) {
    const Witnesses w = witnesses(m, dnf, limit, deadline);
    std::size_t listed = 0;
    for (std::size_t i = 0; i < w.runs.size(); ++i) {
      EXPECT_EQ(w.runs[i].size(), all.runs[i].size()) << limit;  // a cube's list is whole or absent
      listed += w.runs[i].size();
    }
    EXPECT_LE(listed, limit);
    EXPECT_EQ(w.runs.size() + w.cubes_left_out, dnf.size());
    EXPECT_EQ(w.cubes_left_out == 0, limit >= total) << limit;
  }
}

// POST /check's core: the verdict of the runs alone is the verdict through R, on 300 random
// trees and states; where it holds the runs are the same; a counterexample is outside R and
// replays.
TEST(StandaloneCheck, TheRunsAloneGiveTheVerdictOfR) {
  std::mt19937 rng(31);
  const Deadline deadline{test::kTestBudget};
  Options options;
  options.semantics = Semantics::execution;
  Workspace workspace;
  std::size_t held = 0, failed = 0;
  for (std::uint32_t seed = 1; seed <= 500; ++seed) {
    const Model m = bench::random_tree(seed, small_trees(seed));
    const std::vector<bool> r = test::simulate_ticks(m);
    const Cube state = random_cube(m, rng);
    const StandaloneCheck alone = check_state_alone(m, state, options, workspace);
    ASSERT_EQ(alone.status, Status::solved);
    EXPECT_FALSE(alone.solved_r);
    EXPECT_GE(alone.runs, 1u);
    const StateCheck via_r = check_state(m, state, solve(m, options).requirements.dnf, options.max_witnesses, deadline);
    const std::string what = "seed " + std::to_string(seed);
    ASSERT_EQ(alone.check.holds, via_r.holds) << what;
    if (alone.check.holds) {
      ++held;
      ASSERT_EQ(alone.check.runs.size(), via_r.runs.size()) << what;
      for (std::size_t i = 0; i < via_r.runs.size(); ++i) EXPECT_EQ(alone.check.runs[i].states, via_r.runs[i].states);
      EXPECT_EQ(alone.check.more_runs, via_r.more_runs);
      continue;
    }
    ++failed;
    std::uint64_t ce = 0;
    for (CondId c = 0; c < m.conditions.size(); ++c) ce |= std::uint64_t(alone.check.counterexample[c]) << c;
    EXPECT_TRUE(in(state, ce)) << what;
    EXPECT_FALSE(r[ce]) << what;
    ASSERT_TRUE(alone.check.failing_run) << what;
    expect_replays(m, *alone.check.failing_run, ce, what);
  }
  EXPECT_GT(held, 20u);
  EXPECT_GT(failed, 20u);
}

// The forced chain of 16: R is true, but from the state that fixes nothing there are some 2^16
// runs of up to 50 steps: past kCheckSteps the check reads R instead, and lists max_witnesses runs.
TEST(StandaloneCheck, TooManyRunsAreDecidedThroughR) {
  const Model m = forced_chain(16);
  Options options;
  options.semantics = Semantics::execution;
  options.max_witnesses = 7;
  options.timeout_ms = test::kTestBudget.count();  // 62 ms in a release build, 9 s under ThreadSanitizer
  Workspace workspace;
  const StandaloneCheck c = check_state_alone(m, {}, options, workspace);
  ASSERT_EQ(c.status, Status::solved) << c.message;
  EXPECT_TRUE(c.solved_r);
  EXPECT_TRUE(c.check.holds);
  EXPECT_EQ(c.check.runs.size(), 7u);
  EXPECT_TRUE(c.check.more_runs);
  // With the first fallback's conditions false the tick fails at once: the first failing run
  // decides the check, and the runs alone find its nearest fixes too: one condition of each of
  // the 6 fallbacks set (2^6 fixes of 6 changes, 7 listed).
  const StandaloneCheck fails =
      check_state_alone(test::model_of(test::fallback_chain_document(6)), {}, options, workspace);
  ASSERT_EQ(fails.status, Status::solved);
  EXPECT_FALSE(fails.solved_r);
  EXPECT_FALSE(fails.check.holds);
  EXPECT_EQ(fails.check.fixes.size, 6u);
  EXPECT_EQ(fails.check.fixes.fixes.size(), 7u);
  EXPECT_TRUE(fails.check.fixes.more);
  EXPECT_EQ(fails.check.fix_runs.size(), 7u);
  // Over 16 fallbacks the runs that would prove the fixes pass kCheckSteps, and R (2^16 cubes)
  // is past max_cubes: R comes as its circuit, and the search for fixes asks it; the fixes
  // have 16 changes (2^16 of them), past the search's budget: it stops, saying so.
  options.max_cubes = 100;
  const StandaloneCheck circuit =
      check_state_alone(test::model_of(test::fallback_chain_document(16)), {}, options, workspace);
  ASSERT_EQ(circuit.status, Status::solved);
  EXPECT_TRUE(circuit.solved_r);
  EXPECT_FALSE(circuit.check.holds);
  EXPECT_TRUE(circuit.check.failing_run);
  EXPECT_TRUE(circuit.check.fixes.stopped);
  EXPECT_GE(circuit.check.fixes.size, 8u);
  EXPECT_LE(circuit.check.fixes.size, 16u);
  EXPECT_TRUE(circuit.check.fixes_missing.empty());
  // A tree whose runs are not one tick (the chain in a repeat, which pauses between its
  // iterations, under a reactive sequence that ticks it again) has no circuit: past max_cubes
  // R does not come, and the verdict of the runs stays, saying why there are no fixes.
  nlohmann::json paused = nlohmann::json::parse(test::fallback_chain_document(16, R"({"semantics": "execution"})"));
  paused["tree"] = {
      {"type", "reactive_sequence"},
      {"children",
       {{{"type", "condition"}, {"condition", "go"}}, {{"type", "repeat"}, {"count", 2}, {"child", paused["tree"]}}}}};
  const Model runs = test::model_of(paused.dump());
  ASSERT_FALSE(one_tick_exact(runs));
  const StandaloneCheck bare = check_state_alone(runs, {}, options, workspace);
  ASSERT_EQ(bare.status, Status::solved);
  EXPECT_FALSE(bare.check.holds);
  EXPECT_TRUE(bare.check.failing_run);
  EXPECT_TRUE(bare.check.fixes.fixes.empty());
  EXPECT_NE(bare.check.fixes_missing.find("did not come"), std::string::npos) << bare.check.fixes_missing;
  EXPECT_NE(bare.check.fixes_missing.find("max_cubes"), std::string::npos) << bare.check.fixes_missing;
}

TEST(StandaloneCheck, PostCheckNeedsAStateAndAnswersBothSemantics) {
  const std::string paper = test::fallback_chain_document(2);
  server::Reply r = server::handle_check(paper, {});
  EXPECT_EQ(r.status, 400);
  EXPECT_NE(r.body.find("\"pointer\": \"/initial_state\""), std::string::npos) << r.body;
  const std::string with_state = paper.substr(0, paper.size() - 1) + R"(, "initial_state": {"a0": true})" + "}";
  r = server::handle_check(with_state, {});  // the plans semantics: through R
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(nlohmann::json::parse(r.body)["check"]["holds"], false);
  EXPECT_EQ(nlohmann::json::parse(r.body)["check"]["alternatives"].size(), 1u);
  EXPECT_EQ(nlohmann::json::parse(r.body)["stats"]["method"], "requirements");
  server::Overrides qe;
  qe.set("engine", "qe");  // R by allsat all the same: qe runs in a child, for /requirements only
  const server::Reply by_qe = server::handle_check(with_state, {}, qe);
  ASSERT_EQ(by_qe.status, 200) << by_qe.body;
  EXPECT_EQ(nlohmann::json::parse(by_qe.body)["check"], nlohmann::json::parse(r.body)["check"]);
  server::Overrides o;
  o.set("semantics", "execution");
  r = server::handle_check(with_state, {}, o);
  ASSERT_EQ(r.status, 200) << r.body;
  const nlohmann::json doc = nlohmann::json::parse(r.body);
  EXPECT_EQ(doc["check"]["holds"], false);  // b1 and a1 false fail the second fallback
  EXPECT_EQ(doc["stats"]["method"], "runs");
  EXPECT_FALSE(doc.contains("requirements"));
}

}  // namespace
}  // namespace cbt
