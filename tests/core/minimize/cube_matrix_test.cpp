// CubeMatrix on its own: sparse rows, restriction, unate reduction, loosening.
#include <gtest/gtest.h>

#include <random>

#include "core/minimize/cube_matrix.hpp"
#include "tests/cube_rows.hpp"

namespace cbt {
namespace {

using test::cube;
using test::dense;
using test::matrix;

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

// Over more rows than one word of the blocked set holds: row i is kept iff bit i is clear.
TEST(CubeMatrix, RestrictRowsReadsEveryWordOfTheBlockedSet) {
  CubeMatrix m(1);
  for (int i = 0; i < 150; ++i) m.add(cube(1, {i % 60, 61}).data());
  std::vector<Word> blocked(words_for(150), 0);
  for (std::size_t i = 0; i < 150; ++i)
    if (i % 7 != 3) set_bit(blocked.data(), i);
  CubeMatrix r = m.restrict_rows(blocked.data(), cube(1, {61}).data());
  ASSERT_EQ(r.rows(), 21u);  // 3, 10, ..., 143
  for (std::size_t k = 0; k < r.rows(); ++k) EXPECT_EQ(dense(r, k), cube(1, {int(3 + 7 * k) % 60})) << k;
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

}  // namespace
}  // namespace cbt
