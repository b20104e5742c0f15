// A list of bit cubes (core/summaries/bits.hpp) over W words, each row stored as its nonzero words only.
//
// The minimizer's cubes are short next to the number of variables they range over (a prime
// of two literals among 6,000 variables is 2 of 188 words), so every pass over the rows costs
// their literals, not W: restricting a matrix of 4,000 such rows copies about 4,000 chunks.
// Rows keep the order they were added in; blocked sets (bit sets over the rows) index them.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/summaries/bits.hpp"

namespace cbt {

// One nonzero word k of a bit cube: its positive and negative literals there.
struct Chunk {
  std::uint32_t word = 0;
  Word pos = 0, neg = 0;
};

class CubeMatrix {
 public:
  explicit CubeMatrix(std::size_t words) : w_(words) {}
  std::size_t words() const { return w_; }
  std::size_t rows() const { return start_.size() - 1; }
  std::span<const Chunk> row(std::size_t i) const {
    return {chunks_.data() + start_[i], chunks_.data() + start_[i + 1]};
  }
  void add(const Word* cube);  // a dense cube of 2W words

  // The rows not clashing with the cube q, with q's literals removed.
  CubeMatrix restrict_to(const Word* q) const;
  // The rows whose bit in `blocked` is clear, with q's literals removed. Requires: every row
  // clashing with q is blocked.
  CubeMatrix restrict_rows(const Word* blocked, const Word* q) const;
  // The rows holding no literal of `mask` (a cube).
  CubeMatrix without(const Word* mask) const;

  // ORs every row's literals into the cube `present`; true when some row is empty.
  bool literals(Word* present) const;
  // Unate reduction on the rows not in `blocked`, restricted to `cube`: while some variable
  // outside the cube occurs in them with one polarity only, the rows holding it are blocked
  // too. The disjunction of the rows left is a tautology over the cube iff it was before.
  void block_unate(std::vector<Word>& blocked, const Word* cube) const;
  // Drops literals of `cube`, from the last one down, as long as every row still clashes with
  // it. Requires: every row clashes with the cube. Guarantees: it still does.
  void loosen(Word* cube) const;

 private:
  void append(const CubeMatrix& from, std::size_t i, const Word* q);
  template <class Keep>
  CubeMatrix filtered(const Word* q, Keep keep) const;
  std::size_t w_;
  std::vector<Chunk> chunks_;
  std::vector<std::uint32_t> start_{0};  // row i is chunks_[start_[i], start_[i + 1])
};

}  // namespace cbt
