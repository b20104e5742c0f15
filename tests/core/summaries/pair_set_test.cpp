// PairSet: summary pairs as rows found by content, across erasures and growth.
#include <gtest/gtest.h>

#include <bit>
#include <random>
#include <set>
#include <vector>

#include "core/summaries/pair_set.hpp"

namespace cbt {
namespace {

// The rows' sizes are counted by core/summaries/bits.hpp's popcount, inlined without -mpopcnt.
TEST(Bits, PopcountCountsEverySetBit) {
  std::mt19937_64 rng(13);
  std::vector<Word> words = {0, 1, ~Word(0), Word(1) << 63, 0x5555555555555555ULL, 0xaaaaaaaaaaaaaaaaULL};
  for (int i = 0; i < 1000; ++i) words.push_back(rng() & rng());
  for (Word x : words) EXPECT_EQ(popcount(x), static_cast<std::size_t>(std::popcount(x))) << x;
  EXPECT_EQ(count_bits(words.data(), words.size()), [&] {
    std::size_t n = 0;
    for (Word x : words) n += static_cast<std::size_t>(std::popcount(x));
    return n;
  }());
}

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
