#include "core/minimize/cube_matrix.hpp"

#include <algorithm>
#include <bit>
#include <cassert>

namespace cbt {

void CubeMatrix::add(const Word* cube) {
  for (std::size_t k = 0; k < w_; ++k)
    if (cube[k] | cube[w_ + k]) chunks_.push_back({static_cast<std::uint32_t>(k), cube[k], cube[w_ + k]});
  start_.push_back(static_cast<std::uint32_t>(chunks_.size()));
}

// Appends row i of `from` to this matrix, with the literals of q removed (q may be null).
void CubeMatrix::append(const CubeMatrix& from, std::size_t i, const Word* q) {
  for (const Chunk& c : from.row(i)) {
    Chunk r = c;
    if (q) r.pos &= ~q[c.word], r.neg &= ~q[w_ + c.word];
    if (r.pos | r.neg) chunks_.push_back(r);
  }
  start_.push_back(static_cast<std::uint32_t>(chunks_.size()));
}

// The rows for which keep(i, row) holds, with the literals of q removed (q may be null).
template <class Keep>
CubeMatrix CubeMatrix::filtered(const Word* q, Keep keep) const {
  CubeMatrix out(w_);
  out.chunks_.reserve(chunks_.size());
  out.start_.reserve(start_.size());
  for (std::size_t i = 0; i < rows(); ++i)
    if (keep(i, row(i))) out.append(*this, i, q);
  return out;
}

CubeMatrix CubeMatrix::restrict_to(const Word* q) const {
  return filtered(q, [&](std::size_t, std::span<const Chunk> r) {
    return std::none_of(r.begin(), r.end(),
                        [&](const Chunk& c) { return (c.pos & q[w_ + c.word]) | (c.neg & q[c.word]); });
  });
}

// Most rows are blocked where the minimizer calls this, so the free ones are found a word of
// the bit set at a time.
CubeMatrix CubeMatrix::restrict_rows(const Word* blocked, const Word* q) const {
  CubeMatrix out(w_);
  for (std::size_t k = 0; 64 * k < rows(); ++k)
    for (Word free = ~blocked[k] & low_bits(rows(), k); free; free &= free - 1)
      out.append(*this, 64 * k + static_cast<std::size_t>(std::countr_zero(free)), q);
  return out;
}

CubeMatrix CubeMatrix::without(const Word* mask) const {
  return filtered(nullptr, [&](std::size_t, std::span<const Chunk> r) {
    return std::none_of(r.begin(), r.end(),
                        [&](const Chunk& c) { return (c.pos & mask[c.word]) | (c.neg & mask[w_ + c.word]); });
  });
}

bool CubeMatrix::literals(Word* present) const {
  bool empty_row = false;
  for (std::size_t i = 0; i < rows(); ++i) {
    empty_row = empty_row || start_[i] == start_[i + 1];
    for (const Chunk& c : row(i)) present[c.word] |= c.pos, present[w_ + c.word] |= c.neg;
  }
  return empty_row;
}

void CubeMatrix::block_unate(std::vector<Word>& blocked, const Word* cube) const {
  assert(blocked.size() >= words_for(rows()));
  std::vector<Word> present(2 * w_), unate(2 * w_);
  for (bool changed = true; changed;) {
    std::fill(present.begin(), present.end(), 0);
    for (std::size_t i = 0; i < rows(); ++i)
      if (!has_bit(blocked.data(), i))
        for (const Chunk& c : row(i)) present[c.word] |= c.pos, present[w_ + c.word] |= c.neg;
    changed = false;
    for (std::size_t k = 0; k < w_; ++k) {
      const Word outside = ~cube[k] & ~cube[w_ + k];
      unate[k] = present[k] & ~present[w_ + k] & outside;
      unate[w_ + k] = present[w_ + k] & ~present[k] & outside;
      changed = changed || unate[k] || unate[w_ + k];
    }
    if (!changed) return;
    for (std::size_t i = 0; i < rows(); ++i) {
      const std::span<const Chunk> r = row(i);
      if (!has_bit(blocked.data(), i) && std::any_of(r.begin(), r.end(), [&](const Chunk& c) {
            return (c.pos & unate[c.word]) | (c.neg & unate[w_ + c.word]);
          }))
        set_bit(blocked.data(), i);
    }
  }
}

void CubeMatrix::loosen(Word* cube) const {
  // holder[first[l] .. first[l + 1]): the rows holding the negation of literal l of the cube
  // (by counting sort: a loosened cube may have thousands of literals); against[i]: how many
  // literals of the cube row i clashes with; needed: literals some row clashes with alone.
  const std::size_t literals = 128 * w_;
  std::vector<std::uint32_t> first(literals + 1, 0), holder, against(rows(), 0);
  std::vector<Word> needed(2 * w_, 0);
  auto each_clash = [&](auto f) {
    for (std::size_t i = 0; i < rows(); ++i)
      for (const Chunk& c : row(i)) {
        const Word on_pos = c.neg & cube[c.word], on_neg = c.pos & cube[w_ + c.word];
        for_each_bit(&on_pos, 1, [&](std::size_t b) { f(64 * c.word + b, i); });
        for_each_bit(&on_neg, 1, [&](std::size_t b) { f(64 * (w_ + c.word) + b, i); });
      }
  };
  each_clash([&](std::size_t l, std::size_t i) { ++first[l + 1], ++against[i]; });
  for (std::size_t l = 0; l < literals; ++l) first[l + 1] += first[l];
  holder.resize(first[literals]);
  std::vector<std::uint32_t> next(first.begin(), first.end() - 1);
  each_clash([&](std::size_t l, std::size_t i) { holder[next[l]++] = static_cast<std::uint32_t>(i); });
  auto sole = [&](std::size_t i) {
    for (const Chunk& c : row(i))
      needed[c.word] |= c.neg & cube[c.word], needed[w_ + c.word] |= c.pos & cube[w_ + c.word];
  };
  for (std::size_t i = 0; i < rows(); ++i) {
    assert(against[i] > 0 && "loosen: every row must clash with the cube");
    if (against[i] == 1) sole(i);
  }
  for (std::size_t k = 2 * w_; k-- > 0;)
    for (Word x = cube[k] & ~needed[k]; x; x &= x - 1) {
      const Word bit = x & (~x + 1);
      if (needed[k] & bit) continue;  // became needed while this word was walked
      cube[k] &= ~bit;
      const std::size_t l = 64 * k + static_cast<std::size_t>(std::countr_zero(bit));
      for (std::uint32_t h = first[l]; h < first[l + 1]; ++h)
        if (--against[holder[h]] == 1) sole(holder[h]);
    }
}

}  // namespace cbt
