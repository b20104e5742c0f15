// TautologyCheck: whether the rows of a matrix cover every state, against brute force.
#include <gtest/gtest.h>

#include <random>

#include "core/minimize/tautology.hpp"
#include "tests/cube_rows.hpp"

namespace cbt {
namespace {

using test::dense;
using test::matrix;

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
