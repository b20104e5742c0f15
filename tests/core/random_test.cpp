// Every method (summaries, enumeration, qe) against the brute-force simulator on seeded random trees, and the shape of
// the answer: every cube prime, the cover irredundant, the formula equivalent to the DNF.
#include "bench/generators.hpp"
#include "core/internal.hpp"
#include "core/summaries/execution_summary.hpp"
#include "core/summaries/liveness.hpp"
#include "tests/exactness.hpp"
#include "tests/support.hpp"

namespace cbt::test {
namespace {

TEST(Random, SummariesEqualTheSimulatorOn500Trees) { method_equals_the_simulator("summaries", 500); }
TEST(Random, EnumerationEqualsTheSimulatorOn500Trees) { method_equals_the_simulator("enumeration", 500); }
// qe costs most (tens of ms a tree): 100 trees here, all 500 under the slow label (tests/slow_test.cpp).
TEST(Random, EliminationEqualsTheSimulatorOn100Trees) { method_equals_the_simulator("elimination", 100); }

// The execution semantics: trees with decorators and thresholds against the tick simulator.
TEST(RandomExecution, SummariesEqualTheTickSimulatorOn500Trees) {
  method_equals_the_simulator("summaries", 500, Semantics::execution);
}
TEST(RandomExecution, EnumerationEqualsTheTickSimulatorOn500Trees) {
  method_equals_the_simulator("enumeration", 500, Semantics::execution);
}
TEST(RandomExecution, EliminationEqualsTheTickSimulatorOn500Trees) {
  method_equals_the_simulator("elimination", 500, Semantics::execution);
}

// The same with if_then_else nodes and always_success / always_failure leaves.
TEST(RandomExecution, WithIfThenElseSummariesEqualTheTickSimulatorOn300Trees) {
  method_equals_the_simulator("summaries", 300, Semantics::execution, 0.3);
}
TEST(RandomExecution, WithIfThenElseEnumerationEqualsTheTickSimulatorOn300Trees) {
  method_equals_the_simulator("enumeration", 300, Semantics::execution, 0.3);
}
TEST(RandomExecution, WithIfThenElseEliminationEqualsTheTickSimulatorOn300Trees) {
  method_equals_the_simulator("elimination", 300, Semantics::execution, 0.3);
}

// The same with Nav2's recovery, pipeline_sequence and round_robin: where their runs are one
// tick, each method answers on the one-tick form.
TEST(RandomExecution, WithNav2NodesSummariesEqualTheTickSimulatorOn300Trees) {
  method_equals_the_simulator("summaries", 300, Semantics::execution, 0.2, 0.3);
}
TEST(RandomExecution, WithNav2NodesEnumerationEqualsTheTickSimulatorOn300Trees) {
  method_equals_the_simulator("enumeration", 300, Semantics::execution, 0.2, 0.3);
}
TEST(RandomExecution, WithNav2NodesEliminationEqualsTheTickSimulatorOn300Trees) {
  method_equals_the_simulator("elimination", 300, Semantics::execution, 0.2, 0.3);
}

// Every allsat method (summaries, enumeration) on an execution tree against the tick
// simulator; with `on_its_path`, each answers by its own method (no fallback).
void expect_allsat_exact(const Model& m, const std::string& what, bool on_its_path) {
  ASSERT_TRUE(validate(m, Semantics::execution).empty()) << what;
  const std::vector<bool> truth = simulate_ticks(m);
  Options o;
  o.timeout_ms = kTestBudget.count();
  o.semantics = Semantics::execution;
  for (const Method& method : every_method(o)) {
    if (method.options.engine == Engine::qe) continue;
    const Result res = solve(m, method.options);
    if (on_its_path) {
      EXPECT_EQ(to_string(res.stats.path), one_tick_exact(m) ? method.name : "runs") << what;
    }
    expect_exact(m, res, truth, what + " " + method.name);
    if (::testing::Test::HasFatalFailure()) return;
  }
}

// After an if_then_else's first child one branch runs, not both: here the first child clears
// x and the then-branch clears it again, so x looked dead after the first child when its
// liveness was threaded as if the branches ran in sequence, and the else-branch's test of x
// read the initial x (R came out x | c).
TEST(RandomExecution, AfterTheFirstChildOfAnIfThenElseEitherBranchMayRead) {
  const Model m = test::model_of(R"({"actions": {"ClearX": {"post": ["!x"]}, "W": {"post": ["!x"]}},
    "tree": {"type": "if_then_else", "children": [
      {"type": "sequence", "children": [{"type": "action", "action": "ClearX"}, {"type": "condition", "condition": "c"}]},
      {"type": "action", "action": "W"}, {"type": "condition", "condition": "x"}]},
    "options": {"semantics": "execution"}})");
  Options o;
  o.semantics = Semantics::execution;
  for (const Method& method : every_method(o))
    expect_exact(m, solve(m, method.options), simulate_ticks(m), method.name);
}

// Trees of 10 to 49 nodes where a third of the inner nodes are if_then_else or parallel_all:
// the summaries (their liveness: one branch runs after the condition, not both) and
// enumeration against the tick simulator.
TEST(RandomExecution, BtcppNodesInLargerTreesEqualTheTickSimulator) {
  for (std::uint32_t i = 0; i < 400; ++i) {
    bench::RandomParams p;
    p.conditions = 2 + i % 5;
    p.actions = 2 + i % 4;
    p.max_pre = i % 2;  // actions without pre: what every run writes (liveness cuts by it)
    p.nodes = 10 + i % 40;
    p.decorator_share = 0.3;
    p.btcpp_share = 0.35;
    expect_allsat_exact(bench::random_tree(9100 + i, p), "tree " + std::to_string(i), false);
    if (HasFatalFailure()) return;
  }
}

// The i-th of the 60 larger trees: 20 + i nodes over 8 conditions, half the inner nodes parallel.
Model larger_tree(std::uint32_t i) {
  bench::RandomParams p;
  p.conditions = 8;
  p.actions = 6;
  p.nodes = 20 + i;
  p.max_children = 4;
  p.parallel_share = 0.5;
  return bench::random_tree(7 + i, p);
}

TEST(Random, LargerTreesAllsatEqualsSimulator) {  // summaries and enumeration
  int summarized = 0;
  for (std::uint32_t i = 0; i < 60; ++i) {
    Model m = larger_tree(i);
    std::vector<Plan> plans = plans_of(m, 0, 20'001);
    if (plans.size() > 20'000) continue;  // too many plans for the simulator; not for the engine
    std::vector<bool> truth = simulate(m);
    Options o;
    o.timeout_ms = kTestBudget.count();
    for (const Method& method : every_method(o)) {
      if (method.options.engine == Engine::qe) continue;  // too slow at this size
      Result res = solve(m, method.options);
      summarized += res.stats.path == Path::summaries;
      expect_exact(m, res, truth, "tree " + std::to_string(i) + " " + method.name);
      if (HasFatalFailure()) return;
    }
  }
  EXPECT_GT(summarized, 30);
}

// A summary past the limit gives way to enumeration, with the same answer.
TEST(Random, SummaryLimitFallsBackToEnumeration) {
  Model m = bench::fallback_chain(4);  // R = /\ (a_i | b_i): the root summary holds 16 pairs
  Options o;
  o.summary_limit = 8;
  Result res = solve(m, o);
  EXPECT_EQ(res.stats.path, Path::enumeration);
  expect_exact(m, res, simulate(m), "chain of 4, limit 8");
  o.summary_limit = 16;
  res = solve(m, o);
  EXPECT_EQ(res.stats.path, Path::summaries);
  EXPECT_EQ(res.stats.summary_pairs, 16u);
  expect_exact(m, res, simulate(m), "chain of 4, limit 16");
}

// The root's summary outgrows the limit, so its requirements are carried backwards from the
// goal through the children's summaries instead. The prefix F1;F2;F3;F4 has 16 plans classes
// with different live effects (G reads every x_i and y_i), so with limit 8 it fails; but what G
// requires is 8 one-literal cubes, which F4 satisfies whichever way it goes, and F1 needs a or
// b: R = a | b without enumeration.
TEST(Random, SummaryPastTheLimitIsWalkedBackwards) {
  std::string actions, fallbacks, checks;
  for (int i = 1; i <= 4; ++i) {
    std::string n = std::to_string(i);
    actions += R"("A)" + n + R"(": {"pre": [)" + (i == 1 ? R"("a")" : "") + R"(], "post": ["x)" + n + R"("]},)";
    actions += R"("B)" + n + R"(": {"pre": [)" + (i == 1 ? R"("b")" : "") + R"(], "post": ["y)" + n + R"("]},)";
    fallbacks += R"({"type": "fallback", "children": [{"type": "action", "action": "A)" + n +
                 R"("}, {"type": "action", "action": "B)" + n + R"("}]},)";
    checks += std::string(i == 1 ? "" : ",") + R"({"type": "condition", "condition": "x)" + n +
              R"("}, {"type": "condition", "condition": "y)" + n + R"("})";
  }
  actions.pop_back();
  api::Request req = parse_ok(R"({"actions": {)" + actions + R"(}, "tree": {"type": "sequence", "children": [)" +
                              fallbacks + R"({"type": "fallback", "children": [)" + checks + "]}]}}");
  Options o = req.options;
  o.summary_limit = 8;
  Result res = solve(req.model, o);
  EXPECT_EQ(res.stats.path, Path::summaries);
  EXPECT_EQ(res.stats.summary_pairs, 16u);  // the root's composition that was given up
  expect_exact(req.model, res, simulate(req.model), "walked, limit 8");
  ASSERT_EQ(res.requirements.dnf.size(), 2u);
  o.summary_limit = 0;
  expect_exact(req.model, solve(req.model, o), simulate(req.model), "enumeration");
}

// The same walk on random trees: with a small limit most of them give up some summary, and
// the answer stays exact whether the walk or the enumeration then finds it.
TEST(Random, SmallSummaryLimitStaysExact) {
  int walked = 0;
  for (std::uint32_t i = 0; i < 60; ++i) {
    Model m = larger_tree(i);
    if (plans_of(m, 0, 20'001).size() > 20'000) continue;  // too many plans for the simulator
    Options o;
    o.summary_limit = 2;
    Result res = solve(m, o);
    walked += res.stats.path == Path::summaries && res.stats.summary_pairs > o.summary_limit;
    expect_exact(m, res, simulate(m), "tree " + std::to_string(i));
    if (HasFatalFailure()) return;
  }
  EXPECT_GT(walked, 15);  // 26 of these 60 at limit 2 when written
}

// R_exec by the walk alone above nodes whose summary passed `node_limit` pairs (the walk's own
// sets may hold up to 100,000); true when the root had no summary of its own.
struct Walked {
  std::vector<Cube> cubes;
  bool walked = false;
};
std::optional<Walked> walk_ticks(const Model& m, std::size_t node_limit, std::size_t prime_past = kPrimePast) {
  Deadline deadline{kTestBudget};
  Stats stats;
  const SummaryVariables vars(m);
  PairAlgebra algebra(vars.words(), deadline, stats);
  algebra.set_limit(node_limit);
  auto summary = summarize_ticks(m, vars, live_out(m, vars, Semantics::execution), algebra);
  if (!summary) return std::nullopt;
  PairSet goal(vars.words());
  std::vector<Word> g(4 * vars.words(), 0);
  if (!vars.set(g.data(), 0, m.goal)) return Walked{};
  goal.insert(g.data());
  algebra.set_limit(100'000);
  std::optional<PairSet> root = tick_requirements(m, *summary, algebra, std::move(goal), prime_past);
  if (!root) return std::nullopt;
  Walked out;
  out.walked = !(*summary)[0];
  for (std::size_t i = 0; i < root->rows(); ++i)
    if (root->alive(i)) out.cubes.push_back(vars.cube_of(root->row(i)));
  return out;
}

// Node limits of 1, 2 and 4 pairs leave most inner nodes to the walk: every frame kind
// (chains, decorators, parallels with thresholds) carries the requirements back, and their
// union must be R_exec exactly; with limit 2 every set of more than one row is replaced by
// its prime cover on the way.
TEST(RandomExecution, TheWalkEqualsTheTickSimulator) {
  int walked = 0, tried = 0;
  for (std::uint32_t i = 0; i < 300; ++i) {
    const Model m = under_v3(larger_execution_tree(i));
    const Model form = circuit_form(m);
    const std::vector<bool> truth = simulate_ticks(m);
    for (const std::size_t limit : {1, 2, 4}) {
      std::optional<Walked> w = walk_ticks(form, limit, limit == 2 ? 1 : kPrimePast);  // limit 2: primes past 1 row
      ASSERT_TRUE(w) << "tree " << i << " limit " << limit << ": the walk gave up";
      ++tried;
      walked += w->walked;
      for (std::uint64_t s = 0; s < truth.size(); ++s)
        ASSERT_EQ(evaluate(w->cubes, state_of(s, m.conditions.size())), truth[s])
            << "tree " << i << " limit " << limit << " state " << s;
    }
  }
  EXPECT_GT(walked, tried / 2);
}

// The whole solve on the same trees, by summaries and by enumeration: exact, and the
// summaries path answers them all.
TEST(RandomExecution, LargerTreesSummariesEqualTheTickSimulator) {
  for (std::uint32_t i = 0; i < 300; ++i) {
    expect_allsat_exact(larger_execution_tree(i), "tree " + std::to_string(i), true);
    if (HasFatalFailure()) return;
  }
}

}  // namespace
}  // namespace cbt::test
