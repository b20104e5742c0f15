// The blocking loop both engines share (see enumerate_cubes in internal.hpp).
#include "core/internal.hpp"

namespace cbt {

TooLargeError too_many_cubes(std::uint64_t max_cubes) {
  return TooLargeError("the requirements need more than " + std::to_string(max_cubes) + " cubes (max_cubes)");
}

std::vector<Cube> enumerate_cubes(z3::solver& s, const z3::expr_vector& initial,
                                  const std::function<Cube(const z3::model&)>& cube_of, const Deadline& deadline,
                                  std::uint64_t max_cubes, Stats& stats, const z3::expr_vector* assumptions) {
  std::vector<Cube> cubes;
  for (;;) {
    deadline.throw_if_expired();
    ++stats.solver_checks;
    if (checked(assumptions ? s.check(*assumptions) : s.check(), s, deadline) == z3::unsat) return cubes;
    Cube cube = cube_of(s.get_model());
    if (cube.empty()) return {Cube{}};  // R is true
    if (cubes.size() >= max_cubes) throw too_many_cubes(max_cubes);
    z3::expr_vector block(s.ctx());
    for (Lit l : cube) {
      z3::expr v = initial[static_cast<int>(l.cond)];
      block.push_back(l.positive ? !v : v);
    }
    s.add(z3::mk_or(block));
    cubes.push_back(std::move(cube));
  }
}

}  // namespace cbt
