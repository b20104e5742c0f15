// A growable array of Words whose first kInline words live inside the object. A pair set holds
// one or two pairs most of the time (core/summaries/pair_set.hpp), and a heap block for each of them was
// a sixth of the summaries' instructions, in malloc and free.
#pragma once

#include <algorithm>
#include <cstddef>

#include "core/summaries/bits.hpp"

namespace cbt {

class WordBuffer {
 public:
  static constexpr std::size_t kInline = 10;  // two rows of a pair set over up to 64 conditions

  WordBuffer() = default;
  WordBuffer(const WordBuffer& other) { append(other.data(), other.size()); }
  WordBuffer(WordBuffer&& other) noexcept { take(other); }
  WordBuffer& operator=(const WordBuffer& other) {
    if (this != &other) {
      size_ = 0;
      append(other.data(), other.size());
    }
    return *this;
  }
  WordBuffer& operator=(WordBuffer&& other) noexcept {
    if (this != &other) {
      release();
      take(other);
    }
    return *this;
  }
  ~WordBuffer() { release(); }

  std::size_t size() const { return size_; }
  std::size_t capacity() const { return capacity_; }
  Word* data() { return data_; }
  const Word* data() const { return data_; }
  Word& operator[](std::size_t i) { return data()[i]; }
  Word operator[](std::size_t i) const { return data()[i]; }

  void reserve(std::size_t words) {
    if (words > capacity_) grow_to(words);
  }
  void push_back(Word x) { append(&x, 1); }
  void append(const Word* words, std::size_t n) {
    if (size_ + n > capacity_) grow_to(std::max(size_ + n, 2 * capacity_));
    std::copy_n(words, n, data() + size_);
    size_ += n;
  }

 private:
  // Out of line (core/summaries/word_buffer.cpp): inlined into a vector's destructor, g++ 12 takes the
  // inline words for the pointer freed (a false -Wfree-nonheap-object).
  void grow_to(std::size_t words);
  static void free_heap(Word* heap);
  bool on_heap() const { return data_ != inline_; }
  void release() {
    if (on_heap()) free_heap(data_);
    data_ = inline_;
    capacity_ = kInline;
  }
  // Moves other's words here (this holds none on the heap) and leaves other empty.
  void take(WordBuffer& other) {
    size_ = other.size_;
    if (other.on_heap()) {
      data_ = other.data_;
      capacity_ = other.capacity_;
      other.data_ = other.inline_;
      other.capacity_ = kInline;
    } else {
      std::copy_n(other.inline_, other.size_, inline_);
    }
    other.size_ = 0;
  }

  Word inline_[kInline];
  // inline_, or (owned) new Word[capacity_] once the words outgrow it: a row is read with one
  // load, not a branch on where it lives
  Word* data_ = inline_;
  std::size_t size_ = 0, capacity_ = kInline;
};

}  // namespace cbt
