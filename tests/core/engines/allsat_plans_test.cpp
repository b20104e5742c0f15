// The allsat engine under the plans semantics (core/engines/allsat_plans.cpp) on its own: each
// cube is the weakest precondition of one plan, so it lies inside R, and together the cubes are
// R (brute force over every initial state); past max_cubes it stops with TooLargeError.
#include "core/internal.hpp"
#include "tests/support.hpp"

namespace cbt::test {
namespace {

std::vector<Cube> enumerated(const Model& m, std::uint64_t max_cubes = 10'000) {
  z3::context ctx;
  z3::solver solver = boolean_solver(ctx);
  Deadline deadline{kTestBudget};
  Stats stats;
  return enumerate_allsat(solver, m, deadline, max_cubes, stats);
}

TEST(AllsatPlans, ThePapersExampleNeedsTheObjectToWork) {
  const Model m = model_of(R"({"actions": {"PassObject": {"pre": ["!ObjectNear"], "post": ["ObjectNear"]},
      "UseObject": {"pre": ["ObjectNear", "ObjectFunctioning"]}},
    "tree": {"type": "sequence", "children": [
      {"type": "fallback", "children": [{"type": "condition", "condition": "ObjectNear"},
                                        {"type": "action", "action": "PassObject"}]},
      {"type": "action", "action": "UseObject"}]}})");
  const Lit works = lit_named(m, "ObjectFunctioning"), near = lit_named(m, "ObjectNear");
  std::vector<Cube> cubes = enumerated(m);
  for (Cube& c : cubes) std::sort(c.begin(), c.end());
  std::sort(cubes.begin(), cubes.end());
  // one plan per fallback child: the object near already, or passed (from not near)
  std::vector<Cube> want = {{near, works}, {Lit{near.cond, false}, works}};
  for (Cube& c : want) std::sort(c.begin(), c.end());
  std::sort(want.begin(), want.end());
  EXPECT_EQ(cubes, want);
}

TEST(AllsatPlans, EveryCubeLiesInRAndTogetherTheyAreR) {
  for (std::uint32_t i = 0; i < 200; ++i) {
    const Model m = small_random_tree(5100, i, 16);
    const std::vector<bool> truth = simulate(m);
    const std::vector<Cube> cubes = enumerated(m);
    for (std::uint64_t s = 0; s < truth.size(); ++s) {
      bool covered = false;
      for (const Cube& c : cubes) {
        if (!in(c, s)) continue;
        covered = true;
        ASSERT_TRUE(truth[s]) << "tree " << i << ": a cube holds state " << s << ", from which no plan runs";
      }
      ASSERT_EQ(covered, bool(truth[s])) << "tree " << i << ", state " << s;
    }
  }
}

TEST(AllsatPlans, PastMaxCubesItStops) {
  const Model m = model_of(fallback_chain_document(6));  // 64 plans, each its own cube
  EXPECT_EQ(enumerated(m).size(), 64u);
  EXPECT_THROW(enumerated(m, 10), TooLargeError);
}

}  // namespace
}  // namespace cbt::test
