#include "core/summaries/word_buffer.hpp"

namespace cbt {

void WordBuffer::grow_to(std::size_t words) {
  Word* bigger = new Word[words];
  std::copy_n(data(), size_, bigger);
  release();
  data_ = bigger;
  capacity_ = words;
}

void WordBuffer::free_heap(Word* heap) { delete[] heap; }

}  // namespace cbt
