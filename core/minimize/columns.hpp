// The rows of a CubeMatrix by literal: column l is a bit set over the rows, bit i set when row
// i holds literal l (numbered as in core/summaries/bits.hpp). Which rows a cube clashes with, or which
// hold all of its literals, is then a few ORs and ANDs of columns instead of a pass over the
// rows. Rows are only ever added.
#pragma once

#include <vector>

#include "core/minimize/cube_matrix.hpp"
#include "core/summaries/bits.hpp"

namespace cbt {

class Columns {
 public:
  explicit Columns(const CubeMatrix& m);
  std::size_t rows() const { return rows_; }
  std::size_t row_words() const { return words_for(rows_); }
  const Word* column(std::size_t literal) const { return bits_.data() + literal * capacity_; }
  std::size_t negation(std::size_t literal) const {
    return literal < literals_ / 2 ? literal + literals_ / 2 : literal - literals_ / 2;
  }
  void add(const Word* cube);  // one more row, a dense cube
  // The rows clashing with `cube`: those holding the negation of one of its literals.
  std::vector<Word> clashing(const Word* cube) const;
  // Whether some row's bit in `blocked` (row_words() words) is clear.
  bool any_free(const std::vector<Word>& blocked) const;

 private:
  void add_literal(std::size_t literal);  // to the row being added
  void grow();

  std::size_t literals_;
  std::size_t rows_ = 0;
  std::size_t capacity_ = 0;  // words per column
  std::vector<Word> bits_;
};

}  // namespace cbt
