// The minimizer both engines feed: an irredundant cover of R by prime implicants.
//
// R is given as the disjunction D of the engine's cubes (exact, since an engine returns only
// after covering all of R), so "cube -> R" is the propositional check "cube & !D is unsat",
// made with the cube as assumptions against the clauses of !D. The unsat core of a successful
// check is itself an implicant and may drop several literals at once.
//
// Expansion. A literal found necessary stays necessary in every smaller implicant (if Q\{l}
// leaves R, so does any superset of its states), so each literal is tried once.
// Redundancy. Cubes are tried from the most specific (most literals) down; a cube is dropped
// when the states it covers are covered by the cubes still kept. Only cubes without a literal
// contrary to it can help, and they are restricted to it before the check.
#include <algorithm>
#include <unordered_map>

#include "core/encode.hpp"
#include "core/engines.hpp"

namespace cbt {
namespace {

class CubeSolver {
 public:
  CubeSolver(z3::context& ctx, std::size_t conditions) : ctx_(ctx), vars_(ctx) {
    for (std::size_t c = 0; c < conditions; ++c)
      vars_.push_back(ctx.bool_const(("m:" + std::to_string(c)).c_str()));
  }
  z3::expr lit(Lit l) const {
    z3::expr v = vars_[static_cast<int>(l.cond)];
    return l.positive ? v : !v;
  }
  z3::expr negated(const Cube& cube, const Cube& except = {}) const {  // !cube as a clause
    z3::expr_vector clause(ctx_);
    for (Lit l : cube)
      if (!std::binary_search(except.begin(), except.end(), l)) clause.push_back(!lit(l));
    return disjunction(ctx_, clause);
  }
  z3::context& ctx() const { return ctx_; }

 private:
  z3::context& ctx_;
  z3::expr_vector vars_;
};

bool contrary(const Cube& a, const Cube& b) {  // some literal of a is negated in b
  for (Lit l : a)
    if (std::binary_search(b.begin(), b.end(), l.negated())) return true;
  return false;
}

Cube expand(const CubeSolver& cs, z3::solver& not_r, Cube cube, const Deadline& deadline, Stats& stats) {
  std::size_t tested = 0;
  while (tested < cube.size()) {
    deadline.throw_if_expired();
    Cube candidate = cube;
    candidate.erase(candidate.begin() + static_cast<std::ptrdiff_t>(tested));
    z3::expr_vector assumptions(cs.ctx());
    std::unordered_map<unsigned, Lit> by_id;
    for (Lit l : candidate) {
      z3::expr a = cs.lit(l);
      assumptions.push_back(a);
      by_id.emplace(a.id(), l);
    }
    ++stats.solver_checks;
    if (checked(not_r.check(assumptions), not_r, deadline) == z3::sat) {
      ++tested;  // cube[tested] is necessary
      continue;
    }
    z3::expr_vector core = not_r.unsat_core();
    Cube kept;
    for (unsigned i = 0; i < core.size(); ++i) kept.push_back(by_id.at(core[static_cast<int>(i)].id()));
    std::sort(kept.begin(), kept.end());
    cube = std::move(kept);  // the literals already found necessary are all still here
  }
  return cube;
}

}  // namespace

std::vector<Cube> minimize(z3::context& ctx, std::vector<Cube> cubes, std::size_t conditions,
                           const Deadline& deadline, Stats& stats) {
  for (const Cube& c : cubes)
    if (c.empty()) return {Cube{}};
  CubeSolver cs(ctx, conditions);
  z3::solver not_r = boolean_solver(ctx);
  for (const Cube& c : cubes) not_r.add(cs.negated(c));

  std::vector<Cube> primes;
  for (Cube& c : cubes) primes.push_back(expand(cs, not_r, std::move(c), deadline, stats));
  std::sort(primes.begin(), primes.end());
  primes.erase(std::unique(primes.begin(), primes.end()), primes.end());
  for (const Cube& p : primes)
    if (p.empty()) return {Cube{}};

  std::stable_sort(primes.begin(), primes.end(),
                   [](const Cube& a, const Cube& b) { return a.size() > b.size(); });
  std::vector<bool> kept(primes.size(), true);
  z3::solver cover = boolean_solver(ctx);
  for (std::size_t i = 0; i < primes.size(); ++i) {
    deadline.throw_if_expired();
    cover.push();
    bool trivially_covered = false;
    for (std::size_t j = 0; j < primes.size() && !trivially_covered; ++j) {
      if (j == i || !kept[j] || contrary(primes[j], primes[i])) continue;
      z3::expr clause = cs.negated(primes[j], primes[i]);
      if (clause.is_false()) trivially_covered = true;  // primes[j] is contained in primes[i]
      cover.add(clause);
    }
    bool redundant = trivially_covered;
    if (!redundant) {
      ++stats.solver_checks;
      redundant = checked(cover.check(), cover, deadline) == z3::unsat;
    }
    cover.pop();
    if (redundant) kept[i] = false;
  }
  std::vector<Cube> result;
  for (std::size_t i = 0; i < primes.size(); ++i)
    if (kept[i]) result.push_back(std::move(primes[i]));
  std::sort(result.begin(), result.end(), [](const Cube& a, const Cube& b) {
    return a.size() != b.size() ? a.size() < b.size() : a < b;
  });
  return result;
}

}  // namespace cbt
