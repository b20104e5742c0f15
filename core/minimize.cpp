// The minimizer both engines feed: an irredundant cover of R by prime implicants.
//
// R is given as the disjunction D of the engine's cubes (exact, since an engine returns only
// after covering all of R), so "cube q implies R" is "D restricted to q is a tautology". That
// is decided by Shannon expansion as in two-level logic minimizers: restrict D to q, and while
// the remaining cubes are not trivially a tautology (an empty cube) or trivially not one (no
// cube), drop the rows of unate variables (see tautology()), and split on the variable in
// most cubes. The splits are a worklist, not recursion, so no input size costs stack. Cubes are
// bit rows over the variables D mentions, so restricting is word operations; a solver call per
// question was 10-20x slower (bench/RESULTS.md).
//
// Expansion. A literal found necessary stays necessary in every smaller implicant (if Q\{l}
// leaves R, so does any superset of its states), so each literal is tried once. Cubes are
// expanded from the fewest literals up, and a cube inside a prime already found is skipped:
// the cover needs it no more, so the cost follows the primes, not the engine's cubes. Since the
// cube is an implicant, dropping l only asks whether the half with l negated is covered, and
// the rows of D that half does not contradict are found from per-literal columns (Columns).
// Redundancy. Cubes are tried from the most specific (most literals) down; a cube is dropped
// when the cubes still kept cover it.
#include <algorithm>
#include <bit>
#include <unordered_map>

#include "core/engines.hpp"

namespace cbt {
namespace {

// Row sets as bit sets of 64-bit words.
bool has_row(const std::vector<std::uint64_t>& set, std::size_t i) { return set[i / 64] >> (i % 64) & 1; }
void add_row(std::vector<std::uint64_t>& set, std::size_t i) { set[i / 64] |= std::uint64_t(1) << (i % 64); }
// The bits of word w that stand for rows 0..n-1.
std::uint64_t first_rows(std::size_t n, std::size_t w) {
  return n - 64 * w >= 64 ? ~std::uint64_t(0) : (std::uint64_t(1) << (n - 64 * w)) - 1;
}

// A set of cubes as rows of 2W words: W words of positive literals, then W of negative ones.
class CubeMatrix {
 public:
  explicit CubeMatrix(std::size_t words) : w_(words) {}
  std::size_t rows() const { return bits_.size() / (2 * w_); }
  std::size_t words() const { return w_; }
  const std::uint64_t* row(std::size_t i) const { return &bits_[i * 2 * w_]; }
  void add(const std::uint64_t* r) { bits_.insert(bits_.end(), r, r + 2 * w_); }
  // The rows not contradicting the cube `q` (2W words), with q's literals removed.
  CubeMatrix restrict_to(const std::uint64_t* q) const {
    CubeMatrix out(w_);
    out.bits_.reserve(bits_.size());
    for (std::size_t i = 0; i < rows(); ++i) {
      const std::uint64_t* x = row(i);
      bool contradicts = false;
      for (std::size_t k = 0; k < w_ && !contradicts; ++k)
        contradicts = (x[k] & q[w_ + k]) || (x[w_ + k] & q[k]);
      if (contradicts) continue;
      for (std::size_t k = 0; k < w_; ++k) out.bits_.push_back(x[k] & ~q[k]);
      for (std::size_t k = 0; k < w_; ++k) out.bits_.push_back(x[w_ + k] & ~q[w_ + k]);
    }
    return out;
  }

  // The rows whose bit in `blocked` is clear, with the literals of the cube `q` removed.
  CubeMatrix restrict_rows(const std::vector<std::uint64_t>& blocked, const std::uint64_t* q) const {
    CubeMatrix out(w_);
    std::size_t n = 0;
    for (std::size_t k = 0; k < blocked.size(); ++k) n += static_cast<std::size_t>(std::popcount(~blocked[k]));
    out.bits_.resize(std::min(n, rows()) * 2 * w_);
    std::uint64_t* to = out.bits_.data();
    for (std::size_t k = 0; k < blocked.size(); ++k)
      for (std::uint64_t free = ~blocked[k]; free; free &= free - 1) {
        std::size_t i = 64 * k + static_cast<std::size_t>(std::countr_zero(free));
        if (i >= rows()) break;
        for (std::size_t c = 0; c < 2 * w_; ++c) *to++ = row(i)[c] & ~q[c];
      }
    out.bits_.resize(static_cast<std::size_t>(to - out.bits_.data()));
    return out;
  }

  // Drops literals of `cube` (2W words) as long as every row still contradicts it, from the
  // last literal down; the rows must contradict it to begin with.
  void loosen(std::vector<std::uint64_t>& cube) const {
    std::vector<int> against(rows(), 0);  // how many literals of cube each row contradicts
    std::vector<std::uint64_t> needed(2 * w_, 0);  // literals some row contradicts alone
    auto sole = [&](std::size_t i) {
      for (std::size_t k = 0; k < w_; ++k) {
        needed[k] |= row(i)[w_ + k] & cube[k];
        needed[w_ + k] |= row(i)[k] & cube[w_ + k];
      }
    };
    for (std::size_t i = 0; i < rows(); ++i) {
      for (std::size_t k = 0; k < w_; ++k)
        against[i] += std::popcount((row(i)[k] & cube[w_ + k]) | (row(i)[w_ + k] & cube[k]));
      if (against[i] == 1) sole(i);
    }
    for (std::size_t k = 2 * w_; k-- > 0;)
      for (std::uint64_t x = cube[k]; x; x &= x - 1) {
        const std::uint64_t bit = x & (~x + 1);
        if (needed[k] & bit) continue;
        cube[k] &= ~bit;
        const std::size_t other = k < w_ ? k + w_ : k - w_;  // rows holding the negation
        for (std::size_t i = 0; i < rows(); ++i)
          if ((row(i)[other] & bit) && --against[i] == 1) sole(i);
      }
  }

  // The rows with no literal in `mask` (2W words).
  CubeMatrix without(const std::uint64_t* mask) const {
    CubeMatrix out(w_);
    out.bits_.reserve(bits_.size());
    for (std::size_t i = 0; i < rows(); ++i) {
      const std::uint64_t* x = row(i);
      bool hit = false;
      for (std::size_t k = 0; k < 2 * w_ && !hit; ++k) hit = x[k] & mask[k];
      if (!hit) out.add(x);
    }
    return out;
  }

 private:
  std::size_t w_;
  std::vector<std::uint64_t> bits_;
};

// The same rows by literal: column l is a bit set over the rows, bit i set when row i holds
// literal l (literal 64k + b is bit b of word k of a row). Which rows a cube contradicts or
// implies is then a few ORs and ANDs of columns instead of a pass over every row.
class Columns {
 public:
  explicit Columns(const CubeMatrix& m) : literals_(128 * m.words()) {
    for (std::size_t i = 0; i < m.rows(); ++i) add(m.row(i));
  }
  std::size_t row_words() const { return (rows_ + 63) / 64; }
  // The rows sharing no state with `cube` (2W words): those holding the negation of one of
  // its literals.
  std::vector<std::uint64_t> contradicting(const std::uint64_t* cube) const {
    std::vector<std::uint64_t> out(row_words(), 0);
    for (std::size_t k = 0; k < literals_ / 64; ++k)
      for (std::uint64_t x = cube[k]; x; x &= x - 1) {
        const std::uint64_t* c = column(negation(64 * k + static_cast<std::size_t>(std::countr_zero(x))));
        for (std::size_t w = 0; w < out.size(); ++w) out[w] |= c[w];
      }
    return out;
  }
  // Whether some row's bit in `blocked` is clear.
  bool any_free(const std::vector<std::uint64_t>& blocked) const {
    for (std::size_t w = 0; w < row_words(); ++w)
      if (~blocked[w] & row_mask(w)) return true;
    return false;
  }
  // Unate reduction on the rows of m (whose columns these are) not in `blocked`, restricted
  // to `cube`: while a variable outside the cube occurs in them with one polarity only, its
  // rows are blocked too (the rest is a tautology iff the rows were). The rows left free are
  // few, so their literals are ORed from the rows themselves.
  void block_unate(const CubeMatrix& m, std::vector<std::uint64_t>& blocked, const std::uint64_t* cube) const {
    const std::size_t w = literals_ / 128;
    std::vector<std::uint64_t> present(2 * w);
    for (bool changed = true; changed;) {
      std::fill(present.begin(), present.end(), 0);
      for (std::size_t k = 0; k < row_words(); ++k)
        for (std::uint64_t free = ~blocked[k] & row_mask(k); free; free &= free - 1) {
          const std::uint64_t* r = m.row(64 * k + static_cast<std::size_t>(std::countr_zero(free)));
          for (std::size_t q = 0; q < 2 * w; ++q) present[q] |= r[q];
        }
      changed = false;
      for (std::size_t q = 0; q < 2 * w; ++q) {
        const std::size_t other = q < w ? q + w : q - w;
        for (std::uint64_t x = present[q] & ~present[other] & ~cube[q] & ~cube[other]; x; x &= x - 1) {
          const std::uint64_t* c = column(64 * q + static_cast<std::size_t>(std::countr_zero(x)));
          for (std::size_t k = 0; k < row_words(); ++k) blocked[k] |= c[k];
          changed = true;
        }
      }
    }
  }
  std::size_t negation(std::size_t l) const { return l < literals_ / 2 ? l + literals_ / 2 : l - literals_ / 2; }
  const std::uint64_t* column(std::size_t l) const { return bits_.data() + l * capacity_; }
  void add(const std::uint64_t* row) {
    if (rows_ == 64 * capacity_) grow();
    for (std::size_t k = 0; k < literals_ / 64; ++k)
      for (std::uint64_t x = row[k]; x; x &= x - 1)
        bits_[(64 * k + static_cast<std::size_t>(std::countr_zero(x))) * capacity_ + rows_ / 64] |=
            std::uint64_t(1) << (rows_ % 64);
    ++rows_;
  }

 private:
  void grow() {
    std::size_t capacity = std::max<std::size_t>(1, 2 * capacity_);
    std::vector<std::uint64_t> bits(literals_ * capacity, 0);
    for (std::size_t l = 0; l < literals_; ++l)
      std::copy_n(bits_.data() + l * capacity_, capacity_, bits.data() + l * capacity);
    bits_ = std::move(bits);
    capacity_ = capacity;
  }

  std::uint64_t row_mask(std::size_t w) const { return first_rows(rows_, w); }

  std::size_t literals_;
  std::size_t rows_ = 0;
  std::size_t capacity_ = 0;  // words per column
  std::vector<std::uint64_t> bits_;
};

class Minimizer {
 public:
  Minimizer(const std::vector<Cube>& cubes, const Deadline& deadline, Stats& stats)
      : deadline_(deadline), stats_(stats) {
    for (const Cube& c : cubes)
      for (Lit l : c) index_.try_emplace(l.cond, index_.size());
    w_ = std::max<std::size_t>(1, (index_.size() + 63) / 64);
  }

  std::vector<std::uint64_t> bits(const Cube& c) const {
    std::vector<std::uint64_t> b(2 * w_, 0);
    for (Lit l : c) {
      auto it = index_.find(l.cond);
      if (it == index_.end()) continue;  // no cube of D mentions it: irrelevant to coverage
      b[(l.positive ? 0 : w_) + it->second / 64] |= std::uint64_t(1) << (it->second % 64);
    }
    return b;
  }
  // The index of a literal in a row (see Columns); only for variables D mentions.
  std::size_t literal(Lit l) const { return (l.positive ? 0 : 64 * w_) + index_.at(l.cond); }
  CubeMatrix matrix(const std::vector<Cube>& cubes) const {
    CubeMatrix m(w_);
    for (const Cube& c : cubes) m.add(bits(c).data());
    return m;
  }

  // Whether the disjunction of the rows is true in every state. When it is not and `witness`
  // is given, *witness becomes a cube (2W words) that no row meets: the path to the branch
  // that ran out of rows, with each unate variable set against its rows.
  bool tautology(CubeMatrix f, std::vector<std::uint64_t>* witness = nullptr) {
    ++stats_.cover_checks;
    struct Branch {
      CubeMatrix m;
      std::vector<std::uint64_t> path;
    };
    std::vector<Branch> work;
    work.push_back({std::move(f), std::vector<std::uint64_t>(2 * w_, 0)});
    std::vector<std::uint64_t> any_pos(w_), any_neg(w_), q(2 * w_);
    std::vector<std::size_t> in_rows(64 * w_);
    while (!work.empty()) {
      if ((++steps_ & 255) == 0) deadline_.throw_if_expired();
      Branch b = std::move(work.back());
      work.pop_back();
      const CubeMatrix& m = b.m;
      if (m.rows() == 0) {
        if (witness) *witness = std::move(b.path);
        return false;
      }
      std::fill(any_pos.begin(), any_pos.end(), 0);
      std::fill(any_neg.begin(), any_neg.end(), 0);
      bool has_empty = false;
      for (std::size_t i = 0; i < m.rows() && !has_empty; ++i) {
        const std::uint64_t* r = m.row(i);
        bool empty = true;
        for (std::size_t k = 0; k < w_; ++k) {
          any_pos[k] |= r[k];
          any_neg[k] |= r[w_ + k];
          empty = empty && !r[k] && !r[w_ + k];
        }
        has_empty = empty;
      }
      if (has_empty) continue;  // this branch is covered
      // Unate reduction: for a variable v occurring only positively, F|!v (the rows without v)
      // implies F|v, so F is a tautology iff the rows without v are; likewise for !v.
      bool unate = false;
      for (std::size_t k = 0; k < w_; ++k) {
        q[k] = any_pos[k] & ~any_neg[k];
        q[w_ + k] = any_neg[k] & ~any_pos[k];
        unate = unate || q[k] || q[w_ + k];
      }
      if (unate) {
        for (std::size_t k = 0; k < w_; ++k) b.path[k] |= q[w_ + k], b.path[w_ + k] |= q[k];
        work.push_back({m.without(q.data()), std::move(b.path)});
        continue;
      }
      std::fill(in_rows.begin(), in_rows.end(), 0);
      for (std::size_t i = 0; i < m.rows(); ++i)
        for (std::size_t k = 0; k < w_; ++k)
          for (std::uint64_t x = m.row(i)[k] | m.row(i)[w_ + k]; x; x &= x - 1)
            ++in_rows[64 * k + static_cast<std::size_t>(std::countr_zero(x))];
      std::size_t v = static_cast<std::size_t>(std::max_element(in_rows.begin(), in_rows.end()) - in_rows.begin());
      std::fill(q.begin(), q.end(), 0);
      q[v / 64] = std::uint64_t(1) << (v % 64);
      std::vector<std::uint64_t> path = b.path;
      path[v / 64] |= q[v / 64];
      work.push_back({m.restrict_to(q.data()), std::move(path)});
      std::swap(q[v / 64], q[w_ + v / 64]);
      b.path[w_ + v / 64] |= q[w_ + v / 64];
      work.push_back({m.restrict_to(q.data()), std::move(b.path)});
    }
    return true;
  }

 private:
  const Deadline& deadline_;
  Stats& stats_;
  std::unordered_map<CondId, std::size_t> index_;  // the variables D mentions -> bit
  std::size_t w_ = 1;
  std::size_t steps_ = 0;
};

}  // namespace

std::vector<Cube> minimize(std::vector<Cube> cubes, const Deadline& deadline, Stats& stats) {
  for (const Cube& c : cubes)
    if (c.empty()) return {Cube{}};
  Minimizer mz(cubes, deadline, stats);
  std::sort(cubes.begin(), cubes.end(), [](const Cube& a, const Cube& b) { return a.size() < b.size(); });
  // D: the cubes still to expand, then each prime as it is found; a cube inside a prime found
  // so far is marked covered, left out of D (the prime covers its states) and not expanded
  // itself. Once half of D's rows are covered, D is rebuilt without them.
  CubeMatrix d = mz.matrix(cubes);
  Columns columns(d);
  std::vector<std::uint64_t> covered(columns.row_words(), 0);
  std::size_t left_out = 0;
  std::vector<Cube> primes;
  Columns refuted(mz.matrix({}));  // cubes outside R met on the way: a half meeting one is not covered
  for (std::size_t i = 0; i < cubes.size();) {
    if (has_row(covered, i)) {
      ++i;
      continue;
    }
    Cube cube = cubes[i];
    // cube is an implicant, so cube without cube[k] is one iff its other half, cube with
    // cube[k] negated, is covered by the rows of D that do not contradict that half: rows
    // holding cube[k] or the negation of another of its literals. `before` ORs the
    // contradicting columns of the literals kept before k, later[m] those of m and after.
    const std::size_t rw = covered.size();
    std::vector<std::uint64_t> later((cube.size() + 1) * rw, 0), before(rw, 0), blocked(rw);
    for (std::size_t m = cube.size(); m-- > 0;) {
      const std::uint64_t* c = columns.column(mz.literal(cube[m].negated()));
      for (std::size_t w = 0; w < rw; ++w) later[m * rw + w] = later[(m + 1) * rw + w] | c[w];
    }
    Cube kept;
    for (std::size_t k = 0; k < cube.size(); ++k) {
      deadline.throw_if_expired();  // each step copies rows: too long to count between checks
      const std::uint64_t* holding = columns.column(mz.literal(cube[k]));
      for (std::size_t w = 0; w < rw; ++w) blocked[w] = covered[w] | before[w] | later[(k + 1) * rw + w] | holding[w];
      Cube flipped = kept;
      flipped.push_back(cube[k].negated());
      flipped.insert(flipped.end(), cube.begin() + static_cast<std::ptrdiff_t>(k) + 1, cube.end());
      std::vector<std::uint64_t> half = mz.bits(flipped);
      bool necessary = refuted.any_free(refuted.contradicting(half.data()));
      if (!necessary) {
        std::vector<std::uint64_t> witness;
        CubeMatrix rest = d.restrict_rows(blocked, half.data());
        necessary = !mz.tautology(rest, &witness);
        if (necessary) {
          rest.loosen(witness);  // the rows outside `rest` contradict the half already
          for (std::size_t w = 0; w < half.size(); ++w) witness[w] |= half[w];
          refuted.add(witness.data());
        }
      }
      if (!necessary) continue;  // cube[k] goes
      kept.push_back(cube[k]);  // cube[k] is necessary
      const std::uint64_t* c = columns.column(mz.literal(cube[k].negated()));
      for (std::size_t w = 0; w < rw; ++w) before[w] |= c[w];
    }
    cube = std::move(kept);
    // The cubes of the engine inside the prime (all of its literals) leave D.
    std::vector<std::uint64_t> inside(rw, ~std::uint64_t(0));
    for (Lit l : cube) {
      const std::uint64_t* holding = columns.column(mz.literal(l));
      for (std::size_t w = 0; w < rw; ++w) inside[w] &= holding[w];
    }
    for (std::size_t w = 0; w < rw && 64 * w < cubes.size(); ++w) {
      std::uint64_t leaving = inside[w] & ~covered[w] & first_rows(cubes.size(), w);
      left_out += static_cast<std::size_t>(std::popcount(leaving));
      covered[w] |= leaving;
    }
    const std::vector<std::uint64_t> p = mz.bits(cube);
    d.add(p.data());
    columns.add(p.data());
    covered.resize(columns.row_words(), 0);
    primes.push_back(std::move(cube));
    if (2 * left_out <= d.rows()) continue;
    std::vector<Cube> rest;
    for (std::size_t j = i; j < cubes.size(); ++j)
      if (!has_row(covered, j)) rest.push_back(std::move(cubes[j]));
    cubes = std::move(rest);
    d = mz.matrix(cubes);
    for (const Cube& q : primes) d.add(mz.bits(q).data());
    columns = Columns(d);
    covered.assign(columns.row_words(), 0);
    left_out = 0;
    i = 0;
  }
  std::sort(primes.begin(), primes.end());
  primes.erase(std::unique(primes.begin(), primes.end()), primes.end());
  if (!primes.empty() && primes.front().empty()) return {Cube{}};

  std::stable_sort(primes.begin(), primes.end(),
                   [](const Cube& a, const Cube& b) { return a.size() > b.size(); });
  const CubeMatrix all = mz.matrix(primes);
  const Columns all_columns(all);
  std::vector<std::uint64_t> dropped(all_columns.row_words(), 0);
  for (std::size_t i = 0; i < primes.size(); ++i) {  // is it covered by the others still kept?
    deadline.throw_if_expired();
    const std::vector<std::uint64_t> p = mz.bits(primes[i]);
    std::vector<std::uint64_t> blocked = all_columns.contradicting(p.data());
    for (std::size_t w = 0; w < blocked.size(); ++w) blocked[w] |= dropped[w];
    add_row(blocked, i);
    all_columns.block_unate(all, blocked, p.data());
    if (all_columns.any_free(blocked) && mz.tautology(all.restrict_rows(blocked, p.data())))
      add_row(dropped, i);
  }
  std::vector<Cube> cover;
  for (std::size_t i = 0; i < primes.size(); ++i)
    if (!has_row(dropped, i)) cover.push_back(std::move(primes[i]));
  primes = std::move(cover);
  std::sort(primes.begin(), primes.end(), [](const Cube& a, const Cube& b) {
    return a.size() != b.size() ? a.size() < b.size() : a < b;
  });
  return primes;
}

}  // namespace cbt
