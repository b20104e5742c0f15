// Internal to core/: the minimizer's two phases and the bit numbering they share. minimize()
// (declared in core/internal.hpp) runs expand_to_primes, then drop_redundant.
//
// R is given as the disjunction D of an engine's cubes (exact: an engine returns only after
// covering all of R), so "cube q implies R" is "D restricted to q is a tautology"
// (core/minimize/tautology.hpp). Don't-care cubes (the states an assumption rules out,
// core/model/assumption.hpp) join D as rows that are never expanded nor dropped: the primes are then
// those of R | DC, and a prime is redundant when the others and DC cover it. Cubes become bit cubes over the variables
// D mentions, so restricting is word operations, not solver calls (why: bench/RESULTS.md, "Decisions measured along the
// way").
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "core/minimize/cube_matrix.hpp"
#include "core/minimize/tautology.hpp"
#include "core/model/deadline.hpp"
#include "core/model/model.hpp"
#include "core/summaries/bits.hpp"

namespace cbt {

// The variables some cube of D mentions, numbered 0..n-1 in order of first mention (in
// `cubes`, then in `also`).
class BitIndex {
 public:
  explicit BitIndex(const std::vector<Cube>& cubes, const std::vector<Cube>& also = {});
  std::size_t words() const { return w_; }  // W of the bit cubes, at least 1
  // The bit cube of c; literals of variables D does not mention are left out (they cannot
  // change whether a cube is covered).
  std::vector<Word> bits(const Cube& c) const;
  // The literal number of l (core/summaries/bits.hpp). Requires: D mentions l's variable.
  std::size_t literal(Lit l) const { return (l.positive ? 0 : 64 * w_) + bit_.at(l.cond); }
  CubeMatrix matrix(const std::vector<Cube>& cubes) const;
  Cube cube(const Word* bits) const;  // the literals of a bit cube (2W words), sorted

 private:
  std::unordered_map<CondId, std::size_t> bit_;
  std::vector<CondId> cond_;  // by bit
  std::size_t w_ = 1;
};

// Requires: the disjunction of `cubes` is R, no cube is empty, `index` was built from them and
// `dont_care`. Guarantees: prime implicants of R | DC, sorted and without duplicates, whose
// disjunction holds R (every cube given lies inside one of them). The empty cube comes back
// when R | DC is true.
std::vector<Cube> expand_to_primes(std::vector<Cube> cubes, const std::vector<Cube>& dont_care, const BitIndex& index,
                                   TautologyCheck& tautology, const Deadline& deadline);

// Requires: `primes` are implicants of R | DC whose disjunction holds R, none empty.
// Guarantees: a subset of them that, with DC, covers what all of them did, none covered by
// the others and DC.
std::vector<Cube> drop_redundant(std::vector<Cube> primes, const std::vector<Cube>& dont_care, const BitIndex& index,
                                 TautologyCheck& tautology, const Deadline& deadline);

}  // namespace cbt
