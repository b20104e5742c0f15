// The complement of a disjunction of cubes, as cubes: what the robust outcomes need, whose R is
// the states no failing run reaches.
#include <algorithm>

#include "core/internal.hpp"
#include "core/minimize/minimize.hpp"

namespace cbt {

std::vector<Cube> complement(const std::vector<Cube>& cubes, const Deadline& deadline, std::uint64_t max_cubes) {
  if (cubes.empty()) return {Cube{}};
  if (std::any_of(cubes.begin(), cubes.end(), [](const Cube& c) { return c.empty(); })) return {};
  const BitIndex index(cubes);
  const CubeMatrix given = index.matrix(cubes);
  CubeMatrix rows = given;  // the cubes and the complement found so far
  TautologyCheck tautology(index.words(), deadline);
  std::vector<Cube> out;
  std::vector<Word> outside;
  // Each witness is a cube no row meets: outside the cubes and new. Loosened against the cubes
  // alone it stays outside them and may overlap what was found, which the minimizer merges.
  while (!tautology.holds(rows, &outside)) {
    if (out.size() >= max_cubes) throw too_many_cubes(max_cubes);
    given.loosen(outside.data());
    rows.add(outside.data());
    out.push_back(index.cube(outside.data()));
  }
  return out;
}

}  // namespace cbt
