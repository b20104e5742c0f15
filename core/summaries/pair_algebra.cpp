#include "core/summaries/pair_algebra.hpp"

#include <algorithm>
#include <bit>
#include <numeric>
#include <utility>

namespace cbt {

void PairAlgebra::normalize(Word* row, const Word* live) const {
  for (std::size_t k = 0; k < w_; ++k) {
    row[2 * w_ + k] &= ~row[k] & live[k];
    row[3 * w_ + k] &= ~row[w_ + k] & live[k];
  }
}

// (r1, e1) ; (r2, e2) is (r1 & (r2 without what e1 wrote), e1 overridden by e2); it does not
// run when r2 reads the negation of what e1 wrote, or contradicts r1 where e1 wrote nothing.
std::optional<PairSet> PairAlgebra::compose(const PairSet& a, const PairSet& b, const Word* live) {
  PairSet out(w_);
  if (a.live() == 0 || b.live() == 0) return out;  // a failure set no run needs, say
  std::vector<Word>& row = row_;
  row.resize(4 * w_);
  const std::size_t w = w_;
  for (std::size_t i = 0; i < a.rows(); ++i) {
    if (!a.alive(i)) continue;
    const Word* x = a.row(i);
    for (std::size_t j = 0; j < b.rows(); ++j) {
      if (!b.alive(j)) continue;
      tick(4 * w_);
      const Word* y = b.row(j);
      bool runs = true;
      for (std::size_t k = 0; k < w && runs; ++k) {
        const Word written = x[2 * w + k] | x[3 * w + k];
        runs = !((y[k] & x[3 * w + k]) | (y[w + k] & x[2 * w + k]));
        const Word rp = y[k] & ~written, rn = y[w + k] & ~written;
        runs = runs && !((x[k] & rn) | (x[w + k] & rp));
        const Word overwritten = y[2 * w + k] | y[3 * w + k];
        row[k] = x[k] | rp;
        row[w + k] = x[w + k] | rn;
        row[2 * w + k] = (x[2 * w + k] & ~overwritten) | y[2 * w + k];
        row[3 * w + k] = (x[3 * w + k] & ~overwritten) | y[3 * w + k];
      }
      if (!runs) continue;
      normalize(row.data(), live);
      out.insert(row.data());
      if (too_big(out)) return std::nullopt;
    }
  }
  return reduced(std::move(out));
}

std::optional<PairSet> PairAlgebra::projected(const PairSet& s, const PairSet& after) {
  tick(2 * w_ * after.rows());
  return restricted(s, required(after).data());
}

std::optional<PairSet> PairAlgebra::restricted(const PairSet& s, const Word* read) {
  std::vector<Word> row(4 * w_);
  PairSet out(w_);
  for (std::size_t i = 0; i < s.rows(); ++i) {
    tick(12 * w_);
    if (!s.alive(i)) continue;
    std::copy_n(s.row(i), 4 * w_, row.begin());
    normalize(row.data(), read);
    out.insert(row.data());
  }
  return reduced(std::move(out));
}

bool PairAlgebra::absorb(PairSet& into, const PairSet& from) {
  for (std::size_t i = 0; i < from.rows(); ++i) {
    tick(8 * w_);
    if (from.alive(i)) into.insert(from.row(i));
  }
  return !too_big(into);
}

void PairAlgebra::tick(std::size_t words) {
  work_ += words;
  if (work_ < next_check_) return;
  next_check_ = work_ + kCheckWords;
  deadline_.throw_if_expired();
  if (due_ && work_ >= due_at_) std::exchange(due_, nullptr)();
}

bool PairAlgebra::too_big(const PairSet& s) const {
  return s.live() > kRawFactor * limit_ || s.live() * 4 * w_ * sizeof(Word) > kMaxSummaryBytes;
}

std::optional<PairSet> PairAlgebra::reduced(PairSet s) {
  if (s.live() > 1) {  // most sets hold one pair or none, which neither merges nor subsumes
    drop_subsumed(s);
    if (merge(s)) drop_subsumed(s);  // a merged pair may subsume others; unmerged, none is left
  }
  stats_.summary_pairs = std::max<std::uint64_t>(stats_.summary_pairs, s.live());
  if (s.live() > limit_) return std::nullopt;
  if (s.live() == s.rows()) return s;  // nothing erased: nothing to compact
  PairSet out(w_);
  out.reserve(s.live());
  for (std::size_t i = 0; i < s.rows(); ++i) {
    tick(8 * w_);
    if (s.alive(i)) out.insert(s.row(i));
  }
  return out;
}

// Until no pair merges: a merged pair is tried again, the two it replaced are erased. Whether
// any pair merged.
bool PairAlgebra::merge(PairSet& s) {
  const std::size_t live = s.live();
  std::vector<std::size_t>& work = work_rows_;
  work.resize(s.rows());
  std::iota(work.begin(), work.end(), std::size_t(0));
  partner_.resize(4 * w_);
  // a partner's r has the same variables, one of them negated: a row whose variables no other
  // live row has has none (most rows of a large set, where each has up to two lookups a literal)
  same_vars_.assign(std::bit_ceil(4 * s.rows()), Tally{});
  for (std::size_t i = 0; i < s.rows(); ++i)
    if (s.alive(i)) ++tally(s.row(i)).rows;
  while (!work.empty()) {
    const std::size_t i = work.back();
    work.pop_back();
    if (!s.alive(i)) continue;
    const std::size_t merged = merge_once(s, i);
    if (merged != PairSet::npos) work.push_back(merged);
  }
  return s.live() < live;
}

// Merges row i with the first partner found over a literal of its r; returns the row added
// (npos when none merged, or when the merged pair was there already).
std::size_t PairAlgebra::merge_once(PairSet& s, std::size_t i) {
  const Word* x = s.row(i);
  Tally& same = tally(x);
  if (same.rows < 2) return PairSet::npos;
  for (std::size_t k = 0; k < 2 * w_; ++k)
    for (Word bits = x[k]; bits; bits &= bits - 1) {
      tick(12 * w_);  // a copy and up to two lookups of a row
      const Word v = bits & (~bits + 1);
      const std::size_t j = partner(s, x, k, v);
      if (j == PairSet::npos || j == i) continue;
      std::vector<Word>& merged = row_;
      merged.resize(4 * w_);
      const Word* y = s.row(j);
      for (std::size_t q = 0; q < 4 * w_; ++q) merged[q] = x[q] | y[q];
      merged[k % w_] &= ~v;
      merged[w_ + k % w_] &= ~v;
      s.erase(i);
      s.erase(j);
      same.rows -= 2;
      if (!s.insert(merged.data())) return PairSet::npos;
      ++tally(merged.data()).rows;
      return s.rows() - 1;
    }
  return PairSet::npos;
}

// The live rows counted under the variables of r's cube (a hash of them: rows that share one
// by chance are only looked at for nothing). The table holds at most twice as many keys as the
// set had rows when merge began: each merge adds one.
PairAlgebra::Tally& PairAlgebra::tally(const Word* r) {
  Word key = 0x9e3779b97f4a7c15ULL;
  for (std::size_t k = 0; k < w_; ++k) key = (key ^ (r[k] | r[w_ + k])) * 0xbf58476d1ce4e5b9ULL;
  key = (key ^ (key >> 31)) | 1;  // never 0, the empty slot's key
  const std::size_t mask = same_vars_.size() - 1;
  for (std::size_t h = key & mask;; h = (h + 1) & mask) {
    Tally& t = same_vars_[h];
    if (t.key == key) return t;
    if (t.key == 0) {
      t.key = key;
      return t;
    }
  }
}

// The row that (x's r with v, bit v of word k of r, negated; an effect as the header allows)
// names, or npos.
std::size_t PairAlgebra::partner(const PairSet& s, const Word* x, std::size_t k, Word v) {
  // P/N: the offsets of v's polarity in r and of the other one.
  const std::size_t rP = k < w_ ? 0 : w_, rN = w_ - rP, word = k % w_;
  std::copy_n(x, 4 * w_, partner_.begin());
  partner_[rP + word] ^= v;
  partner_[rN + word] |= v;
  if (x[2 * w_ + rN + word] & v) {  // e1 sets v to the other polarity: e2 must leave it
    partner_[2 * w_ + rN + word] ^= v;
    return s.find(partner_.data());
  }
  // e1 leaves v: e2 leaves it (identity) or sets this polarity (constant)
  const std::size_t j = s.find(partner_.data());
  if (j != PairSet::npos) return j;
  partner_[2 * w_ + rP + word] |= v;
  return s.find(partner_.data());
}

// Drops a pair when another with the same e has an r that is a subset of its r. Within a group
// of equal e, pairs are visited from the smallest r up.
void PairAlgebra::drop_subsumed(PairSet& s) {
  const std::vector<std::size_t>& order = by_effect(s);
  const std::size_t w = w_;
  std::vector<std::size_t>& group = group_;
  for (std::size_t g = 0; g < order.size();) {
    const Word* e = s.row(order[g]) + 2 * w;
    group.clear();
    for (; g < order.size() && std::equal(e, e + 2 * w, s.row(order[g]) + 2 * w); ++g) group.push_back(order[g]);
    if (group.size() <= kDirectGroup)
      drop_subsumed_directly(s, group);
    else
      drop_subsumed_indexed(s, group);
  }
}

// The live rows, sorted by e, then by the size of r (kept in sizes_).
const std::vector<std::size_t>& PairAlgebra::by_effect(const PairSet& s) {
  const std::size_t w = w_;
  std::vector<std::size_t>& order = order_;
  order.clear();
  sizes_.assign(s.rows(), 0);
  for (std::size_t i = 0; i < s.rows(); ++i)
    if (s.alive(i)) {
      order.push_back(i);
      sizes_[i] = static_cast<int>(count_bits(s.row(i), 2 * w));
    }
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    tick(2 * w);
    const Word *x = s.row(a) + 2 * w, *y = s.row(b) + 2 * w;
    const auto by_e = std::lexicographical_compare_three_way(x, x + 2 * w, y, y + 2 * w);
    return by_e != 0 ? by_e < 0 : sizes_[a] < sizes_[b];
  });
  return order;
}

void PairAlgebra::drop_subsumed_directly(PairSet& s, const std::vector<std::size_t>& group) {
  for (std::size_t a = 1; a < group.size(); ++a)
    for (std::size_t b = 0; b < a && s.alive(group[a]); ++b)
      if (s.alive(group[b]) && inside(s, group[b], group[a])) s.erase(group[a]);
}

// In a large group each pair kept is filed under the literal of its r that is rarest in the
// group, so a pair is compared only with kept pairs filed under one of its own literals. The
// lists hold copies of the r's, so that a pair's comparisons read memory in order.
void PairAlgebra::drop_subsumed_indexed(PairSet& s, const std::vector<std::size_t>& group) {
  const std::size_t rw = 2 * w_;  // the words of an r
  frequency_.assign(128 * w_, 0);
  filed_.resize(128 * w_);
  for (std::size_t i : group) for_each_bit(s.row(i), rw, [&](std::size_t l) { ++frequency_[l]; });
  std::vector<std::size_t> used;
  for (std::size_t a = 0; a < group.size(); ++a) {
    const std::size_t i = group[a];
    const Word* r = s.row(i);
    bool covered = false;
    std::size_t compared = 0;  // words
    for_each_bit(r, rw, [&](std::size_t l) {
      const std::vector<Word>& kept = filed_[l];
      std::size_t k = 0;
      if (rw == 2)  // up to 64 conditions, the common case: the comparison in two words
        for (const Word p = ~r[0], n = ~r[1]; k < kept.size() && !covered; k += 2)
          covered = ((kept[k] & p) | (kept[k + 1] & n)) == 0;
      else
        for (; k < kept.size() && !covered; k += rw) covered = is_subset(kept.data() + k, r, rw);
      compared += k;
    });
    tick(compared);
    if (covered) {
      s.erase(i);
      continue;
    }
    if (sizes_[i] == 0) {  // an r of no literal: every later pair of the group is inside it
      for (std::size_t b = a + 1; b < group.size(); ++b) s.erase(group[b]);
      break;
    }
    std::size_t rarest = 0;
    std::uint32_t fewest = ~std::uint32_t(0);
    for_each_bit(r, rw, [&](std::size_t l) {
      if (frequency_[l] < fewest) fewest = frequency_[l], rarest = l;
    });
    if (filed_[rarest].empty()) used.push_back(rarest);
    filed_[rarest].insert(filed_[rarest].end(), r, r + rw);
  }
  for (std::size_t l : used) filed_[l].clear();
}

bool PairAlgebra::inside(const PairSet& s, std::size_t small, std::size_t big) {
  tick(2 * w_);
  return is_subset(s.row(small), s.row(big), 2 * w_);
}

}  // namespace cbt
