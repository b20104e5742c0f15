// Bit-cube rows written by hand for the tests of CubeMatrix, Columns and TautologyCheck.
#pragma once

#include <initializer_list>
#include <vector>

#include "core/minimize/cube_matrix.hpp"
#include "core/summaries/bits.hpp"

namespace cbt::test {

// A bit cube over w words from literals written as +v / -(v+1).
inline std::vector<Word> cube(std::size_t w, std::initializer_list<int> lits) {
  std::vector<Word> c(2 * w, 0);
  for (int l : lits) set_bit(c.data(), l >= 0 ? std::size_t(l) : 64 * w + std::size_t(-l - 1));
  return c;
}

inline CubeMatrix matrix(std::size_t w, std::initializer_list<std::initializer_list<int>> rows) {
  CubeMatrix m(w);
  for (auto r : rows) m.add(cube(w, r).data());
  return m;
}

inline std::vector<Word> dense(const CubeMatrix& m, std::size_t i) {
  std::vector<Word> c(2 * m.words(), 0);
  for (const Chunk& k : m.row(i)) c[k.word] = k.pos, c[m.words() + k.word] = k.neg;
  return c;
}
}  // namespace cbt::test
