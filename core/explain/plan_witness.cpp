// The plans of a cube Q of R, one at a time: an allowed state of Q that no plan found so far
// covers (the tautology check's witness, core/model/assumption.hpp), a plan from it (by search, or
// by the solver where the search gives up), and the plan's weakest precondition; Q is covered
// when the preconditions found, with the ruled-out states, hold it.
#include "core/explain/plan_witness.hpp"

#include <algorithm>
#include <span>

#include "core/encode/encoding.hpp"
#include "core/internal.hpp"
#include "core/model/assumption.hpp"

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
// of one node, where the plans branch too much for a search. The states of one search live in
// one pool of bit words and the plans in one trail of (leaf, previous entry), so that an
// outcome is two indices and a fallback's children start from it without copying.
class PlanSearch {
 public:
  PlanSearch(const Model& m, const Schedule& sched) : m_(m), sched_(sched), words_((m.conditions.size() + 63) / 64) {}

  // How the plans of the subtree at `id` fail from `values`, none of which may reach the goal:
  // the false precondition at the latest step any of them reaches, or (when some complete) the
  // first goal literal false at the end; not `explained` when the search gives up.
  PlanFailure failure(NodeId id, const std::vector<bool>& values) {
    deepest_ = PlanFailure{id, true, std::nullopt, std::nullopt, 0, std::nullopt};
    tracking_ = true;
    try {
      std::vector<Outcome> ends;
      run(id, start(values), ends);
      tracking_ = false;
      if (!ends.empty())
        for (Lit l : m_.goal)
          if (!holds(ends[0].state, l)) {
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
    try {
      std::vector<Outcome> ends;
      run(0, start(values), ends);
      for (const Outcome& o : ends)
        if (std::all_of(m_.goal.begin(), m_.goal.end(), [&](Lit l) { return holds(o.state, l); })) return leaves_of(o);
    } catch (const GiveUp&) {
      return std::nullopt;
    }
    throw std::logic_error("no plan from a state of R");
  }

 private:
  struct Outcome {
    std::uint32_t state;  // its first word in pool_
    std::int32_t trail;   // the last leaf of its plan in trail_, -1 for none
  };
  struct GiveUp {};

  // A fresh search from `values`: the pool holds that one state, the trail nothing.
  Outcome start(const std::vector<bool>& values) {
    leaves_run_ = 0;
    pool_.assign(words_, 0);
    trail_.clear();
    for (CondId c = 0; c < values.size(); ++c)
      if (values[c]) pool_[c / 64] |= std::uint64_t(1) << (c % 64);
    return {0, -1};
  }

  bool holds(std::uint32_t state, Lit l) const {
    return ((pool_[state + l.cond / 64] >> (l.cond % 64)) & 1) == l.positive;
  }

  std::vector<NodeId> leaves_of(Outcome o) const {
    std::vector<NodeId> out;
    for (std::int32_t k = o.trail; k >= 0; k = trail_[static_cast<std::size_t>(k)].second)
      out.push_back(trail_[static_cast<std::size_t>(k)].first);
    return out;
  }

  // Joins to `into` the outcomes of the subtree at `id` from `in`.
  void run(NodeId id, Outcome in, std::vector<Outcome>& into) {
    const Node& n = m_.nodes[id];
    switch (base_type(n.type)) {
      case NodeType::action:
      case NodeType::condition: return leaves(std::span<const NodeId>(&id, 1), in, into);
      case NodeType::parallel: return leaves(n.children, in, into);
      case NodeType::fallback:
        for (NodeId c : n.children) run(c, in, into);
        return;
      default: {  // a sequence: the decorators are the execution semantics' only
        std::vector<Outcome> now{in}, next;
        for (NodeId c : n.children) {
          next.clear();
          for (Outcome o : now) run(c, o, next);
          std::swap(now, next);
        }
        for (Outcome o : now) join(into, o);
      }
    }
  }

  // Leaves executed at one step: every precondition before any effect.
  void leaves(std::span<const NodeId> ids, Outcome in, std::vector<Outcome>& into) {
    leaves_run_ += ids.size();
    if (leaves_run_ > kSearchLeaves) throw GiveUp{};
    bool writes = false;
    for (NodeId id : ids) {
      const std::vector<Lit>& pre = sched_.actions[sched_.node_action[id]].pre;
      const auto false_literal = std::find_if(pre.begin(), pre.end(), [&](Lit l) { return !holds(in.state, l); });
      writes = writes || !sched_.actions[sched_.node_action[id]].post.empty();
      if (false_literal == pre.end()) continue;
      if (tracking_ && (!deepest_->leaf || sched_.start[id] > deepest_->step))
        *deepest_ = PlanFailure{deepest_->alternative, true, id, *false_literal, sched_.start[id], std::nullopt};
      return;
    }
    Outcome out = in;
    if (writes) {  // a new state: a copy of the old one with the effects
      out.state = static_cast<std::uint32_t>(pool_.size());
      pool_.resize(pool_.size() + words_);
      std::copy_n(pool_.begin() + in.state, words_, pool_.begin() + out.state);
      for (NodeId id : ids)
        for (Lit l : sched_.actions[sched_.node_action[id]].post) {
          const std::uint64_t bit = std::uint64_t(1) << (l.cond % 64);
          std::uint64_t& word = pool_[out.state + l.cond / 64];
          word = l.positive ? word | bit : word & ~bit;
        }
    }
    for (NodeId id : ids) {
      trail_.emplace_back(id, out.trail);
      out.trail = static_cast<std::int32_t>(trail_.size() - 1);
    }
    join(into, out);
  }

  bool same_state(std::uint32_t a, std::uint32_t b) const {
    return a == b || std::equal(pool_.begin() + a, pool_.begin() + a + words_, pool_.begin() + b);
  }

  // `o` joined to `into`, one outcome per end state.
  void join(std::vector<Outcome>& into, Outcome o) const {
    if (std::any_of(into.begin(), into.end(), [&](Outcome i) { return same_state(i.state, o.state); })) return;
    if (into.size() == kSearchStates) throw GiveUp{};
    into.push_back(o);
  }

  const Model& m_;
  const Schedule& sched_;
  const std::size_t words_;  // per state
  std::vector<std::uint64_t> pool_;
  std::vector<std::pair<NodeId, std::int32_t>> trail_;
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
      : m_(m),
        deadline_(deadline),
        workspace_(workspace),
        dont_care_(ruled_out(m)),
        sched_(schedule(m)),
        search_(m, sched_) {}

  // Plans for `cube` (a cube of R, or one that R and the ruled-out states cover) until their
  // states cover its allowed ones, or until `room` are listed: true when they cover it.
  bool cover(const Cube& cube, std::uint64_t room, std::vector<PlanWitness>& plans) {
    std::vector<Cube> covered;
    while (std::optional<std::vector<bool>> state =
               uncovered_state(m_.conditions.size(), covered, dont_care_, cube, deadline_)) {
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
    if (std::optional<std::vector<NodeId>> leaves = search_.from(values))
      return witness_of(m_, sched_, *leaves, values);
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
  if (std::optional<std::vector<bool>> bad =
          uncovered_state(m.conditions.size(), dnf, planner.dont_care(), state, deadline)) {
    out.counterexample = std::move(*bad);
    const Node& root = m.nodes[0];
    const std::vector<NodeId> alternatives =
        base_type(root.type) == NodeType::fallback ? root.children : std::vector<NodeId>{0};
    for (NodeId a : alternatives) out.alternatives.push_back(planner.search().failure(a, out.counterexample));
    out.fixes = nearest_fixes(m.conditions.size(), state, dnf, planner.dont_care(), max_plans, deadline);
    for (const Fix& f : out.fixes.fixes) {
      std::vector<PlanWitness> plans;
      planner.cover(f.state, 1, plans);
      out.fix_plans.push_back(std::move(plans.at(0)));
    }
    return out;
  }
  out.holds = true;
  out.more_plans = !planner.cover(state, max_plans, out.plans);
  return out;
}

}  // namespace cbt
