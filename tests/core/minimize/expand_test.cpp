// The minimizer's first phase on its own (core/minimize/expand.cpp): every cube of D grows to a
// prime implicant of R | DC that holds it; primes come back sorted and once each. Hand-worked
// cases; the same properties on random functions are ExpandToPrimes.* (minimize_test.cpp).
#include "core/minimize/minimize.hpp"
#include "tests/support.hpp"

namespace cbt::test {
namespace {

using lits::nx;
using lits::x;

std::vector<Cube> expanded(const std::vector<Cube>& cubes, const std::vector<Cube>& dont_care = {}) {
  Deadline deadline{kTestBudget};
  const BitIndex index(cubes, dont_care);
  TautologyCheck tautology(index.words(), deadline);
  return expand_to_primes(cubes, dont_care, index, tautology, deadline);
}

// R = c0 | c1 given as its three minterms over c0, c1 (and c2 free): the primes c0 and c1.
TEST(Expand, MintermsGrowToThePrimesThatHoldThem) {
  EXPECT_EQ(expanded({{x(0), x(1)}, {x(0), nx(1)}, {nx(0), x(1)}}), (std::vector<Cube>{{x(0)}, {x(1)}}));
}

// A cube already prime stays as it is, and a cube inside a prime found before adds nothing.
TEST(Expand, APrimeStaysAndACubeInsideOneAddsNothing) {
  EXPECT_EQ(expanded({{x(0), x(2)}, {x(0), x(1), x(2)}}), (std::vector<Cube>{{x(0), x(2)}}));
}

// R = c0 & c1 with the states c0 & !c1 ruled out: the prime of R | DC is c0.
TEST(Expand, DontCaresLetAPrimeGrowPastR) {
  EXPECT_EQ(expanded({{x(0), x(1)}}, {{x(0), nx(1)}}), (std::vector<Cube>{{x(0)}}));
  EXPECT_EQ(expanded({{x(0), x(1)}}), (std::vector<Cube>{{x(0), x(1)}}));
}

// R true: the empty cube.
TEST(Expand, ATautologyIsTheEmptyCube) { EXPECT_EQ(expanded({{x(0)}, {nx(0)}}), (std::vector<Cube>{Cube{}})); }

}  // namespace
}  // namespace cbt::test
