#include "core/summaries/pair_set.hpp"

#include <algorithm>
#include <bit>

namespace cbt {

std::size_t PairSet::find(const Word* r) const { return find(r, hash(r)); }

std::size_t PairSet::find(const Word* r, std::uint64_t key) const {
  auto equal = [&](std::size_t i) { return hash_of(i) == key && std::equal(r, r + 4 * w_, row(i)); };
  if (slots_.empty()) {
    for (std::size_t i = 0; i < rows(); ++i)
      if (equal(i)) return i;
    return npos;
  }
  for (std::size_t h = key & mask();; h = (h + 1) & mask()) {
    const std::uint32_t s = slots_[h];
    if (s == 0) return npos;
    if (equal(s - 1)) return s - 1;
  }
}

bool PairSet::insert(const Word* r) {
  const std::uint64_t key = hash(r);
  if (find(r, key) != npos) return false;
  data_.push_back(key);
  data_.append(r, 4 * w_);
  ++live_;
  if (rows() > kLinearRows) {
    if (2 * rows() > slots_.size())
      rehash();
    else
      place(rows() - 1);
  }
  return true;
}

void PairSet::erase(std::size_t i) {
  if (!alive(i)) return;
  const std::uint64_t key = hash_of(i);
  data_[i * stride()] = kErased;
  --live_;
  if (slots_.empty()) return;
  std::size_t hole = key & mask();
  while (slots_[hole] != i + 1) hole = (hole + 1) & mask();
  // Backward shift: a later entry of the probe run moves into the hole unless its home slot
  // lies cyclically in (hole, j], where a lookup would stop at the hole before reaching it.
  for (std::size_t j = (hole + 1) & mask(); slots_[j] != 0; j = (j + 1) & mask()) {
    const std::size_t home = hash_of(slots_[j] - 1) & mask();
    const bool stays = hole < j ? (home > hole && home <= j) : (home > hole || home <= j);
    if (stays) continue;
    slots_[hole] = slots_[j];
    hole = j;
  }
  slots_[hole] = 0;
}

// Every nonzero word is mixed in fully (splitmix64's finalizer): rows differ in a bit or two of
// a wide row, and a multiply alone leaves high bits out of the slot index.
std::uint64_t PairSet::hash(const Word* r) const {
  Word h = 0x9e3779b97f4a7c15ULL;
  for (std::size_t k = 0; k < 4 * w_; ++k) {
    if (!r[k]) continue;
    h ^= r[k] + k;
    h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ULL;
    h = (h ^ (h >> 27)) * 0x94d049bb133111ebULL;
    h ^= h >> 31;
  }
  return h == kErased ? 1 : h;
}

void PairSet::reserve(std::size_t rows) { data_.reserve(rows * stride()); }

void PairSet::place(std::size_t i) {
  std::size_t h = hash_of(i) & mask();
  while (slots_[h] != 0) h = (h + 1) & mask();
  slots_[h] = static_cast<std::uint32_t>(i + 1);
}

void PairSet::rehash() {
  slots_.assign(std::max<std::size_t>(32, 2 * std::bit_ceil(2 * rows())), 0);
  for (std::size_t i = 0; i < rows(); ++i)
    if (alive(i)) place(i);
}

PairSet identity(std::size_t w) {
  PairSet s(w);
  const std::vector<Word> row(4 * w, 0);
  s.insert(row.data());
  return s;
}

namespace {
// The variables of the cube at offset `at` (0: r, 2W: e) of the live rows of s.
std::vector<Word> variables_at(const PairSet& s, std::size_t at) {
  const std::size_t w = s.words();
  std::vector<Word> vars(w, 0);
  for (std::size_t i = 0; i < s.rows(); ++i)
    if (s.alive(i))
      for (std::size_t k = 0; k < w; ++k) vars[k] |= s.row(i)[at + k] | s.row(i)[at + w + k];
  return vars;
}
}  // namespace

std::vector<Word> required(const PairSet& s) { return variables_at(s, 0); }
std::vector<Word> written(const PairSet& s) { return variables_at(s, 2 * s.words()); }

namespace {
// Whether some live row of s writes, in word k, a variable of mask(k).
template <class Mask>
bool some_write_in(const PairSet& s, Mask mask) {
  const std::size_t w = s.words();
  for (std::size_t i = 0; i < s.rows(); ++i) {
    if (!s.alive(i)) continue;
    const Word* e = s.row(i) + 2 * w;
    for (std::size_t k = 0; k < w; ++k)
      if ((e[k] | e[w + k]) & mask(k)) return true;
  }
  return false;
}
}  // namespace

bool writes_outside(const PairSet& s, const Word* allowed) {
  return some_write_in(s, [&](std::size_t k) { return allowed ? ~allowed[k] : ~Word(0); });
}

bool writes_any_of(const PairSet& s, const Word* vars) {
  return some_write_in(s, [&](std::size_t k) { return vars[k]; });
}

bool same_pairs(const PairSet& a, const PairSet& b) {
  if (a.live() != b.live()) return false;
  for (std::size_t i = 0; i < a.rows(); ++i)
    if (a.alive(i) && b.find(a.row(i)) == PairSet::npos) return false;
  return true;
}

}  // namespace cbt
