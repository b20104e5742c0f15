// A set of summary pairs (r, e) (core/summaries/plans_summary.hpp) as rows of 4W words: the bit cube r
// (words 0..2W-1, core/summaries/bits.hpp), then the bit cube e (2W..4W-1). Each row is stored after its
// hash, all in one buffer (none on the heap for a pair or two, and a scan reads a row's hash
// beside it). Rows are appended, erased by their hash, and found by content: by a scan while
// the set holds at most kLinearRows rows (most summaries hold a few), then through open
// addressing with linear probing (an erased row leaves its slot by backward shifting); row
// indices stay valid until the set is copied into a new one.
#pragma once

#include <cstdint>
#include <vector>

#include "core/summaries/bits.hpp"
#include "core/summaries/word_buffer.hpp"

namespace cbt {

class PairSet {
 public:
  static constexpr std::size_t npos = ~std::size_t(0);
  static constexpr std::size_t kLinearRows = 8;

  explicit PairSet(std::size_t w) : w_(w) {}
  std::size_t words() const { return w_; }
  std::size_t rows() const { return data_.size() / stride(); }  // live or erased
  std::size_t live() const { return live_; }
  bool alive(std::size_t i) const { return hash_of(i) != kErased; }
  const Word* row(std::size_t i) const { return data_.data() + i * stride() + 1; }

  std::size_t find(const Word* r) const;  // a live row equal to r, or npos
  bool insert(const Word* r);             // adds r unless an equal live row exists; true when added
  void erase(std::size_t i);              // its slot is freed, so erased rows never lengthen a lookup
  void reserve(std::size_t rows);         // room for that many rows without reallocation
  std::size_t bytes() const { return data_.capacity() * sizeof(Word) + slots_.capacity() * 4; }

 private:
  std::size_t stride() const { return 4 * w_ + 1; }
  std::uint64_t hash_of(std::size_t i) const { return data_[i * stride()]; }
  std::size_t mask() const { return slots_.size() - 1; }
  std::uint64_t hash(const Word* r) const;
  std::size_t find(const Word* r, std::uint64_t key) const;
  void place(std::size_t i);
  void rehash();

  std::size_t w_;
  static constexpr std::uint64_t kErased = 0;  // the hash of an erased row; no row hashes to it
  WordBuffer data_;                            // per row: its hash, then its 4W words
  std::vector<std::uint32_t> slots_;           // row index + 1, 0 empty; none while rows() <= kLinearRows
  std::size_t live_ = 0;
};

// The set of one pair that requires nothing and writes nothing (over w words).
PairSet identity(std::size_t w);

// The variables (W words) that some live row of s requires (its r) or writes (its e).
std::vector<Word> required(const PairSet& s);
std::vector<Word> written(const PairSet& s);

// Whether some live row of s writes a variable outside `allowed` (W words; nullptr: none is
// allowed), and whether one writes a variable of `vars`: the questions written() answers most
// often, without building the set (they run once per node and child of the summaries).
bool writes_outside(const PairSet& s, const Word* allowed);
bool writes_any_of(const PairSet& s, const Word* vars);

// Whether a and b hold the same live rows.
bool same_pairs(const PairSet& a, const PairSet& b);

}  // namespace cbt
