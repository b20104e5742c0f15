// CubeMatrix, Columns and TautologyCheck on their own: sparse rows, restriction, unate
// reduction, loosening, and the tautology decision against brute force.
#include <gtest/gtest.h>

#include <random>

#include "core/columns.hpp"
#include "core/cube_matrix.hpp"
#include "core/tautology.hpp"

namespace cbt {
namespace {

// A bit cube over w words from literals written as +v / -(v+1).
std::vector<Word> cube(std::size_t w, std::initializer_list<int> lits) {
  std::vector<Word> c(2 * w, 0);
  for (int l : lits) set_bit(c.data(), l >= 0 ? std::size_t(l) : 64 * w + std::size_t(-l - 1));
  return c;
}

CubeMatrix matrix(std::size_t w, std::initializer_list<std::initializer_list<int>> rows) {
  CubeMatrix m(w);
  for (auto r : rows) m.add(cube(w, r).data());
  return m;
}

std::vector<Word> dense(const CubeMatrix& m, std::size_t i) {
  std::vector<Word> c(2 * m.words(), 0);
  for (const Chunk& k : m.row(i)) c[k.word] = k.pos, c[m.words() + k.word] = k.neg;
  return c;
}

TEST(CubeMatrix, StoresOnlyTheNonzeroWordsOfARow) {
  CubeMatrix m = matrix(94, {{3, 6000}, {}});
  ASSERT_EQ(m.rows(), 2u);
  EXPECT_EQ(m.row(0).size(), 2u);
  EXPECT_EQ(m.row(1).size(), 0u);
  EXPECT_EQ(dense(m, 0), cube(94, {3, 6000}));
}

TEST(CubeMatrix, RestrictToDropsClashingRowsAndTheCubesLiterals) {
  CubeMatrix m = matrix(2, {{0, 1}, {-1, 2}, {0, 100}});
  CubeMatrix r = m.restrict_to(cube(2, {0}).data());
  ASSERT_EQ(r.rows(), 2u);
  EXPECT_EQ(dense(r, 0), cube(2, {1}));
  EXPECT_EQ(dense(r, 1), cube(2, {100}));
}

TEST(CubeMatrix, RestrictRowsKeepsTheRowsNotBlocked) {
  CubeMatrix m = matrix(1, {{0, 1}, {2}, {0, 3}});
  std::vector<Word> blocked = {0b010};
  CubeMatrix r = m.restrict_rows(blocked.data(), cube(1, {0}).data());
  ASSERT_EQ(r.rows(), 2u);
  EXPECT_EQ(dense(r, 0), cube(1, {1}));
  EXPECT_EQ(dense(r, 1), cube(1, {3}));
}

TEST(CubeMatrix, WithoutDropsRowsHoldingALiteralOfTheMask) {
  CubeMatrix m = matrix(1, {{0, 1}, {-1, 2}, {2}});
  CubeMatrix r = m.without(cube(1, {-1}).data());
  ASSERT_EQ(r.rows(), 2u);
  EXPECT_EQ(dense(r, 1), cube(1, {2}));
}

TEST(CubeMatrix, LiteralsTellsOfAnEmptyRow) {
  std::vector<Word> present(2, 0);
  EXPECT_FALSE(matrix(1, {{0}, {-2}}).literals(present.data()));
  EXPECT_EQ(present, cube(1, {0, -2}));
  EXPECT_TRUE(matrix(1, {{0}, {}}).literals(present.data()));
}

TEST(CubeMatrix, BlockUnateBlocksRowsOfOnePolarityVariablesUntilNoneIsLeft) {
  // rows: {0,1} {!0,1} {!1,2}. Outside the empty cube, 2 is unate: row 2 goes; then 1 is
  // unate: rows 0 and 1 go too.
  CubeMatrix m = matrix(1, {{0, 1}, {-1, 1}, {-2, 2}});
  std::vector<Word> blocked(1, 0);
  m.block_unate(blocked, cube(1, {}).data());
  EXPECT_EQ(blocked[0], 0b111u);
  // {0} {!0}: binate, nothing is blocked.
  std::vector<Word> none(1, 0);
  matrix(1, {{0}, {-1}}).block_unate(none, cube(1, {}).data());
  EXPECT_EQ(none[0], 0u);
}

TEST(CubeMatrix, LoosenKeepsEveryRowClashingAndEveryLiteralNeeded) {
  std::mt19937 rng(7);
  for (int round = 0; round < 200; ++round) {
    const std::size_t w = 2, vars = 70;
    CubeMatrix m(w);
    std::vector<Word> c(2 * w, 0);
    for (std::size_t v = 0; v < vars; ++v)
      if (rng() % 2) set_bit(c.data(), rng() % 2 ? v : 64 * w + v);
    for (int r = 0; r < 12; ++r) {
      std::vector<Word> row(2 * w, 0);
      for (int k = 0; k < 3; ++k) {
        const std::size_t v = rng() % vars;
        set_bit(row.data(), rng() % 2 ? v : 64 * w + v);
      }
      if (clash(row.data(), c.data(), w) && !(row[0] & row[2]) && !(row[1] & row[3])) m.add(row.data());
    }
    m.loosen(c.data());
    for (std::size_t i = 0; i < m.rows(); ++i) EXPECT_TRUE(clash(dense(m, i).data(), c.data(), w));
    for_each_bit(c.data(), 2 * w, [&](std::size_t l) {  // each literal left is some row's only clash
      std::vector<Word> less = c;
      less[l / 64] &= ~(Word(1) << (l % 64));
      bool some_row_lost = false;
      for (std::size_t i = 0; i < m.rows(); ++i) some_row_lost |= !clash(dense(m, i).data(), less.data(), w);
      EXPECT_TRUE(some_row_lost) << "round " << round << ": literal " << l << " could go";
    });
  }
}

TEST(Columns, ClashingFindsTheRowsHoldingANegationAcrossGrownColumns) {
  CubeMatrix m(1);
  for (int i = 0; i < 130; ++i) m.add(cube(1, {i % 2 ? 5 : -6}).data());
  Columns c(m);
  EXPECT_EQ(c.rows(), 130u);
  c.add(cube(1, {-6}).data());
  std::vector<Word> hit = c.clashing(cube(1, {5}).data());  // rows holding !5: the even ones and 130
  for (std::size_t i = 0; i <= 130; ++i) EXPECT_EQ(has_bit(hit.data(), i), i % 2 == 0) << i;
  EXPECT_TRUE(c.any_free(hit));
  std::vector<Word> all(c.row_words(), ~Word(0));
  EXPECT_FALSE(c.any_free(all));
}

TEST(Tautology, DecidesSmallCasesAndAWitnessMeetsNoRow) {
  Deadline deadline{std::chrono::milliseconds(10'000)};
  TautologyCheck t(1, deadline);
  EXPECT_TRUE(t.holds(matrix(1, {{0}, {-1}})));
  EXPECT_TRUE(t.holds(matrix(1, {{}})));
  EXPECT_FALSE(t.holds(matrix(1, {})));
  std::vector<Word> witness;
  CubeMatrix m = matrix(1, {{0, 1}, {-1}, {-2, 2}});
  EXPECT_FALSE(t.holds(m, &witness));
  for (std::size_t i = 0; i < m.rows(); ++i) EXPECT_TRUE(clash(dense(m, i).data(), witness.data(), 1));
  EXPECT_EQ(t.calls(), 4u);
}

// Random disjunctions over 6 variables against their truth tables.
TEST(Tautology, AgreesWithBruteForce) {
  Deadline deadline{std::chrono::milliseconds(10'000)};
  TautologyCheck t(1, deadline);
  std::mt19937 rng(11);
  int tautologies = 0;
  for (int round = 0; round < 2000; ++round) {
    CubeMatrix m(1);
    std::vector<std::vector<Word>> rows;
    for (std::size_t r = 0, n = 1 + rng() % 12; r < n; ++r) {
      std::vector<Word> row(2, 0);
      for (std::size_t v = 0; v < 6; ++v)
        if (rng() % 3 == 0) set_bit(row.data(), rng() % 2 ? v : 64 + v);
      m.add(row.data());
      rows.push_back(row);
    }
    bool every = true;
    for (unsigned s = 0; s < 64 && every; ++s) {
      std::vector<Word> state = {Word(s), Word(~s & 63)};
      bool some = false;
      for (const auto& row : rows) some |= is_subset(row.data(), state.data(), 2);
      every = some;
    }
    std::vector<Word> witness;
    ASSERT_EQ(t.holds(m, &witness), every) << "round " << round;
    if (!every) {
      for (const auto& row : rows) EXPECT_TRUE(clash(row.data(), witness.data(), 1)) << "round " << round;
    }
    tautologies += every;
  }
  EXPECT_GT(tautologies, 100);  // both answers are exercised
}

}  // namespace
}  // namespace cbt
