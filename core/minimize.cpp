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
// the cover needs it no more, so the cost follows the primes, not the engine's cubes.
// Redundancy. Cubes are tried from the most specific (most literals) down; a cube is dropped
// when the cubes still kept cover it.
#include <algorithm>
#include <bit>
#include <unordered_map>

#include "core/engines.hpp"

namespace cbt {
namespace {

// A set of cubes as rows of 2W words: W words of positive literals, then W of negative ones.
class CubeMatrix {
 public:
  explicit CubeMatrix(std::size_t words) : w_(words) {}
  std::size_t rows() const { return bits_.size() / (2 * w_); }
  std::size_t words() const { return w_; }
  const std::uint64_t* row(std::size_t i) const { return &bits_[i * 2 * w_]; }
  void add(const std::uint64_t* r) { bits_.insert(bits_.end(), r, r + 2 * w_); }
  // Whether row i holds every literal of the cube `q` (its states lie inside q's).
  bool row_implies(std::size_t i, const std::uint64_t* q) const {
    const std::uint64_t* x = row(i);
    for (std::size_t k = 0; k < 2 * w_; ++k)
      if (q[k] & ~x[k]) return false;
    return true;
  }

  // The rows not contradicting the cube `q` (2W words), with q's literals removed; rows
  // marked in `skip` are left out.
  CubeMatrix restrict_to(const std::uint64_t* q, const std::vector<bool>* skip = nullptr) const {
    CubeMatrix out(w_);
    out.bits_.reserve(bits_.size());
    for (std::size_t i = 0; i < rows(); ++i) {
      if (skip && (*skip)[i]) continue;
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

  // The rows contradicting the cube `q` in at most one literal, unchanged: the only rows that
  // restricting to q minus one literal can keep.
  CubeMatrix near(const std::uint64_t* q, const std::vector<bool>* skip) const {
    CubeMatrix out(w_);
    for (std::size_t i = 0; i < rows(); ++i) {
      if (skip && (*skip)[i]) continue;
      const std::uint64_t* x = row(i);
      int conflicts = 0;
      for (std::size_t k = 0; k < w_ && conflicts < 2; ++k)
        conflicts += std::popcount((x[k] & q[w_ + k]) | (x[w_ + k] & q[k]));
      if (conflicts < 2) out.add(x);
    }
    return out;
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
  CubeMatrix matrix(const std::vector<Cube>& cubes) const {
    CubeMatrix m(w_);
    for (const Cube& c : cubes) m.add(bits(c).data());
    return m;
  }

  // Whether the disjunction of the rows is true in every state.
  bool tautology(CubeMatrix f) {
    ++stats_.cover_checks;
    std::vector<CubeMatrix> work;
    work.push_back(std::move(f));
    std::vector<std::uint64_t> any_pos(w_), any_neg(w_), q(2 * w_);
    std::vector<std::size_t> in_rows(64 * w_);
    while (!work.empty()) {
      if ((++steps_ & 255) == 0) deadline_.throw_if_expired();
      CubeMatrix m = std::move(work.back());
      work.pop_back();
      if (m.rows() == 0) return false;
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
        work.push_back(m.without(q.data()));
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
      work.push_back(m.restrict_to(q.data()));
      std::swap(q[v / 64], q[w_ + v / 64]);
      work.push_back(m.restrict_to(q.data()));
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
  // so far is left out of D (the prime covers its states) and is not expanded itself. Once
  // half of D's rows are left out, D is rebuilt without them.
  CubeMatrix d = mz.matrix(cubes);
  std::vector<bool> covered(cubes.size(), false);
  std::size_t left_out = 0;
  std::vector<Cube> primes;
  for (std::size_t i = 0; i < cubes.size();) {
    if (covered[i]) {
      ++i;
      continue;
    }
    Cube cube = cubes[i];
    CubeMatrix near = d.near(mz.bits(cube).data(), &covered);
    for (std::size_t k = 0; k < cube.size();) {
      Cube candidate = cube;
      candidate.erase(candidate.begin() + static_cast<std::ptrdiff_t>(k));
      if (mz.tautology(near.restrict_to(mz.bits(candidate).data()))) {
        cube = std::move(candidate);
        near = d.near(mz.bits(cube).data(), &covered);
      } else {
        ++k;  // cube[k] is necessary
      }
    }
    const std::vector<std::uint64_t> p = mz.bits(cube);
    for (std::size_t j = i; j < cubes.size(); ++j)
      if (!covered[j] && d.row_implies(j, p.data())) covered[j] = true, ++left_out;
    d.add(p.data());
    covered.push_back(false);
    primes.push_back(std::move(cube));
    if (2 * left_out <= d.rows()) continue;
    std::vector<Cube> rest;
    for (std::size_t j = i; j < cubes.size(); ++j)
      if (!covered[j]) rest.push_back(std::move(cubes[j]));
    cubes = std::move(rest);
    d = mz.matrix(cubes);
    for (const Cube& q : primes) d.add(mz.bits(q).data());
    covered.assign(d.rows(), false);
    left_out = 0;
    i = 0;
  }
  std::sort(primes.begin(), primes.end());
  primes.erase(std::unique(primes.begin(), primes.end()), primes.end());
  if (!primes.empty() && primes.front().empty()) return {Cube{}};

  std::stable_sort(primes.begin(), primes.end(),
                   [](const Cube& a, const Cube& b) { return a.size() > b.size(); });
  const CubeMatrix all = mz.matrix(primes);
  std::vector<bool> dropped(primes.size(), false);
  for (std::size_t i = 0; i < primes.size(); ++i) {
    dropped[i] = true;  // is it covered by the others still kept?
    dropped[i] = mz.tautology(all.restrict_to(mz.bits(primes[i]).data(), &dropped));
  }
  std::vector<Cube> cover;
  for (std::size_t i = 0; i < primes.size(); ++i)
    if (!dropped[i]) cover.push_back(std::move(primes[i]));
  primes = std::move(cover);
  std::sort(primes.begin(), primes.end(), [](const Cube& a, const Cube& b) {
    return a.size() != b.size() ? a.size() < b.size() : a < b;
  });
  return primes;
}

}  // namespace cbt
