// The plans of a cube Q of R, one at a time: an allowed state of Q that no plan found so far
// covers (the tautology check's witness, core/assumption.hpp), a plan from it (by search, or
// by the solver where the search gives up), and the plan's weakest precondition; Q is covered
// when the preconditions found, with the ruled-out states, hold it.
#include "core/plan_witness.hpp"

#include <algorithm>

#include "core/assumption.hpp"
#include "core/encode.hpp"
#include "core/internal.hpp"

namespace cbt {
namespace {

// The steps of the plan that executes `leaves` and the states from which it runs and ends in
// the goal: the preconditions (a parallel's all before any effect) and goal literals that no
// earlier step wrote. Throws std::logic_error when `values` is not one of them (a bug).
PlanWitness witness_of(const Model& m, const Schedule& sched, const std::vector<NodeId>& leaves,
                       const std::vector<bool>& values) {
  PlanWitness out;
  out.steps.resize(sched.horizon);
  for (NodeId leaf : leaves) out.steps[sched.start[leaf]].push_back(leaf);
  for (std::vector<NodeId>& step : out.steps) std::sort(step.begin(), step.end());
  std::vector<std::int8_t> written(m.conditions.size(), -1), needed(m.conditions.size(), -1);
  auto require = [&](Lit l) {
    if (written[l.cond] < 0) needed[l.cond] = l.positive;
  };
  for (const std::vector<NodeId>& step : out.steps) {
    for (NodeId leaf : step)
      for (Lit l : sched.actions[sched.node_action[leaf]].pre) require(l);
    for (NodeId leaf : step)
      for (Lit l : sched.actions[sched.node_action[leaf]].post) written[l.cond] = l.positive;
  }
  for (Lit l : m.goal) require(l);
  for (CondId c = 0; c < m.conditions.size(); ++c)
    if (needed[c] >= 0) out.states.push_back({c, needed[c] == 1});
  if (!std::all_of(out.states.begin(), out.states.end(), [&](Lit l) { return values[l.cond] == l.positive; }))
    throw std::logic_error("a plan found from a state does not run from it");
  return out;
}

// A plan from a full state by search, no solver: the states each node's plans can end in from
// a given state (one plan kept per end state), composed along sequences and joined at
// fallbacks. Gives up (nullopt) past kSearchLeaves leaf executions or kSearchStates end states
// of one node, where the plans branch too much for a search.
class PlanSearch {
 public:
  static constexpr std::size_t kSearchLeaves = 200'000, kSearchStates = 256;
  PlanSearch(const Model& m, const Schedule& sched) : m_(m), sched_(sched) {}

  // How the plans of the subtree at `id` fail from `values`, none of which may reach the goal:
  // the false precondition at the latest step any of them reaches, or (when some complete) the
  // first goal literal false at the end; not `explained` when the search gives up.
  PlanFailure failure(NodeId id, const std::vector<bool>& values) {
    leaves_run_ = 0;
    deepest_ = PlanFailure{id, true, std::nullopt, std::nullopt, 0, std::nullopt};
    tracking_ = true;
    try {
      std::vector<Outcome> ends = run(id, {values, {}});
      tracking_ = false;
      if (!ends.empty())
        for (Lit l : m_.goal)
          if (ends[0].state[l.cond] != l.positive) {
            deepest_->leaf.reset();
            deepest_->false_literal.reset();
            deepest_->false_goal = l;
            break;
          }
      return *deepest_;
    } catch (const GiveUp&) {
      tracking_ = false;
      return PlanFailure{id, false, std::nullopt, std::nullopt, 0, std::nullopt};
    }
  }

  std::optional<std::vector<NodeId>> from(const std::vector<bool>& values) {
    leaves_run_ = 0;
    try {
      for (Outcome& o : run(0, {values, {}}))
        if (std::all_of(m_.goal.begin(), m_.goal.end(), [&](Lit l) { return o.state[l.cond] == l.positive; }))
          return std::move(o.leaves);
    } catch (const GiveUp&) {
      return std::nullopt;
    }
    throw std::logic_error("no plan from a state of R");
  }

 private:
  struct Outcome {
    std::vector<bool> state;
    std::vector<NodeId> leaves;
  };
  struct GiveUp {};

  std::vector<Outcome> run(NodeId id, Outcome in) {
    const Node& n = m_.nodes[id];
    switch (n.type) {
      case NodeType::action:
      case NodeType::condition: return leaves({id}, std::move(in));
      case NodeType::parallel: return leaves(n.children, std::move(in));
      case NodeType::fallback: {
        std::vector<Outcome> out;
        for (NodeId c : n.children) join(out, run(c, in));
        return out;
      }
      default: {  // a sequence: the decorators are the execution semantics' only
        std::vector<Outcome> now{std::move(in)};
        for (NodeId c : n.children) {
          std::vector<Outcome> next;
          for (Outcome& o : now) join(next, run(c, std::move(o)));
          now = std::move(next);
        }
        return now;
      }
    }
  }

  // Leaves executed at one step: every precondition before any effect.
  std::vector<Outcome> leaves(const std::vector<NodeId>& ids, Outcome in) {
    leaves_run_ += ids.size();
    if (leaves_run_ > kSearchLeaves) throw GiveUp{};
    for (NodeId id : ids) {
      const std::vector<Lit>& pre = sched_.actions[sched_.node_action[id]].pre;
      const auto false_literal =
          std::find_if(pre.begin(), pre.end(), [&](Lit l) { return in.state[l.cond] != l.positive; });
      if (false_literal == pre.end()) continue;
      if (tracking_ && (!deepest_->leaf || sched_.start[id] > deepest_->step))
        *deepest_ = PlanFailure{deepest_->alternative, true, id, *false_literal, sched_.start[id], std::nullopt};
      return {};
    }
    for (NodeId id : ids) {
      const Node& n = m_.nodes[id];
      if (n.type == NodeType::action)
        for (Lit l : m_.actions[n.action].post) in.state[l.cond] = l.positive;
      in.leaves.push_back(id);
    }
    std::vector<Outcome> out;
    out.push_back(std::move(in));
    return out;
  }

  // `more` joined to `into`, one outcome per end state.
  static void join(std::vector<Outcome>& into, std::vector<Outcome> more) {
    for (Outcome& o : more)
      if (std::none_of(into.begin(), into.end(), [&](const Outcome& i) { return i.state == o.state; })) {
        if (into.size() == kSearchStates) throw GiveUp{};
        into.push_back(std::move(o));
      }
  }

  const Model& m_;
  const Schedule& sched_;
  std::size_t leaves_run_ = 0;
  bool tracking_ = false;
  std::optional<PlanFailure> deepest_;
};

// A plan from a full state by the solver, for when the search gives up: a model of the compact
// encoding with the time-0 conditions fixed to that state, read back from its selectors (the
// leaves it chooses).
class PlanFinder {
 public:
  PlanFinder(z3::context& ctx, const Model& m, const Deadline& deadline)
      : m_(m), deadline_(deadline), e_(encode_compact(ctx, m)), s_(boolean_solver(ctx)) {
    for (const Family& f : e_.families())
      for (unsigned k = 0; k < f.terms.size(); ++k) s_.add(f.terms[k]);
  }

  std::uint64_t variables() const { return e_.num_variables(); }

  std::vector<NodeId> from(const std::vector<bool>& values) {
    z3::expr_vector fixed(e_.ctx());
    for (CondId c = 0; c < m_.conditions.size(); ++c) fixed.push_back(values[c] ? e_.state(c, 0) : !e_.state(c, 0));
    if (checked(s_.check(fixed), s_, deadline_) != z3::sat) throw std::logic_error("no plan from a state of R");
    const z3::model model = s_.get_model();
    std::vector<NodeId> leaves;
    for (NodeId id = 0; id < m_.nodes.size(); ++id) {
      const NodeType t = m_.nodes[id].type;
      if ((t == NodeType::action || t == NodeType::condition) && model.eval(e_.selected()[id], true).is_true())
        leaves.push_back(id);
    }
    return leaves;
  }

 private:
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

namespace {

// Plans that cover cubes of R, one at a time (see the top of the file), by search or solver.
class Planner {
 public:
  Planner(const Model& m, const Deadline& deadline, Workspace& workspace)
      : m_(m), deadline_(deadline), workspace_(workspace), dont_care_(ruled_out(m)), sched_(schedule(m)), search_(m, sched_) {}

  // Plans for `cube` (a cube of R, or one that R and the ruled-out states cover) until their
  // states cover its allowed ones, or until `room` are listed: true when they cover it.
  bool cover(const Cube& cube, std::uint64_t room, std::vector<PlanWitness>& plans) {
    std::vector<Cube> covered;
    while (std::optional<std::vector<bool>> state = uncovered_state(m_.conditions.size(), covered, dont_care_, cube, deadline_)) {
      if (plans.size() == room) return false;
      deadline_.throw_if_expired();
      PlanWitness w = plan_from(*state);
      w.states = meet(cube, w.states);
      covered.push_back(w.states);
      plans.push_back(std::move(w));
    }
    return true;
  }

  PlanSearch& search() { return search_; }
  const std::vector<Cube>& dont_care() const { return dont_care_; }

 private:
  PlanWitness plan_from(const std::vector<bool>& values) {
    if (std::optional<std::vector<NodeId>> leaves = search_.from(values)) return witness_of(m_, sched_, *leaves, values);
    std::vector<NodeId> leaves;
    watched(workspace_, deadline_, [&](z3::context& ctx) {
      if (!finder_) finder_.emplace(ctx, m_, deadline_);
      leaves = finder_->from(values);
      return finder_->variables();
    });
    return witness_of(m_, sched_, leaves, values);
  }

  const Model& m_;
  const Deadline& deadline_;
  Workspace& workspace_;
  const std::vector<Cube> dont_care_;
  const Schedule sched_;
  PlanSearch search_;
  std::optional<PlanFinder> finder_;  // made when the search first gives up
};

}  // namespace

PlanWitnesses plan_witnesses(const Model& m, const std::vector<Cube>& dnf, std::uint64_t max_plans,
                             const Deadline& deadline, Workspace& workspace) {
  PlanWitnesses out;
  Planner planner(m, deadline, workspace);
  std::uint64_t listed = 0;
  for (const Cube& cube : dnf) {
    std::vector<PlanWitness> plans;
    if (!planner.cover(cube, max_plans - listed, plans)) break;
    listed += plans.size();
    out.plans.push_back(std::move(plans));
  }
  out.cubes_left_out = dnf.size() - out.plans.size();
  return out;
}

PlanCheck check_state_plans(const Model& m, const Cube& state, const std::vector<Cube>& dnf, std::uint64_t max_plans,
                            const Deadline& deadline, Workspace& workspace) {
  PlanCheck out;
  Planner planner(m, deadline, workspace);
  if (!allowed_within(planner.dont_care(), state, deadline)) {
    out.ruled_out = true;
    return out;
  }
  if (std::optional<std::vector<bool>> bad = uncovered_state(m.conditions.size(), dnf, planner.dont_care(), state, deadline)) {
    out.counterexample = std::move(*bad);
    const Node& root = m.nodes[0];
    const std::vector<NodeId> alternatives = root.type == NodeType::fallback ? root.children : std::vector<NodeId>{0};
    for (NodeId a : alternatives) out.alternatives.push_back(planner.search().failure(a, out.counterexample));
    return out;
  }
  out.holds = true;
  out.more_plans = !planner.cover(state, max_plans, out.plans);
  return out;
}

}  // namespace cbt
