// "semantics": "compare": both answers equal their own solves, and the differences are exact,
// prime and irredundant, on random trees; the sharp product against brute force.
#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <sstream>

#include "core/explain/compare.hpp"
#include "tests/exactness.hpp"
#include "tests/support.hpp"

namespace cbt {
namespace {

using test::state_of;

TEST(Difference, TheSharpProductIsExactAndDisjointWithinEachCube) {
  std::mt19937 rng(17);
  const Deadline deadline{test::kTestBudget};
  auto random_cubes = [&] {
    std::vector<Cube> cubes;
    for (std::size_t k = 0, n = rng() % 5; k < n; ++k) {
      Cube c;
      for (CondId v = 0; v < 5; ++v)
        if (rng() % 3 == 0) c.push_back({v, rng() % 2 == 0});
      cubes.push_back(c);
    }
    return cubes;
  };
  for (int round = 0; round < 500; ++round) {
    const std::vector<Cube> a = random_cubes(), b = random_cubes();
    const std::vector<Cube> d = difference(a, b, deadline, 100'000);
    for (std::uint64_t s = 0; s < 32; ++s) {
      const std::vector<bool> st = state_of(s, 5);
      int in = 0;
      for (const Cube& c : d) in += evaluate(std::vector<Cube>{c}, st);
      ASSERT_EQ(in > 0, evaluate(a, st) && !evaluate(b, st)) << "round " << round << " state " << s;
      int holders = 0;  // cubes of a holding the state: the pieces of one cube do not overlap
      for (const Cube& c : a) holders += evaluate(std::vector<Cube>{c}, st);
      ASSERT_LE(in, holders) << "round " << round << ": pieces of one cube overlap";
    }
  }
  EXPECT_THROW(difference({{}}, {{{0, true}, {1, true}}}, deadline, 1), TooLargeError);  // !x, x & !y
}

// The differences checked like an answer: a Result holding them, against their truth table.
void expect_difference(const Model& m, const Difference& d, const std::vector<bool>& truth, const std::string& what) {
  Result as_answer;
  as_answer.requirements.dnf = d.dnf;
  as_answer.requirements.formula = d.formula;
  as_answer.requirements.satisfiable = !d.dnf.empty();
  as_answer.requirements.valid = d.dnf.size() == 1 && d.dnf[0].empty();
  test::expect_exact(m, as_answer, truth, what);
}

TEST(Compare, EqualsBothSolvesAndTheirExactDifferencesOnRandomTrees) {
  int plans_only = 0, execution_only = 0;
  for (std::uint32_t i = 0; i < 200; ++i) {
    Model m = test::small_random_tree(777, i, 14);
    ASSERT_TRUE(validate(m, Semantics::compare).empty());
    const std::vector<bool> plans = test::simulate(m), ticks = test::simulate_ticks(m);
    for (Engine engine : {Engine::allsat, Engine::qe}) {
      Options o;
      o.engine = engine;
      o.timeout_ms = test::kTestBudget.count();
      o.semantics = Semantics::compare;
      Workspace ws;
      const Comparison c = compare(m, o, ws);
      const std::string what = "tree " + std::to_string(i) + (engine == Engine::qe ? " qe" : " allsat");
      ASSERT_EQ(c.status, Status::solved) << what << ": " << c.message;
      test::expect_exact(m, c.plans, plans, what + " plans");
      test::expect_exact(m, c.execution, ticks, what + " execution");
      std::vector<bool> only_p(plans.size()), only_e(plans.size());
      for (std::size_t s = 0; s < plans.size(); ++s) {
        only_p[s] = plans[s] && !ticks[s];
        only_e[s] = ticks[s] && !plans[s];
      }
      expect_difference(m, c.only_plans, only_p, what + " only_plans");
      expect_difference(m, c.only_execution, only_e, what + " only_execution");
      if (::testing::Test::HasFatalFailure()) return;
      plans_only += !c.only_plans.dnf.empty();
      execution_only += !c.only_execution.dnf.empty();
    }
  }
  // Small random trees seldom tell the semantics apart (and only one way: a plan-less success
  // needs a failed branch whose effects help); the hand-made cases below cover both ways.
  EXPECT_GT(plans_only, 2);
  EXPECT_EQ(execution_only, 0);
}

Comparison compared(const std::string& example) {
  std::ifstream in(std::string(CBTREQ_SOURCE_DIR) + "/examples/" + example);
  std::stringstream text;
  text << in.rdbuf();
  api::Request req = test::parse_ok(text.str());
  req.options.semantics = Semantics::compare;
  Workspace ws;
  return compare(req.model, req.options, ws);
}

TEST(Compare, APlanThatIgnoresAFailedBranchsEffectsIsOnlyPlans) {
  const Comparison c = compared("exec_fallback_effects.json");  // conditions p, q, r
  ASSERT_EQ(c.status, Status::solved);
  EXPECT_EQ(c.only_plans.dnf, (std::vector<Cube>{{{0, true}, {1, false}, {2, true}}}));
  EXPECT_TRUE(c.only_execution.dnf.empty());
}

TEST(Compare, AParallelChildUsingAnEarlierOnesEffectIsOnlyExecution) {
  const Comparison c = compared("exec_parallel_in_order.json");  // conditions k, done
  ASSERT_EQ(c.status, Status::solved);
  EXPECT_TRUE(c.only_plans.dnf.empty());
  EXPECT_EQ(c.only_execution.dnf, (std::vector<Cube>{{{0, false}}}));
  EXPECT_EQ(c.execution.horizon, 2u);
  EXPECT_EQ(c.plans.horizon, 1u);
}

}  // namespace
}  // namespace cbt
