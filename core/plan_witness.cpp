// The plans of a cube Q of R, one at a time: an allowed state of Q that no plan found so far
// covers (the tautology check's witness, core/assumption.hpp), a plan from it (a model of the
// compact encoding with the time-0 conditions fixed to that state), and the plan's weakest
// precondition; Q is covered when the preconditions found, with the ruled-out states, hold it.
// The plan is read back from the model's selectors: the leaves it chooses, each at its step.
#include "core/plan_witness.hpp"

#include <algorithm>

#include "core/assumption.hpp"
#include "core/encode.hpp"
#include "core/internal.hpp"

namespace cbt {
namespace {

class PlanFinder {
 public:
  PlanFinder(z3::context& ctx, const Model& m, const Deadline& deadline)
      : m_(m), deadline_(deadline), e_(encode_compact(ctx, m)), s_(boolean_solver(ctx)) {
    for (const Family& f : e_.families())
      for (unsigned k = 0; k < f.terms.size(); ++k) s_.add(f.terms[k]);
  }

  std::uint64_t variables() const { return e_.num_variables(); }

  // A plan from the full state `values`, which must be in R.
  PlanWitness from(const std::vector<bool>& values) {
    z3::expr_vector fixed(e_.ctx());
    for (CondId c = 0; c < m_.conditions.size(); ++c) fixed.push_back(values[c] ? e_.state(c, 0) : !e_.state(c, 0));
    if (checked(s_.check(fixed), s_, deadline_) != z3::sat) throw std::logic_error("no plan from a state of R");
    const z3::model model = s_.get_model();
    PlanWitness out;
    out.steps.resize(e_.horizon());
    for (NodeId id = 0; id < m_.nodes.size(); ++id) {
      const NodeType t = m_.nodes[id].type;
      if ((t == NodeType::action || t == NodeType::condition) && model.eval(e_.selected()[id], true).is_true())
        out.steps[e_.sched().start[id]].push_back(id);
    }
    out.states = weakest_precondition(out.steps);
    if (!std::all_of(out.states.begin(), out.states.end(), [&](Lit l) { return values[l.cond] == l.positive; }))
      throw std::logic_error("a plan read from a model does not run from the model's state");
    return out;
  }

 private:

  // The states from which the plan's steps run and end in the goal: the preconditions (a
  // parallel's all before any effect) and goal literals that no earlier step wrote.
  Cube weakest_precondition(const std::vector<std::vector<NodeId>>& steps) const {
    const std::vector<Action>& actions = e_.sched().actions;
    std::vector<std::int8_t> written(m_.conditions.size(), -1), needed(m_.conditions.size(), -1);
    auto require = [&](Lit l) {
      if (written[l.cond] < 0) needed[l.cond] = l.positive;
    };
    for (const std::vector<NodeId>& step : steps) {
      for (NodeId leaf : step)
        for (Lit l : actions[e_.sched().node_action[leaf]].pre) require(l);
      for (NodeId leaf : step)
        for (Lit l : actions[e_.sched().node_action[leaf]].post) written[l.cond] = l.positive;
    }
    for (Lit l : m_.goal) require(l);
    Cube out;
    for (CondId c = 0; c < m_.conditions.size(); ++c)
      if (needed[c] >= 0) out.push_back({c, needed[c] == 1});
    return out;
  }

  const Model& m_;
  const Deadline& deadline_;
  Encoding e_;
  z3::solver s_;
};

// `cube` and `more`, both holding `state` (so they agree).
Cube meet(const Cube& cube, const Cube& more) {
  Cube out = cube;
  for (Lit l : more)
    if (std::none_of(cube.begin(), cube.end(), [&](Lit c) { return c.cond == l.cond; })) out.push_back(l);
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

PlanWitnesses plan_witnesses(const Model& m, const std::vector<Cube>& dnf, std::uint64_t max_plans,
                             const Deadline& deadline, Workspace& workspace) {
  PlanWitnesses out;
  const std::vector<Cube> dont_care = ruled_out(m);
  watched(workspace, deadline, [&](z3::context& ctx) {
    PlanFinder finder(ctx, m, deadline);
    std::uint64_t listed = 0;
    for (const Cube& cube : dnf) {
      std::vector<PlanWitness> plans;
      std::vector<Cube> covered;
      bool fits = true;
      while (std::optional<std::vector<bool>> state = uncovered_state(m.conditions.size(), covered, dont_care, cube, deadline)) {
        if (listed + plans.size() == max_plans) {
          fits = false;
          break;
        }
        PlanWitness w = finder.from(*state);
        w.states = meet(cube, w.states);
        covered.push_back(w.states);
        plans.push_back(std::move(w));
      }
      if (!fits) break;
      listed += plans.size();
      out.plans.push_back(std::move(plans));
    }
    return finder.variables();
  });
  out.cubes_left_out = dnf.size() - out.plans.size();
  return out;
}

}  // namespace cbt
