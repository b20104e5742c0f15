// PairSet: summary pairs as rows found by content, across erasures and growth.
#include <gtest/gtest.h>

#include <random>
#include <set>
#include <vector>

#include "core/pair_set.hpp"

namespace cbt {
namespace {

TEST(PairSet, AnEqualRowIsFoundAndNotAddedTwice) {
  PairSet s(1);
  const std::vector<Word> a = {1, 0, 2, 0}, b = {1, 0, 0, 2};
  EXPECT_EQ(s.find(a.data()), PairSet::npos);
  EXPECT_TRUE(s.insert(a.data()));
  EXPECT_FALSE(s.insert(a.data()));
  EXPECT_TRUE(s.insert(b.data()));
  EXPECT_EQ(s.find(a.data()), 0u);
  EXPECT_EQ(s.find(b.data()), 1u);
  EXPECT_EQ(s.live(), 2u);
  EXPECT_EQ(std::vector<Word>(s.row(1), s.row(1) + 4), b);
}

TEST(PairSet, AnErasedRowIsNotFoundAndMayBeAddedAgain) {
  PairSet s(1);
  const std::vector<Word> a = {5, 0, 0, 0};
  s.insert(a.data());
  s.erase(0);
  s.erase(0);  // twice is once
  EXPECT_EQ(s.live(), 0u);
  EXPECT_FALSE(s.alive(0));
  EXPECT_EQ(s.find(a.data()), PairSet::npos);
  EXPECT_TRUE(s.insert(a.data()));
  EXPECT_EQ(s.rows(), 2u);
  EXPECT_EQ(s.find(a.data()), 1u);
}

// Thousands of random wide rows, some repeated and some erased, against std::set.
TEST(PairSet, AgreesWithASetOfRowsThroughGrowthAndErasure) {
  const std::size_t w = 3;
  PairSet s(w);
  std::set<std::vector<Word>> reference;
  std::mt19937_64 rng(3);
  for (int k = 0; k < 20'000; ++k) {
    std::vector<Word> r(4 * w, 0);
    for (Word& x : r) x = rng() % 4;  // few values: many repeats
    if (k % 7 == 3 && s.find(r.data()) != PairSet::npos) {
      s.erase(s.find(r.data()));
      reference.erase(r);
      continue;
    }
    ASSERT_EQ(s.insert(r.data()), reference.insert(r).second) << k;
  }
  EXPECT_EQ(s.live(), reference.size());
  std::size_t alive = 0;
  for (std::size_t i = 0; i < s.rows(); ++i)
    if (s.alive(i)) {
      ++alive;
      EXPECT_TRUE(reference.count(std::vector<Word>(s.row(i), s.row(i) + 4 * w)));
    }
  EXPECT_EQ(alive, reference.size());
  for (const auto& r : reference) EXPECT_NE(s.find(r.data()), PairSet::npos);
  EXPECT_GT(s.bytes(), alive * 4 * w * sizeof(Word));
}

}  // namespace
}  // namespace cbt
