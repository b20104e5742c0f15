// The minimizer on its own, fed cube lists an engine could produce.
#include <gtest/gtest.h>

#include <random>

#include "core/internal.hpp"
#include "core/minimize/minimize.hpp"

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
  return minimize(std::move(cubes), {}, deadline, stats);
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

bool holds(const Cube& c, unsigned s) {
  for (Lit l : c)
    if (bool(s >> l.cond & 1) != l.positive) return false;
  return true;
}
bool holds(const std::vector<Cube>& d, unsigned s) {
  for (const Cube& c : d)
    if (holds(c, s)) return true;
  return false;
}
// Whether every state of c over n variables is in d.
bool implies(const Cube& c, const std::vector<Cube>& d, unsigned n) {
  for (unsigned s = 0; s < (1u << n); ++s)
    if (holds(c, s) && !holds(d, s)) return false;
  return true;
}

// Random disjunctions of cubes over 7 conditions.
std::vector<std::vector<Cube>> random_functions(unsigned seed, int count) {
  std::mt19937 rng(seed);
  std::vector<std::vector<Cube>> out;
  for (int f = 0; f < count; ++f) {
    std::vector<Cube> d;
    for (std::size_t i = 0, n = 1 + rng() % 14; i < n; ++i) {
      Cube c;
      for (CondId v = 0; v < 7; ++v)
        if (rng() % 2) c.push_back({v, rng() % 2 == 0});
      if (!c.empty()) d.push_back(c);
    }
    out.push_back(d);
  }
  return out;
}

TEST(ExpandToPrimes, GivesPrimesOfTheSameFunctionEachCubeInsideOne) {
  Deadline deadline{std::chrono::milliseconds(10'000)};
  for (const std::vector<Cube>& d : random_functions(3, 300)) {
    const BitIndex index(d);
    TautologyCheck t(index.words(), deadline);
    const std::vector<Cube> primes = expand_to_primes(d, {}, index, t, deadline);
    for (const Cube& p : primes) {
      ASSERT_TRUE(implies(p, d, 7));
      for (std::size_t k = 0; k < p.size(); ++k) {  // no literal can go
        Cube less = p;
        less.erase(less.begin() + static_cast<std::ptrdiff_t>(k));
        EXPECT_FALSE(implies(less, d, 7));
      }
    }
    for (const Cube& c : d)
      EXPECT_TRUE(std::any_of(primes.begin(), primes.end(),
                              [&](const Cube& p) { return std::includes(c.begin(), c.end(), p.begin(), p.end()); }));
    EXPECT_TRUE(std::is_sorted(primes.begin(), primes.end()));
    EXPECT_EQ(std::adjacent_find(primes.begin(), primes.end()), primes.end());
  }
}

TEST(DropRedundant, KeepsTheFunctionAndNoCubeTheOthersCover) {
  Deadline deadline{std::chrono::milliseconds(10'000)};
  for (const std::vector<Cube>& d : random_functions(5, 300)) {
    const BitIndex index(d);
    TautologyCheck t(index.words(), deadline);
    std::vector<Cube> primes = expand_to_primes(d, {}, index, t, deadline);
    if (!primes.empty() && primes.front().empty()) continue;  // R is true
    const std::vector<Cube> cover = drop_redundant(primes, {}, index, t, deadline);
    for (unsigned s = 0; s < 128; ++s) ASSERT_EQ(holds(cover, s), holds(d, s));
    for (std::size_t i = 0; i < cover.size(); ++i) {
      std::vector<Cube> others = cover;
      others.erase(others.begin() + static_cast<std::ptrdiff_t>(i));
      EXPECT_FALSE(implies(cover[i], others, 7));
    }
  }
}

// The large-answer family's shape: many short cubes over many variables (sparse rows), one
// prime each, none redundant.
TEST(Minimize, ManyDisjointPairsOverThousandsOfConditionsStayAsTheyAre) {
  std::vector<Cube> d;
  for (CondId i = 0; i < 300; ++i) {
    d.push_back({{i, true}, {300 + i, true}});
    d.push_back({{i, true}, {600 + i, true}});
  }
  std::vector<Cube> want = d;
  std::sort(want.begin(), want.end());
  EXPECT_EQ(run(d), want);
}

}  // namespace
}  // namespace cbt
