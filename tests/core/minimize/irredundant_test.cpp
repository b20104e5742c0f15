// The minimizer's second phase on its own (core/minimize/irredundant.cpp): a prime the others
// (and the don't-cares) cover goes, the most specific first; what stays still covers R.
// Hand-worked cases; the same on random functions is DropRedundant.* (minimize_test.cpp).
#include "core/minimize/minimize.hpp"
#include "tests/support.hpp"

namespace cbt::test {
namespace {

using lits::nx;
using lits::x;

std::vector<Cube> kept(const std::vector<Cube>& primes, const std::vector<Cube>& dont_care = {}) {
  Deadline deadline{kTestBudget};
  const BitIndex index(primes, dont_care);
  TautologyCheck tautology(index.words(), deadline);
  std::vector<Cube> out = drop_redundant(primes, dont_care, index, tautology, deadline);
  std::sort(out.begin(), out.end());
  return out;
}

// (c0 & c1) | (!c0 & c2) | (c1 & c2): the consensus term is covered by the other two.
TEST(Irredundant, TheConsensusGoes) {
  EXPECT_EQ(kept({{x(0), x(1)}, {nx(0), x(2)}, {x(1), x(2)}}), (std::vector<Cube>{{nx(0), x(2)}, {x(0), x(1)}}));
}

// A prime the don't-cares cover goes; with no don't-cares it stays.
TEST(Irredundant, APrimeTheDontCaresCoverGoes) {
  EXPECT_EQ(kept({{x(0)}, {x(1)}}, {{x(1)}}), (std::vector<Cube>{{x(0)}}));
  EXPECT_EQ(kept({{x(0)}, {x(1)}}), (std::vector<Cube>{{x(0)}, {x(1)}}));
}

// Primes none of which the others cover all stay: c0 & c1, !c0 & !c1 (equality of two).
TEST(Irredundant, AnIrredundantCoverStaysWhole) {
  EXPECT_EQ(kept({{x(0), x(1)}, {nx(0), nx(1)}}), (std::vector<Cube>{{nx(0), nx(1)}, {x(0), x(1)}}));
}

}  // namespace
}  // namespace cbt::test
