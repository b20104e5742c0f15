// The allsat engine: projected model enumeration (the default).
//
// Loop: ask the solver for an initial state not yet covered from which some plan runs. The
// model fixes that plan's actions, and with them the whole trajectory, so the set of initial
// states from which this very plan runs is a cube: every precondition (and goal literal) that
// no earlier step of the plan has written must hold at time 0. That cube is what a minimal
// unsat core over the time-0 literals would be (each of its literals is needed, and together
// they suffice); computing it by one forward pass over the plan is exact and costs no solver
// call. Block the cube and repeat until unsat. Each round covers at least one new initial
// state, so the loop ends, and the blocked cubes together are exactly R.
#include <algorithm>

#include "core/encode/encoding.hpp"
#include "core/engines/solver_for.hpp"
#include "core/internal.hpp"

namespace cbt {
namespace {

// The weakest precondition of one plan, as a cube over the time-0 conditions.
class PlanRequirement {
 public:
  explicit PlanRequirement(std::size_t conditions) : written_(conditions, -1), needed_(conditions, -1) {}

  void require(Lit l) {  // l must hold now
    std::int8_t& w = written_[l.cond];
    if (w >= 0) {
      if (bool(w) != l.positive) throw std::logic_error("model runs a plan whose precondition fails");
      return;
    }
    std::int8_t& n = needed_[l.cond];
    if (n >= 0 && bool(n) != l.positive) throw std::logic_error("plan needs c and !c at time 0");
    if (n < 0) touched_.push_back(l.cond);
    n = l.positive;
  }
  void write(Lit l) {
    if (written_[l.cond] < 0 && needed_[l.cond] < 0) touched_.push_back(l.cond);
    written_[l.cond] = l.positive;
  }
  Cube take() {  // the cube, and a clean slate for the next plan
    Cube cube;
    for (CondId c : touched_) {
      if (needed_[c] >= 0) cube.push_back({c, bool(needed_[c])});
      written_[c] = needed_[c] = -1;
    }
    touched_.clear();
    std::sort(cube.begin(), cube.end());
    cube.erase(std::unique(cube.begin(), cube.end()), cube.end());
    return cube;
  }

 private:
  std::vector<std::int8_t> written_, needed_;  // -1 unknown, 0 false, 1 true
  std::vector<CondId> touched_;
};

// The cube of the plan a model of the encoding runs: its weakest precondition over time 0.
class PlanReader {
 public:
  PlanReader(const Encoding& e, const Model& m) : e_(e), m_(m), wp_(m.conditions.size()) {}
  Cube operator()(const z3::model& plan) {
    const auto& actions = e_.sched().actions;
    for (std::uint32_t t = 0; t < e_.horizon(); ++t) {
      step_.clear();
      const auto& ids = e_.slots(t);
      for (std::size_t k = 0; k < ids.size(); ++k)
        if (plan.eval(e_.slot_var(t, k), true).is_true()) step_.push_back(ids[k]);
      for (ActionId a : step_)  // a parallel's preconditions all hold before any effect
        for (Lit l : actions[a].pre) wp_.require(l);
      for (ActionId a : step_)
        for (Lit l : actions[a].post) wp_.write(l);
    }
    for (Lit l : m_.goal) wp_.require(l);
    return wp_.take();
  }

 private:
  const Encoding& e_;
  const Model& m_;
  PlanRequirement wp_;
  std::vector<ActionId> step_;
};

}  // namespace

std::vector<Cube> enumerate_allsat(z3::solver& kept, const Model& m, const Deadline& deadline, std::uint64_t max_cubes,
                                   Stats& stats) {
  z3::context& ctx = kept.ctx();
  Encoding e = encode_compact(ctx, m);
  stats.encoding_variables = e.num_variables();
  stats.encoding_assertions = e.num_assertions();
  SolverFor solver(kept, e.num_variables());
  z3::solver& s = solver.get();
  for (const Family& f : e.families())
    for (unsigned k = 0; k < f.terms.size(); ++k) s.add(f.terms[k]);
  z3::expr_vector initial(ctx);
  for (CondId c = 0; c < m.conditions.size(); ++c) initial.push_back(e.state(c, 0));
  PlanReader read(e, m);
  return enumerate_cubes(
      s, initial, [&](const z3::model& plan) { return std::vector<Cube>{read(plan)}; }, deadline, max_cubes, stats);
}

}  // namespace cbt
