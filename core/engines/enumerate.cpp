// The blocking loop both engines share, and the shrinking of their cubes (internal.hpp).
#include "core/internal.hpp"

namespace cbt {
namespace {

// `cube` without the literals `inside` lets go of, in order, in blocks that double while
// they go and fall back to one literal when a block is refused, so a literal stays only where
// `inside` refused it alone. A run's cube may hold hundreds of literals of which a few are
// needed (a fallback of many guarded branches), and each test is a pass over the tree: long
// stretches of literals that can go then cost a test per doubling, not per literal.
Cube let_go(const Cube& cube, const std::function<bool(const Cube&)>& inside) {
  Cube kept, rest;
  std::size_t block = 1;
  for (std::size_t i = 0; i < cube.size();) {
    const std::size_t end = std::min(cube.size(), i + block);
    rest = kept;
    rest.insert(rest.end(), cube.begin() + static_cast<std::ptrdiff_t>(end), cube.end());
    if (inside(rest)) {
      i = end;
      block *= 2;
    } else if (block > 1) {
      block = 1;
    } else {
      kept.push_back(cube[i++]);
    }
  }
  return kept;
}

}  // namespace

namespace {

// The literals of `cube` but cube[skip] in the unsat core of `s` under them and `refuted`, in
// cube order; nullopt when they are satisfiable, after handing the model's initial state to
// `learn`.
std::optional<Cube> z3_core(z3::solver& s, const z3::expr_vector& initial, const z3::expr_vector& refuted,
                            const Deadline& deadline, Stats& stats,
                            const std::function<void(const std::vector<bool>&)>& learn, const Cube& cube,
                            std::size_t skip) {
  z3::expr_vector assumptions(s.ctx());
  std::vector<std::size_t> of;  // assumption -> index in cube
  for (std::size_t i = 0; i < cube.size(); ++i) {
    if (i == skip) continue;
    const z3::expr v = initial[static_cast<int>(cube[i].cond)];
    assumptions.push_back(cube[i].positive ? v : !v);
    of.push_back(i);
  }
  for (unsigned k = 0; k < refuted.size(); ++k) assumptions.push_back(refuted[static_cast<int>(k)]);
  ++stats.solver_checks;
  if (checked(s.check(assumptions), s, deadline) != z3::unsat) {
    if (learn) {
      const z3::model m = s.get_model();
      std::vector<bool> state(initial.size());
      for (CondId c = 0; c < state.size(); ++c) state[c] = m.eval(initial[static_cast<int>(c)], true).is_true();
      learn(state);
    }
    return std::nullopt;
  }
  const z3::expr_vector core = s.unsat_core();
  std::vector<bool> in(cube.size(), false);
  for (unsigned k = 0; k < core.size(); ++k)
    for (unsigned a = 0; a < of.size(); ++a)
      if (z3::eq(core[static_cast<int>(k)], assumptions[static_cast<int>(a)])) in[of[a]] = true;
  Cube out;
  for (std::size_t i = 0; i < cube.size(); ++i)
    if (in[i]) out.push_back(cube[i]);
  return out;
}

}  // namespace

Refuter z3_refuter(z3::solver& s, const z3::expr_vector& initial, const z3::expr_vector& refuted,
                   const Deadline& deadline, Stats& stats,
                   std::function<void(const std::vector<bool>& outside)> learn) {
  return [&s, &initial, &refuted, &deadline, &stats, learn = std::move(learn)](const Cube& cube, std::size_t skip) {
    return z3_core(s, initial, refuted, deadline, stats, learn, cube, skip);
  };
}

Cube prime_implicant(const Refuter& refute, const Cube& cube, const ImplicantTests& tests) {
  Cube start = cube, rest;
  auto without = [&](const Cube& c, std::size_t i) -> const Cube& {
    rest = c;
    rest.erase(rest.begin() + static_cast<std::ptrdiff_t>(i));
    return rest;
  };
  if (tests.inside) {
    if (cube.size() > kLetGoAtOnce) {
      std::optional<Cube> core = refute(cube, cube.size());
      if (!core) throw std::logic_error("a cube the engine found is not an implicant of R");
      start = std::move(*core);
    }
    start = let_go(start, tests.inside);
  }
  // A literal found necessary stays necessary in every smaller implicant. So when the outside
  // test finds every literal necessary, start is prime; and when the ones it finds refute
  // alone, they are.
  if (tests.outside) {
    Cube needed;
    for (std::size_t i = 0; i < start.size(); ++i)
      if (tests.outside(without(start, i), start[i])) needed.push_back(start[i]);
    if (needed.size() == start.size() || refute(needed, needed.size())) return needed;
  }
  // What inside left is an implicant, and its core would rarely be smaller (random 1000/64
  // seed 16: 16.4 of 16.5 literals): the check is spared.
  std::optional<Cube> out = tests.inside ? std::optional<Cube>(start) : refute(start, start.size());
  if (!out) throw std::logic_error("a cube the engine found is not an implicant of R");
  // Each core keeps out[0..i) and drops out[i]: out[i] is the next literal to try.
  for (std::size_t i = 0; i < out->size();) {
    if (tests.outside && tests.outside(without(*out, i), (*out)[i])) {
      ++i;
      continue;
    }
    std::optional<Cube> smaller = refute(*out, i);
    if (smaller)
      out = std::move(smaller);
    else
      ++i;
  }
  return std::move(*out);
}

TooManyCubesError too_many_cubes(std::uint64_t max_cubes) {
  return TooManyCubesError("the requirements need more than " + std::to_string(max_cubes) + " cubes (max_cubes)");
}

void block(z3::solver& s, const z3::expr_vector& initial, const Cube& cube) {
  z3::expr_vector clause(s.ctx());
  for (Lit l : cube) {
    const z3::expr v = initial[static_cast<int>(l.cond)];
    clause.push_back(l.positive ? !v : v);
  }
  s.add(z3::mk_or(clause));
}

std::vector<Cube> enumerate_cubes(z3::solver& s, const z3::expr_vector& initial,
                                  const std::function<std::vector<Cube>(const z3::model&)>& cubes_of,
                                  const Deadline& deadline, std::uint64_t max_cubes, Stats& stats,
                                  const z3::expr_vector* assumptions) {
  std::vector<Cube> cubes;
  for (;;) {
    deadline.throw_if_expired();
    ++stats.solver_checks;
    if (checked(assumptions ? s.check(*assumptions) : s.check(), s, deadline) == z3::unsat) return cubes;
    for (Cube& cube : cubes_of(s.get_model())) {
      if (cube.empty()) return {Cube{}};  // R is true
      if (cubes.size() >= max_cubes) throw too_many_cubes(max_cubes);
      block(s, initial, cube);
      cubes.push_back(std::move(cube));
      found_cubes(stats, cubes.size());
    }
  }
}

}  // namespace cbt
