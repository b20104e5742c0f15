// prime_implicant(): a cube of R shrunk by the solver to a prime, and the tests that answer
// without it: outside for the literals it can show are needed, inside for the smaller cubes it
// can show are implicants.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <vector>

#include "core/internal.hpp"

namespace cbt {
namespace {

// R = x0 & (x1 | x2) over x0..x3, by brute force.
bool in_r(const std::vector<bool>& s) { return s[0] && (s[1] || s[2]); }

// Whether some state of the cube lies outside R.
bool leaves_r(const Cube& cube) {
  for (unsigned bits = 0; bits < 16; ++bits) {
    std::vector<bool> s(4);
    for (unsigned c = 0; c < 4; ++c) s[c] = bits >> c & 1;
    bool inside = true;
    for (Lit l : cube) inside = inside && s[l.cond] == l.positive;
    if (inside && !in_r(s)) return true;
  }
  return false;
}

struct Shrunk {
  Cube prime;
  std::uint64_t checks;
};

// x0 & x1 & x2 & x3 shrunk against a solver that holds !R under the assumption `not_r`.
Shrunk shrink(const ImplicantTests& tests, std::function<void(const std::vector<bool>&)> learn = {}) {
  z3::context ctx;
  z3::solver s = boolean_solver(ctx);
  z3::expr_vector x(ctx);
  for (int c = 0; c < 4; ++c) x.push_back(ctx.bool_const(("x" + std::to_string(c)).c_str()));
  const z3::expr not_r = ctx.bool_const("not_r");
  s.add(not_r == !(x[0] && (x[1] || x[2])));
  z3::expr_vector refuted(ctx);
  refuted.push_back(not_r);
  Deadline deadline{std::chrono::milliseconds(10'000)};
  Stats stats;
  const Cube cube = {{0, true}, {1, true}, {2, true}, {3, true}};
  Cube prime = prime_implicant(z3_refuter(s, x, refuted, deadline, stats, std::move(learn)), cube, tests);
  return {prime, stats.solver_checks};
}

void expect_prime(const Cube& q) {
  EXPECT_FALSE(leaves_r(q));
  for (std::size_t i = 0; i < q.size(); ++i) {
    Cube rest = q;
    rest.erase(rest.begin() + static_cast<std::ptrdiff_t>(i));
    EXPECT_TRUE(leaves_r(rest)) << "literal " << i << " is not needed";
  }
}

// Exact tests, by brute force.
bool outside_exactly(const Cube& rest, Lit dropped) {
  Cube half = rest;
  half.push_back(dropped.negated());
  return leaves_r(half);
}
bool inside_exactly(const Cube& cube) { return !leaves_r(cube); }

TEST(PrimeImplicant, AnOutsideTestThatShowsTheNeededLiteralsSparesTheirChecks) {
  const Shrunk by_solver = shrink({});
  expect_prime(by_solver.prime);
  int asked = 0;
  const Shrunk tested = shrink({[&](const Cube& rest, Lit dropped) {
                                  ++asked;
                                  return outside_exactly(rest, dropped);
                                },
                                nullptr});
  expect_prime(tested.prime);
  EXPECT_GT(asked, 0);
  EXPECT_LT(tested.checks, by_solver.checks);
}

// x0 & x1 & x2 & x3: inside lets go of x1 (x0 & x2 & x3 is inside R), keeps x0 (x1 & x2 & x3
// is not) and lets go of x3, leaving x0 & x2, whose two literals outside shows needed.
TEST(PrimeImplicant, ExactInsideAndOutsideTestsNeedNoSolverCheck) {
  const Shrunk tested = shrink({outside_exactly, inside_exactly});
  EXPECT_EQ(tested.prime, (Cube{{0, true}, {2, true}}));
  EXPECT_EQ(tested.checks, 0u);
}

// Only the inside test: what it leaves is shrunk by the solver, and is prime.
TEST(PrimeImplicant, AnInsideTestAloneLeavesTheRestToTheSolver) {
  int asked = 0;
  const Shrunk tested = shrink({nullptr, [&](const Cube& c) {
                                  ++asked;
                                  return inside_exactly(c);
                                }});
  expect_prime(tested.prime);
  EXPECT_GT(asked, 0);
  EXPECT_GT(tested.checks, 0u);
}

// R = x0 over n conditions, shrunk from the cube of all n by exact tests; the inside tests
// asked and the solver checks made.
struct Asked {
  Cube prime;
  int inside;
  std::uint64_t checks;
};
Asked shrink_all_of(CondId n) {
  z3::context ctx;
  z3::solver s = boolean_solver(ctx);
  z3::expr_vector x(ctx);
  Cube cube;
  for (CondId c = 0; c < n; ++c) {
    x.push_back(ctx.bool_const(("x" + std::to_string(c)).c_str()));
    cube.push_back({c, true});
  }
  const z3::expr not_r = ctx.bool_const("not_r");
  s.add(not_r == !x[0]);
  z3::expr_vector refuted(ctx);
  refuted.push_back(not_r);
  auto has_x0 = [](const Cube& c) { return std::find(c.begin(), c.end(), Lit{0, true}) != c.end(); };
  int asked = 0;
  const ImplicantTests tests{[&](const Cube& rest, Lit dropped) {
                               return !has_x0(rest) && dropped == Lit{0, true};
                             },
                             [&](const Cube& c) {
                               ++asked;
                               return has_x0(c);
                             }};
  Deadline deadline{std::chrono::milliseconds(10'000)};
  Stats stats;
  Cube prime = prime_implicant(z3_refuter(s, x, refuted, deadline, stats), cube, tests);
  return {prime, asked, stats.solver_checks};
}

// From 64 literals: after x0 (refused alone), the 63 that can go go in blocks of 1, 2, 4, ...,
// 32, a test each, and what is left is prime with no solver check. From 100, an unsat core
// cuts the cube first (one check), and the inside test is asked about x0 alone.
TEST(PrimeImplicant, TheInsideTestLetsGoOfALongStretchInDoublingBlocks) {
  const Asked from64 = shrink_all_of(64);
  EXPECT_EQ(from64.prime, (Cube{{0, true}}));
  EXPECT_EQ(from64.inside, 7);
  EXPECT_EQ(from64.checks, 0u);
  const Asked from100 = shrink_all_of(100);
  EXPECT_EQ(from100.prime, (Cube{{0, true}}));
  EXPECT_EQ(from100.inside, 1);
  EXPECT_EQ(from100.checks, 1u);
}

// Tests that never find anything leave the prime to the solver alone: one check of the
// literals outside found needed (none), which R = x0 & (x1 | x2) refutes not, then one per
// literal of the cube at most (inside let go of none), since the cube is known to be inside.
TEST(PrimeImplicant, TestsThatFindNothingLeaveAPrimeToTheSolver) {
  const Shrunk tested = shrink({[](const Cube&, Lit) { return false; }, [](const Cube&) { return false; }});
  expect_prime(tested.prime);
  EXPECT_LE(tested.checks, 5u);
}

// Every check that finds a state outside R hands it to learn, and an outside test that knows
// those states spares the checks that would find them again: the second shrinking of the same
// cube needs fewer checks than the first.
TEST(PrimeImplicant, ChecksThatFindAStateOutsideRTeachTheOutsideTest) {
  std::vector<std::vector<bool>> learned;
  auto outside_learned = [&](const Cube& rest, Lit dropped) {
    return std::any_of(learned.begin(), learned.end(), [&](const std::vector<bool>& s) {
      bool in_half = s[dropped.cond] != dropped.positive;
      for (Lit l : rest) in_half = in_half && s[l.cond] == l.positive;
      return in_half;
    });
  };
  auto never_inside = [](const Cube&) { return false; };
  auto learn = [&](const std::vector<bool>& s) {
    EXPECT_FALSE(in_r(s));
    learned.push_back(s);
  };
  const Shrunk first = shrink({outside_learned, never_inside}, learn);
  expect_prime(first.prime);
  EXPECT_FALSE(learned.empty());
  const Shrunk second = shrink({outside_learned, never_inside}, learn);
  expect_prime(second.prime);
  EXPECT_LT(second.checks, first.checks);
}

}  // namespace
}  // namespace cbt
