#include "core/minimize/columns.hpp"

#include <algorithm>

namespace cbt {

Columns::Columns(const CubeMatrix& m) : literals_(128 * m.words()) {
  for (std::size_t i = 0; i < m.rows(); ++i) {
    if (rows_ == 64 * capacity_) grow();
    for (const Chunk& c : m.row(i)) {
      for_each_bit(&c.pos, 1, [&](std::size_t b) { add_literal(64 * c.word + b); });
      for_each_bit(&c.neg, 1, [&](std::size_t b) { add_literal(literals_ / 2 + 64 * c.word + b); });
    }
    ++rows_;
  }
}

void Columns::add(const Word* cube) {
  if (rows_ == 64 * capacity_) grow();
  for_each_bit(cube, literals_ / 64, [&](std::size_t l) { add_literal(l); });
  ++rows_;
}

void Columns::add_literal(std::size_t literal) { bits_[literal * capacity_ + rows_ / 64] |= Word(1) << (rows_ % 64); }

std::vector<Word> Columns::clashing(const Word* cube) const {
  std::vector<Word> out(row_words(), 0);
  for_each_bit(cube, literals_ / 64, [&](std::size_t l) {
    const Word* c = column(negation(l));
    for (std::size_t k = 0; k < out.size(); ++k) out[k] |= c[k];
  });
  return out;
}

bool Columns::any_free(const std::vector<Word>& blocked) const {
  for (std::size_t k = 0; k < row_words(); ++k)
    if (~blocked[k] & low_bits(rows_, k)) return true;
  return false;
}

void Columns::grow() {
  const std::size_t capacity = std::max<std::size_t>(1, 2 * capacity_);
  std::vector<Word> bits(literals_ * capacity, 0);
  for (std::size_t l = 0; l < literals_; ++l)
    std::copy_n(bits_.data() + l * capacity_, capacity_, bits.data() + l * capacity);
  bits_ = std::move(bits);
  capacity_ = capacity;
}

}  // namespace cbt
