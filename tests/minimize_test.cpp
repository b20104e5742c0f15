// The minimizer on its own, fed cube lists an engine could produce.
#include <gtest/gtest.h>

#include "core/engines.hpp"

namespace cbt {
namespace {

// Every full assignment of conditions 0..n-1 for which `f` holds, as cubes.
std::vector<Cube> minterms(unsigned n, bool (*f)(unsigned)) {
  std::vector<Cube> out;
  for (unsigned s = 0; s < (1u << n); ++s) {
    if (!f(s)) continue;
    Cube c;
    for (CondId v = 0; v < n; ++v) c.push_back({v, bool((s >> v) & 1)});
    out.push_back(c);
  }
  return out;
}

std::vector<Cube> run(std::vector<Cube> cubes) {
  Deadline deadline{std::chrono::milliseconds(10'000)};
  Stats stats;
  return minimize(std::move(cubes), deadline, stats);
}

// 32 minterms of c0 over six conditions: the first prime (c0) covers them all, which also
// takes the path that rebuilds D without the covered rows.
TEST(Minimize, MintermsCollapseToOnePrime) {
  EXPECT_EQ(run(minterms(6, [](unsigned s) { return bool(s & 1); })), (std::vector<Cube>{{{0, true}}}));
}

// (c0 & c1) | (!c0 & c2): the consensus c1 & c2 is prime too, but redundant.
TEST(Minimize, ConsensusPrimeIsDroppedAsRedundant) {
  auto f = [](unsigned s) { return (s & 1) ? bool(s & 2) : bool(s & 4); };
  std::vector<Cube> want = {{{0, false}, {2, true}}, {{0, true}, {1, true}}};  // sorted: !c0 before c0
  EXPECT_EQ(run(minterms(5, f)), want);
}

TEST(Minimize, TautologyAndFalse) {
  EXPECT_EQ(run(minterms(4, [](unsigned) { return true; })), (std::vector<Cube>{{}}));
  EXPECT_EQ(run({}), (std::vector<Cube>{}));
}

// (c0 & c1) | (c2 & c3) | (c4 & c5) | (c6 & c7) from its 175 minterms: more rows than one word
// of a column holds, so the column sets grow twice; all four primes are essential.
TEST(Minimize, ManyMintermsGiveTheFourPairs) {
  auto f = [](unsigned s) { return (s & 3) == 3 || (s & 12) == 12 || (s & 48) == 48 || (s & 192) == 192; };
  std::vector<Cube> want;
  for (CondId v = 0; v < 8; v += 2) want.push_back({{v, true}, {v + 1, true}});
  EXPECT_EQ(run(minterms(8, f)), want);
}

}  // namespace
}  // namespace cbt
