// Redundancy removal: primes are tried from the most specific (most literals) down, and one is
// dropped when the primes still kept and the don't-cares (rows after the primes) cover it.
#include <algorithm>
#include <cassert>

#include "core/minimize/columns.hpp"
#include "core/minimize/minimize.hpp"

namespace cbt {

std::vector<Cube> drop_redundant(std::vector<Cube> primes, const std::vector<Cube>& dont_care, const BitIndex& index,
                                 TautologyCheck& tautology, const Deadline& deadline) {
  assert(std::none_of(primes.begin(), primes.end(), [](const Cube& c) { return c.empty(); }));
  std::stable_sort(primes.begin(), primes.end(), [](const Cube& a, const Cube& b) { return a.size() > b.size(); });
  CubeMatrix all = index.matrix(primes);
  for (const Cube& q : dont_care) all.add(index.bits(q).data());
  const Columns columns(all);
  std::vector<Word> dropped(columns.row_words(), 0);
  for (std::size_t i = 0; i < primes.size(); ++i) {  // covered by the others still kept?
    deadline.throw_if_expired();
    const std::vector<Word> p = index.bits(primes[i]);
    std::vector<Word> blocked = columns.clashing(p.data());
    for (std::size_t k = 0; k < blocked.size(); ++k) blocked[k] |= dropped[k];
    set_bit(blocked.data(), i);
    all.block_unate(blocked, p.data());
    if (columns.any_free(blocked) && tautology.holds(all.restrict_rows(blocked.data(), p.data())))
      set_bit(dropped.data(), i);
  }
  std::vector<Cube> cover;
  for (std::size_t i = 0; i < primes.size(); ++i)
    if (!has_bit(dropped.data(), i)) cover.push_back(std::move(primes[i]));
  assert(!dont_care.empty() || cover.empty() == primes.empty());
  return cover;
}

}  // namespace cbt
