// The minimizer both engines feed: an irredundant cover of R by prime implicants.
#include "core/minimize/minimize.hpp"

#include <algorithm>
#include <cassert>

#include "core/internal.hpp"

namespace cbt {

BitIndex::BitIndex(const std::vector<Cube>& cubes, const std::vector<Cube>& also) {
  for (const std::vector<Cube>* list : {&cubes, &also})
    for (const Cube& c : *list)
      for (Lit l : c)
        if (bit_.try_emplace(l.cond, bit_.size()).second) cond_.push_back(l.cond);
  w_ = std::max<std::size_t>(1, words_for(bit_.size()));
}

Cube BitIndex::cube(const Word* bits) const {
  Cube c;
  for (std::size_t b = 0; b < cond_.size(); ++b) {
    if (has_bit(bits, b)) c.push_back({cond_[b], true});
    if (has_bit(bits, 64 * w_ + b)) c.push_back({cond_[b], false});
  }
  std::sort(c.begin(), c.end());
  return c;
}

std::vector<Word> BitIndex::bits(const Cube& c) const {
  std::vector<Word> b(2 * w_, 0);
  for (Lit l : c)
    if (auto it = bit_.find(l.cond); it != bit_.end()) set_bit(b.data(), (l.positive ? 0 : 64 * w_) + it->second);
  return b;
}

CubeMatrix BitIndex::matrix(const std::vector<Cube>& cubes) const {
  CubeMatrix m(w_);
  for (const Cube& c : cubes) m.add(bits(c).data());
  return m;
}

std::vector<Cube> minimize(std::vector<Cube> cubes, const std::vector<Cube>& dont_care, const Deadline& deadline,
                           Stats& stats) {
  if (std::any_of(cubes.begin(), cubes.end(), [](const Cube& c) { return c.empty(); })) return {Cube{}};
  const BitIndex index(cubes, dont_care);
  TautologyCheck tautology(index.words(), deadline);
  std::vector<Cube> primes = expand_to_primes(std::move(cubes), dont_care, index, tautology, deadline);
  if (primes.empty() || !primes.front().empty())
    primes = drop_redundant(std::move(primes), dont_care, index, tautology, deadline);
  else
    primes = {Cube{}};
  stats.cover_checks += tautology.calls();
  std::sort(primes.begin(), primes.end(),
            [](const Cube& a, const Cube& b) { return a.size() != b.size() ? a.size() < b.size() : a < b; });
  return primes;
}

}  // namespace cbt
