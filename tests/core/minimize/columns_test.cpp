// Columns: which rows hold a literal, as bit columns that grow with the matrix.
#include <gtest/gtest.h>

#include "core/minimize/columns.hpp"
#include "tests/cube_rows.hpp"

namespace cbt {
namespace {

using test::cube;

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

}  // namespace
}  // namespace cbt
