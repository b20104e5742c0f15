// Bit sets and bit cubes, the one representation the summaries and the minimizer share.
//
// A bit set is an array of 64-bit words; bit i is bit i % 64 of word i / 64. A bit cube over
// W words is 2W words: the positive literals in words [0, W), the negative ones in [W, 2W), so
// literal 64k + b is bit b of word k and the negation of literal l is l + 64W (or l - 64W).
// A well-formed cube never holds a variable with both polarities.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>

namespace cbt {

using Word = std::uint64_t;

inline bool has_bit(const Word* set, std::size_t i) { return set[i / 64] >> (i % 64) & 1; }
inline void set_bit(Word* set, std::size_t i) { set[i / 64] |= Word(1) << (i % 64); }
inline std::size_t words_for(std::size_t bits) { return (bits + 63) / 64; }

// The bits of word k that stand for indices below n.
inline Word low_bits(std::size_t n, std::size_t k) {
  return n - 64 * k >= 64 ? ~Word(0) : (Word(1) << (n - 64 * k)) - 1;
}

// Calls f(i) for every set bit i of the `words` words at `set`, in increasing order.
template <class F>
void for_each_bit(const Word* set, std::size_t words, F f) {
  for (std::size_t k = 0; k < words; ++k)
    for (Word x = set[k]; x; x &= x - 1) f(64 * k + static_cast<std::size_t>(std::countr_zero(x)));
}

// The set bits of x. Without -mpopcnt (Debian's x86-64 baseline) std::popcount is a call into
// libgcc, 4% of a summary's instructions; the same sum by halves inlines.
inline std::size_t popcount(Word x) {
#ifdef __POPCNT__
  return static_cast<std::size_t>(std::popcount(x));
#else
  x -= (x >> 1) & 0x5555555555555555ULL;
  x = (x & 0x3333333333333333ULL) + ((x >> 2) & 0x3333333333333333ULL);
  x = (x + (x >> 4)) & 0x0f0f0f0f0f0f0f0fULL;
  return static_cast<std::size_t>((x * 0x0101010101010101ULL) >> 56);
#endif
}

inline std::size_t count_bits(const Word* set, std::size_t words) {
  std::size_t n = 0;
  for (std::size_t k = 0; k < words; ++k) n += popcount(set[k]);
  return n;
}

// Whether every bit of `small` is set in `big`.
inline bool is_subset(const Word* small, const Word* big, std::size_t words) {
  for (std::size_t k = 0; k < words; ++k)
    if (small[k] & ~big[k]) return false;
  return true;
}

// Whether the bit sets a and b share a bit.
inline bool meets(const Word* a, const Word* b, std::size_t words) {
  for (std::size_t k = 0; k < words; ++k)
    if (a[k] & b[k]) return true;
  return false;
}

// Whether two bit cubes over w words share no state: one holds the negation of a literal of
// the other.
inline bool clash(const Word* a, const Word* b, std::size_t w) {
  for (std::size_t k = 0; k < w; ++k)
    if ((a[k] & b[w + k]) | (a[w + k] & b[k])) return true;
  return false;
}

}  // namespace cbt
