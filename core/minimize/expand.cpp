// Expansion of each cube of D to a prime implicant of R.
//
// A literal found necessary stays necessary in every smaller implicant (if Q\{l} leaves R, so
// does any superset of its states), so each literal is tried once. Cubes are expanded from the
// fewest literals up, and a cube inside a prime already found is skipped: the cover needs it
// no more, so the cost follows the primes, not the engine's cubes. Since the cube is an
// implicant, dropping l only asks whether the half with l negated is covered, and the rows of
// D that half does not clash with are found from per-literal columns. Cubes outside R met on
// the way (the tautology check's witnesses, loosened) are kept: a half meeting one of them is
// not covered, with no tautology check at all.
#include <algorithm>
#include <cassert>

#include "core/minimize/columns.hpp"
#include "core/minimize/minimize.hpp"

namespace cbt {
namespace {

class Expander {
 public:
  Expander(std::vector<Cube> cubes, const std::vector<Cube>& dont_care, const BitIndex& index,
           TautologyCheck& tautology, const Deadline& deadline)
      : cubes_(std::move(cubes)),
        dont_care_(dont_care),
        index_(index),
        tautology_(tautology),
        deadline_(deadline),
        d_(index.words()),
        columns_(d_),
        refuted_(CubeMatrix(index.words())) {
    std::sort(cubes_.begin(), cubes_.end(), [](const Cube& a, const Cube& b) { return a.size() < b.size(); });
    rebuild();
  }

  // D holds the cubes still to expand, the don't-cares, then each prime as it is found. A cube inside a prime
  // found so far is marked covered, left out of D (the prime covers its states) and not
  // expanded itself; once half of D's rows are covered, D is rebuilt without them.
  std::vector<Cube> run() {
    std::size_t i = 0;
    while (i < cubes_.size()) {
      if (has_bit(covered_.data(), i)) {
        ++i;
        continue;
      }
      add_prime(expand(cubes_[i]));  // cube i lies inside it, so is covered now
      if (2 * left_out_ > d_.rows()) {
        drop_covered(i);
        rebuild();
        i = 0;
      }
    }
    std::sort(primes_.begin(), primes_.end());
    primes_.erase(std::unique(primes_.begin(), primes_.end()), primes_.end());
    return std::move(primes_);
  }

 private:
  // The prime that `cube` (an implicant) expands to. cube without cube[k] is an implicant iff
  // its other half, cube with cube[k] negated, is covered by the rows of D that do not clash
  // with that half: the rows holding cube[k] or the negation of another literal kept are
  // blocked. `before` ORs the clashing columns of the literals kept before k, later[m] those
  // of cube[m] and after.
  Cube expand(const Cube& cube) {
    const std::size_t rw = covered_.size();
    std::vector<Word> later((cube.size() + 1) * rw, 0), before(rw, 0), blocked(rw);
    for (std::size_t m = cube.size(); m-- > 0;) {
      const Word* c = columns_.column(index_.literal(cube[m].negated()));
      for (std::size_t k = 0; k < rw; ++k) later[m * rw + k] = later[(m + 1) * rw + k] | c[k];
    }
    Cube kept;
    for (std::size_t m = 0; m < cube.size(); ++m) {
      deadline_.throw_if_expired();  // each step restricts D: too long to count between checks
      const Word* holding = columns_.column(index_.literal(cube[m]));
      for (std::size_t k = 0; k < rw; ++k) blocked[k] = covered_[k] | before[k] | later[(m + 1) * rw + k] | holding[k];
      Cube half = kept;
      half.push_back(cube[m].negated());
      half.insert(half.end(), cube.begin() + static_cast<std::ptrdiff_t>(m) + 1, cube.end());
      if (!is_covered(index_.bits(half), blocked)) {
        kept.push_back(cube[m]);
        const Word* c = columns_.column(index_.literal(cube[m].negated()));
        for (std::size_t k = 0; k < rw; ++k) before[k] |= c[k];
      }
    }
    return kept;
  }

  // Whether the cube `half` lies in R, given the rows of D it clashes with (`blocked`, which
  // may hold covered rows too). When it does not, a cube outside R around it is kept.
  bool is_covered(const std::vector<Word>& half, const std::vector<Word>& blocked) {
    if (refuted_.any_free(refuted_.clashing(half.data()))) return false;
    std::vector<Word> witness;
    const CubeMatrix rest = d_.restrict_rows(blocked.data(), half.data());
    if (tautology_.holds(rest, &witness)) return true;
    rest.loosen(witness.data());  // the rows outside `rest` clash with the half already
    for (std::size_t k = 0; k < half.size(); ++k) witness[k] |= half[k];
    refuted_.add(witness.data());
    return false;
  }

  // Marks the cubes still to expand that lie inside `prime` (hold all of its literals) covered.
  void retire_inside(const Cube& prime) {
    std::vector<Word> inside(covered_.size(), ~Word(0));
    for (Lit l : prime) {
      const Word* holding = columns_.column(index_.literal(l));
      for (std::size_t k = 0; k < inside.size(); ++k) inside[k] &= holding[k];
    }
    for (std::size_t k = 0; k < inside.size() && 64 * k < cubes_.size(); ++k) {
      const Word leaving = inside[k] & ~covered_[k] & low_bits(cubes_.size(), k);
      left_out_ += popcount(leaving);
      covered_[k] |= leaving;
    }
  }

  void add_prime(Cube prime) {
    retire_inside(prime);
    const std::vector<Word> p = index_.bits(prime);
    d_.add(p.data());
    columns_.add(p.data());
    covered_.resize(columns_.row_words(), 0);
    primes_.push_back(std::move(prime));
  }

  // Keeps only the cubes from `first` on that are not covered.
  void drop_covered(std::size_t first) {
    std::vector<Cube> rest;
    for (std::size_t j = first; j < cubes_.size(); ++j)
      if (!has_bit(covered_.data(), j)) rest.push_back(std::move(cubes_[j]));
    cubes_ = std::move(rest);
  }

  // D from the cubes still to expand, the don't-cares and the primes found.
  void rebuild() {
    d_ = index_.matrix(cubes_);
    for (const Cube& q : dont_care_) d_.add(index_.bits(q).data());
    for (const Cube& q : primes_) d_.add(index_.bits(q).data());
    columns_ = Columns(d_);
    covered_.assign(columns_.row_words(), 0);
    left_out_ = 0;
  }

  std::vector<Cube> cubes_;
  const std::vector<Cube>& dont_care_;
  const BitIndex& index_;
  TautologyCheck& tautology_;
  const Deadline& deadline_;
  CubeMatrix d_;
  Columns columns_;
  std::vector<Word> covered_;  // over D's rows: the cubes to expand that lie inside a prime
  std::size_t left_out_ = 0;   // how many of them
  Columns refuted_;            // cubes outside R | DC: a half meeting one is not covered
  std::vector<Cube> primes_;
};

[[maybe_unused]] bool well_formed(const Cube& c) {
  for (std::size_t i = 1; i < c.size(); ++i)
    if (c[i - 1].cond >= c[i].cond) return false;
  return true;
}

}  // namespace

std::vector<Cube> expand_to_primes(std::vector<Cube> cubes, const std::vector<Cube>& dont_care, const BitIndex& index,
                                   TautologyCheck& tautology, const Deadline& deadline) {
  assert(std::all_of(cubes.begin(), cubes.end(), [](const Cube& c) { return !c.empty() && well_formed(c); }));
  const std::size_t given = cubes.size();
  std::vector<Cube> primes = Expander(std::move(cubes), dont_care, index, tautology, deadline).run();
  assert(primes.size() <= given && std::all_of(primes.begin(), primes.end(), well_formed));
  (void)given;
  return primes;
}

}  // namespace cbt
