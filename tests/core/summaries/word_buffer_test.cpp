// WordBuffer: the words stay what was appended across growth, copies and moves, whether they
// live inline or on the heap.
#include <gtest/gtest.h>

#include <utility>
#include <vector>

#include "core/summaries/word_buffer.hpp"

namespace cbt {
namespace {

// The i-th word the tests append: distinct, and never 0, which a fresh buffer might hold.
Word word_at(std::size_t i) { return Word(i * 7 + 1); }

WordBuffer filled(std::size_t n) {
  WordBuffer b;
  for (std::size_t i = 0; i < n; ++i) b.push_back(word_at(i));
  return b;
}

std::vector<Word> words_of(const WordBuffer& b) { return {b.data(), b.data() + b.size()}; }

std::vector<Word> expected(std::size_t n) {
  std::vector<Word> v;
  for (std::size_t i = 0; i < n; ++i) v.push_back(word_at(i));
  return v;
}

TEST(WordBuffer, KeepsItsWordsInlineThenOnTheHeapAcrossCopiesAndMoves) {
  for (const std::size_t n :
       {std::size_t(0), std::size_t(3), WordBuffer::kInline, WordBuffer::kInline + 1, std::size_t(1000)}) {
    const WordBuffer original = filled(n);
    ASSERT_EQ(words_of(original), expected(n)) << n;
    EXPECT_GE(original.capacity(), n);

    WordBuffer copy(original);
    EXPECT_EQ(words_of(copy), expected(n)) << n;
    EXPECT_NE(copy.data(), original.data());  // a copy never shares its words

    WordBuffer moved(std::move(copy));
    EXPECT_EQ(words_of(moved), expected(n)) << n;
    EXPECT_EQ(copy.size(), 0u);  // NOLINT(bugprone-use-after-move): a moved-from buffer is empty
    copy.push_back(5);           // and usable
    EXPECT_EQ(words_of(copy), std::vector<Word>{5});

    WordBuffer assigned = filled(2);
    assigned = original;
    EXPECT_EQ(words_of(assigned), expected(n)) << n;
    WordBuffer large = filled(500);
    large = std::move(assigned);
    EXPECT_EQ(words_of(large), expected(n)) << n;
    large = large;  // NOLINT(clang-diagnostic-self-assign-overloaded): self-assignment keeps the words
    EXPECT_EQ(words_of(large), expected(n)) << n;
  }
}

TEST(WordBuffer, AppendAndReserveGrowWithoutLosingWords) {
  WordBuffer b;
  const std::vector<Word> block(25, 9);
  b.append(block.data(), block.size());
  b.reserve(300);
  EXPECT_GE(b.capacity(), 300u);
  b.append(block.data(), 3);
  ASSERT_EQ(b.size(), 28u);
  for (std::size_t i = 0; i < b.size(); ++i) EXPECT_EQ(b[i], 9u) << i;
  b[27] = 4;
  EXPECT_EQ(std::as_const(b)[27], 4u);
}

}  // namespace
}  // namespace cbt
