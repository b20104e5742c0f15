#include "core/model/assumption.hpp"

#include <algorithm>

#include "core/minimize/minimize.hpp"
#include "core/minimize/tautology.hpp"

namespace cbt {

std::vector<Cube> ruled_out(const Model& model) {
  std::vector<Cube> out;
  out.reserve(model.assume.size());
  for (const Clause& clause : model.assume) {
    Cube& c = out.emplace_back();
    for (Lit l : clause) c.push_back(l.negated());
  }
  return out;
}

// When the cubes do not cover `within`, the tautology check's witness is a cube that none of
// them meets inside it: every completion of the two is uncovered.
std::optional<std::vector<bool>> uncovered_state(std::size_t conditions, const std::vector<Cube>& a,
                                                 const std::vector<Cube>& b, const Cube& within,
                                                 const Deadline& deadline) {
  std::vector<bool> values(conditions, false);
  for (Lit l : within) values[l.cond] = l.positive;
  auto empty = [](const Cube& c) { return c.empty(); };
  if (std::any_of(a.begin(), a.end(), empty) || std::any_of(b.begin(), b.end(), empty)) return std::nullopt;
  if (a.empty() && b.empty()) return values;
  const BitIndex index(a, b);
  CubeMatrix rows = index.matrix(a);
  for (const Cube& q : b) rows.add(index.bits(q).data());
  TautologyCheck tautology(index.words(), deadline);
  std::vector<Word> witness;
  if (tautology.holds(rows.restrict_to(index.bits(within).data()), &witness)) return std::nullopt;
  for (Lit l : index.cube(witness.data())) values[l.cond] = l.positive;
  for (Lit l : within) values[l.cond] = l.positive;
  return values;
}

bool inside_allowed(const std::vector<Cube>& a, const std::vector<Cube>& b, const std::vector<Cube>& ruled,
                    std::size_t conditions, const Deadline& deadline) {
  return std::none_of(a.begin(), a.end(),
                      [&](const Cube& q) { return uncovered_state(conditions, b, ruled, q, deadline).has_value(); });
}

bool allowed_within(const std::vector<Cube>& ruled, const Cube& within, const Deadline& deadline) {
  if (ruled.empty()) return true;
  const BitIndex index(ruled);
  TautologyCheck tautology(index.words(), deadline);
  return !tautology.holds(index.matrix(ruled).restrict_to(index.bits(within).data()));
}

}  // namespace cbt
