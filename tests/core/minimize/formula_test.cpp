// factor(): the factored formula of a DNF, pulled apart on its most frequent literals, and
// evaluate() of both forms.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "core/core.hpp"
#include "core/model/deadline.hpp"

namespace cbt {
namespace {

Lit pos(CondId c) { return {c, true}; }
Lit neg(CondId c) { return {c, false}; }

Formula factored(const std::vector<Cube>& dnf) { return factor(dnf, Deadline{std::chrono::milliseconds(10'000)}); }

std::size_t leaves(const Formula& f) {
  if (f.kind == Formula::Kind::literal) return 1;
  std::size_t n = 0;
  for (const Formula& c : f.children) n += leaves(c);
  return n;
}

TEST(Formula, FalseAndTrueAreConstants) {
  Formula f = factored({});
  EXPECT_EQ(f.kind, Formula::Kind::constant);
  EXPECT_FALSE(f.value);
  Formula t = factored({{}});
  EXPECT_EQ(t.kind, Formula::Kind::constant);
  EXPECT_TRUE(t.value);
}

TEST(Formula, TheMostFrequentLiteralIsPulledOut) {
  // a & b | a & c | d  ->  a & (b | c) | d: four literal occurrences instead of five.
  Formula f = factored({{pos(0), pos(1)}, {pos(0), pos(2)}, {pos(3)}});
  ASSERT_EQ(f.kind, Formula::Kind::disjunction);
  ASSERT_EQ(f.children.size(), 2u);
  EXPECT_EQ(leaves(f), 4u);
  const Formula& pulled = f.children[0].kind == Formula::Kind::conjunction ? f.children[0] : f.children[1];
  ASSERT_EQ(pulled.kind, Formula::Kind::conjunction);
  ASSERT_EQ(pulled.children.size(), 2u);
  EXPECT_EQ(pulled.children[0].kind, Formula::Kind::literal);
  EXPECT_EQ(pulled.children[0].lit, pos(0));
  EXPECT_EQ(pulled.children[1].kind, Formula::Kind::disjunction);
}

// The 2^k prime cubes of (a_0 | b_0) & ... & (a_k-1 | b_k-1), the answer of a sequence of
// fallbacks: the product itself, 2k literals, not its expansion (k 2^k literals before parts
// sharing what follows their first factor were joined).
TEST(Formula, AProductOfDisjunctionsIsFactoredAsOne) {
  for (const std::size_t k : {2, 3, 10}) {
    std::vector<Cube> dnf;
    for (std::size_t bits = 0; bits < (std::size_t(1) << k); ++bits) {
      Cube c;
      for (std::size_t i = 0; i < k; ++i) c.push_back(pos(static_cast<CondId>(2 * i + (bits >> i & 1))));
      std::sort(c.begin(), c.end());
      dnf.push_back(c);
    }
    Formula f = factored(dnf);
    EXPECT_EQ(leaves(f), 2 * k) << k;
    ASSERT_EQ(f.kind, Formula::Kind::conjunction) << k;
    EXPECT_EQ(f.children.size(), k);
    for (const Formula& c : f.children) EXPECT_EQ(c.kind, Formula::Kind::disjunction);
    for (std::size_t s = 0; s < (std::size_t(1) << (2 * k)) && k < 10; ++s) {
      std::vector<bool> state(2 * k);
      for (std::size_t v = 0; v < 2 * k; ++v) state[v] = s >> v & 1;
      EXPECT_EQ(evaluate(f, state), evaluate(dnf, state));
    }
  }
}

TEST(Formula, ASingleCubeIsAConjunctionAndASingleLiteralItself) {
  Formula one = factored({{neg(4)}});
  EXPECT_EQ(one.kind, Formula::Kind::literal);
  EXPECT_EQ(one.lit, neg(4));
  Formula cube = factored({{pos(0), neg(1), pos(2)}});
  EXPECT_EQ(cube.kind, Formula::Kind::conjunction);
  EXPECT_EQ(cube.children.size(), 3u);
}

// Random irredundant-or-not DNFs over 6 conditions: the factored form has the same truth table
// and never more literal occurrences than the DNF.
TEST(Formula, FactoredFormsAreEquivalentToTheirDnfAndNoLonger) {
  std::mt19937 rng(5);
  for (int round = 0; round < 500; ++round) {
    std::vector<Cube> dnf;
    std::size_t occurrences = 0;
    for (std::size_t k = 0, n = 1 + rng() % 8; k < n; ++k) {
      Cube c;
      for (CondId v = 0; v < 6; ++v)
        if (rng() % 3 == 0) c.push_back({v, rng() % 2 == 0});
      occurrences += c.size();
      dnf.push_back(c);
    }
    Formula f = factored(dnf);
    EXPECT_LE(leaves(f), occurrences) << "round " << round;
    for (unsigned s = 0; s < 64; ++s) {
      std::vector<bool> state(6);
      for (std::size_t v = 0; v < 6; ++v) state[v] = (s >> v) & 1;
      ASSERT_EQ(evaluate(f, state), evaluate(dnf, state)) << "round " << round << " state " << s;
    }
  }
}

TEST(Formula, FactoringStopsAtTheDeadline) {
  std::vector<Cube> dnf;
  for (CondId v = 0; v < 2000; ++v) dnf.push_back({pos(v), pos(v + 1)});
  Deadline spent{std::chrono::milliseconds(0)};
  EXPECT_THROW(factor(dnf, spent), TimeoutError);
}

}  // namespace
}  // namespace cbt
