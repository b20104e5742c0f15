#include "core/minimize/tautology.hpp"

#include <algorithm>

namespace cbt {

bool TautologyCheck::holds(const CubeMatrix& f, std::vector<Word>* witness) {
  ++calls_;
  std::vector<Branch> work;
  work.push_back({CubeMatrix(w_), std::vector<Word>(2 * w_, 0)});
  std::vector<Word> present(2 * w_), unate(2 * w_);
  for (bool first = true; !work.empty(); first = false) {
    if ((++branches_ & 255) == 0) deadline_.throw_if_expired();
    Branch b = std::move(work.back());
    work.pop_back();
    const CubeMatrix& m = first ? f : b.m;
    if (m.rows() == 0) {
      if (witness) *witness = std::move(b.path);
      return false;
    }
    std::fill(present.begin(), present.end(), 0);
    if (m.literals(present.data())) continue;  // an empty row: this branch is covered
    bool any_unate = false;
    for (std::size_t k = 0; k < w_; ++k) {
      unate[k] = present[k] & ~present[w_ + k];
      unate[w_ + k] = present[w_ + k] & ~present[k];
      b.path[k] |= unate[w_ + k];
      b.path[w_ + k] |= unate[k];
      any_unate = any_unate || unate[k] || unate[w_ + k];
    }
    if (any_unate) {
      work.push_back({m.without(unate.data()), std::move(b.path)});
      continue;
    }
    const std::size_t v = split_variable(m);
    std::vector<Word> q(2 * w_, 0), positive = b.path;
    set_bit(q.data(), v);
    set_bit(positive.data(), v);
    work.push_back({m.restrict_to(q.data()), std::move(positive)});
    std::fill(q.begin(), q.end(), 0);
    set_bit(q.data(), 64 * w_ + v);
    set_bit(b.path.data(), 64 * w_ + v);
    CubeMatrix negative = m.restrict_to(q.data());
    work.push_back({std::move(negative), std::move(b.path)});
  }
  return true;
}

std::size_t TautologyCheck::split_variable(const CubeMatrix& m) {
  in_rows_.assign(64 * w_, 0);
  for (std::size_t i = 0; i < m.rows(); ++i)
    for (const Chunk& c : m.row(i)) {
      const Word vars = c.pos | c.neg;
      for_each_bit(&vars, 1, [&](std::size_t b) { ++in_rows_[64 * c.word + b]; });
    }
  return static_cast<std::size_t>(std::max_element(in_rows_.begin(), in_rows_.end()) - in_rows_.begin());
}

}  // namespace cbt
