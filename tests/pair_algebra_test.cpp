// The pair algebra of the summaries: composition, reduction.
#include <gtest/gtest.h>

#include <stdexcept>

#include "core/pair_algebra.hpp"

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
