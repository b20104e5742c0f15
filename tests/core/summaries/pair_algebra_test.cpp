// The pair algebra of the summaries: composition, reduction.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <stdexcept>

#include "core/summaries/pair_algebra.hpp"

namespace cbt {
namespace {

TEST(PairAlgebra, ReductionMergesPairsThatDifferInOneVariableOfR) {
  Deadline deadline{std::chrono::milliseconds(10'000)};
  Stats stats;
  PairAlgebra algebra(1, deadline, stats);
  algebra.set_limit(100);
  PairSet s(1);
  // (x & v, {}) and (x & !v, {}) merge into (x, {}); (x & y & v, {}) is inside (x & v, {}).
  auto row = [](Word pos, Word neg) { return std::vector<Word>{pos, neg, 0, 0}; };
  s.insert(row(0b011, 0).data());
  s.insert(row(0b001, 0b010).data());
  s.insert(row(0b111, 0).data());
  std::optional<PairSet> r = algebra.reduced(std::move(s));
  ASSERT_TRUE(r);
  ASSERT_EQ(r->live(), 1u);
  EXPECT_EQ(std::vector<Word>(r->row(0), r->row(0) + 4), row(0b001, 0));
  EXPECT_EQ(stats.summary_pairs, 1u);
}

// The distinct rows of s, sorted.
std::vector<std::vector<Word>> rows_of(const PairSet& s) {
  std::vector<std::vector<Word>> rows;
  for (std::size_t i = 0; i < s.rows(); ++i)
    if (s.alive(i)) rows.emplace_back(s.row(i), s.row(i) + 4 * s.words());
  std::sort(rows.begin(), rows.end());
  rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
  return rows;
}

// A group of pairs with one effect, far larger than those compared pair by pair, whose r's hold
// each variable in one polarity only (so no two merge), over variables that straddle a word
// boundary when w is 2: what is kept is exactly the r's with no other r inside them.
void expect_large_group_reduced(std::size_t w) {
  Deadline deadline{std::chrono::milliseconds(10'000)};
  Stats stats;
  PairAlgebra algebra(w, deadline, stats);
  algebra.set_limit(10'000);
  const std::vector<std::size_t> vars = w == 1
                                            ? std::vector<std::size_t>{0, 5, 9, 17, 30, 41, 52, 63, 2, 11, 12, 13}
                                            : std::vector<std::size_t>{56, 58, 59, 60, 61, 62, 63, 64, 65, 66, 70, 100};
  std::mt19937_64 rng(w);
  PairSet s(w);
  for (int i = 0; i < 400; ++i) {  // r's of 4 and of 6 literals: many keep, many go
    std::vector<Word> row(4 * w, 0);
    std::vector<std::size_t> order = vars;
    std::shuffle(order.begin(), order.end(), rng);
    for (int k = 0; k < (i % 2 ? 4 : 6); ++k) set_bit(row.data() + (order[k] % 2 ? w : 0), order[k]);
    s.insert(row.data());
  }
  const std::vector<std::vector<Word>> given = rows_of(s);
  std::vector<std::vector<Word>> minimal;
  for (const std::vector<Word>& r : given)
    if (std::none_of(given.begin(), given.end(),
                     [&](const std::vector<Word>& q) { return q != r && is_subset(q.data(), r.data(), 2 * w); }))
      minimal.push_back(r);
  ASSERT_GT(minimal.size(), 16u);
  ASSERT_LT(minimal.size(), given.size());
  std::optional<PairSet> r = algebra.reduced(s);
  ASSERT_TRUE(r);
  EXPECT_EQ(rows_of(*r), minimal);
  EXPECT_EQ(r->live(), minimal.size());
}

TEST(PairAlgebra, ReductionOfALargeGroupKeepsExactlyThePairsWithNoOtherInside) {
  expect_large_group_reduced(1);
  expect_large_group_reduced(2);
}

TEST(PairAlgebra, ComposeReadsThroughEarlierEffectsAndDropsClashes) {
  Deadline deadline{std::chrono::milliseconds(10'000)};
  Stats stats;
  PairAlgebra algebra(1, deadline, stats);
  algebra.set_limit(100);
  PairSet a(1), b(1);
  const std::vector<Word> writes_x = {0, 0, 0b01, 0};  // ({}, x)
  const std::vector<Word> reads_x_and_y = {0b11, 0, 0, 0};
  const std::vector<Word> reads_not_x = {0, 0b01, 0, 0};
  a.insert(writes_x.data());
  b.insert(reads_x_and_y.data());
  b.insert(reads_not_x.data());
  const std::vector<Word> live = {~Word(0)};
  std::optional<PairSet> c = algebra.compose(a, b, live.data());
  ASSERT_TRUE(c);
  ASSERT_EQ(c->live(), 1u);  // x written, so only y is required; !x cannot follow
  EXPECT_EQ(std::vector<Word>(c->row(0), c->row(0) + 4), (std::vector<Word>{0b10, 0, 0b01, 0}));
}

TEST(PairAlgebra, AfterWorkCallsItsFunctionOnceWhenThatMuchWorkHasBeenCounted) {
  Deadline deadline{std::chrono::milliseconds(10'000)};
  Stats stats;
  PairAlgebra algebra(1, deadline, stats);
  auto work = [&](int thousands) {
    for (int i = 0; i < thousands; ++i) algebra.tick(1000);
  };
  int calls = 0;
  algebra.after_work(100'000, [&] { ++calls; });
  work(90);
  EXPECT_EQ(calls, 0);
  work(200);
  EXPECT_EQ(calls, 1);
  algebra.after_work(0, [] { throw std::runtime_error("stop"); });
  EXPECT_THROW(work(100), std::runtime_error);
}

}  // namespace
}  // namespace cbt
