#include "core/explain/diagnose.hpp"

#include <algorithm>
#include <functional>

#include "core/encode/encoding.hpp"
#include "core/encode/execution.hpp"
#include "core/explain/outcome_findings.hpp"
#include "core/internal.hpp"
#include "core/model/assumption.hpp"
#include "core/semantics/outcome_form.hpp"

namespace cbt {

std::string_view to_string(Finding::Code code) {
  switch (code) {
    case Finding::Code::unused_action: return "unused-action";
    case Finding::Code::unused_condition: return "unused-condition";
    case Finding::Code::unreachable_child: return "unreachable-child";
    case Finding::Code::dead_node: return "dead-node";
    case Finding::Code::always_fails: return "always-fails";
    case Finding::Code::always_succeeds: return "always-succeeds";
    case Finding::Code::goal_unreachable: return "goal-unreachable";
    case Finding::Code::never_returns: return "never-returns";
    case Finding::Code::round_robin_last_succeeds: return "round-robin-last-succeeds";
    case Finding::Code::recovery_never_helps: return "recovery-never-helps";
    case Finding::Code::single_point_of_failure: return "single-point-of-failure";
  }
  return "";
}

namespace {

std::string quoted(const std::string& s) { return "'" + s + "'"; }

std::string literal_name(const Model& m, Lit l) { return (l.positive ? "" : "!") + m.conditions[l.cond]; }

// The actions no node uses, and the conditions that neither the tree nor the goal nor the
// assumption mentions.
void unused(const Model& m, std::vector<Finding>& out) {
  std::vector<bool> used_action(m.actions.size(), false), mentioned(m.conditions.size(), false);
  auto mention = [&](const std::vector<Lit>& lits) {
    for (Lit l : lits) mentioned[l.cond] = true;
  };
  for (const Node& n : m.nodes) {
    if (n.type == NodeType::action) used_action[n.action] = true;
    if (n.type == NodeType::condition) mentioned[n.lit.cond] = true;
  }
  for (ActionId a = 0; a < m.actions.size(); ++a)
    if (used_action[a]) {
      mention(m.actions[a].pre);
      mention(m.actions[a].post);
    } else {
      out.push_back({Finding::Code::unused_action, std::nullopt, a,
                     "action " + quoted(m.actions[a].name) + " is defined but no node uses it"});
    }
  mention(m.goal);
  for (const Clause& c : m.assume) mention(c);
  for (CondId c = 0; c < m.conditions.size(); ++c)
    if (!mentioned[c])
      out.push_back({Finding::Code::unused_condition, std::nullopt, c,
                     "condition " + quoted(m.conditions[c]) +
                         " is mentioned by no node, no action a node uses, the goal nor the assumption"});
}

// One solver that the questions of a diagnosis share: terms named once so that each check
// assumes a variable, and every model found handed to `learn`, to spare the questions it
// already answers.
class Asker {
 public:
  Asker(z3::context& ctx, const Deadline& deadline, std::function<void(const z3::model&)> learn)
      : ctx_(ctx), deadline_(deadline), s_(boolean_solver(ctx)), learn_(std::move(learn)) {}

  void add(const z3::expr& e) { s_.add(e); }
  void add(const z3::expr_vector& v) { s_.add(v); }

  // The clauses of the assumption over the time-0 variables of the conditions.
  void assume(const std::vector<Clause>& clauses, const std::function<z3::expr(CondId)>& initial) {
    for (const Clause& clause : clauses) {
      z3::expr_vector lits(ctx_);
      for (Lit l : clause) lits.push_back(l.positive ? initial(l.cond) : !initial(l.cond));
      s_.add(disjunction(ctx_, lits));
    }
  }

  // A variable equal to `term`, to assume in a check.
  z3::expr name(const z3::expr& term) {
    z3::expr v = ctx_.bool_const(("q" + std::to_string(names_++)).c_str());
    s_.add(v == term);
    return v;
  }

  bool sat(std::initializer_list<z3::expr> assumed) {
    z3::expr_vector v(ctx_);
    for (const z3::expr& a : assumed) v.push_back(a);
    if (checked(s_.check(v), s_, deadline_) != z3::sat) return false;
    learn_(s_.get_model());
    return true;
  }

  unsigned names() const { return names_; }
  z3::context& ctx() const { return ctx_; }
  const Deadline& deadline() const { return deadline_; }

 private:
  z3::context& ctx_;
  const Deadline& deadline_;
  z3::solver s_;
  std::function<void(const z3::model&)> learn_;
  unsigned names_ = 0;
};

// Calls judge(id, parent) on every node but the root (whose fate is the goal's finding), in
// preorder, unless it flagged an ancestor: judge returns true to flag a node (unreachable or
// dead), and what is below it is not asked about.
void top_down(const Model& m, const Deadline& deadline, const std::function<bool(NodeId, NodeId)>& judge) {
  std::vector<NodeId> parent(m.nodes.size(), 0);
  for (NodeId id = 0; id < m.nodes.size(); ++id)
    for (NodeId c : m.nodes[id].children) parent[c] = id;
  std::vector<bool> flagged(m.nodes.size(), false);
  for (NodeId id = 1; id < m.nodes.size(); ++id) {
    if (!flagged[parent[id]]) deadline.throw_if_expired();
    flagged[id] = flagged[parent[id]] || judge(id, parent[id]);
  }
}

// goal-unreachable, when no `what` succeeds and ends in the goal (`reaches()` false): `none`
// when none even succeeds (`succeeds()` false), else the goal literal that no `what` ends with
// (`ends_with(i)` false for goal[i]), or all of them at once.
template <class Reaches, class Succeeds, class EndsWith>
void goal_finding(const Model& m, Reaches reaches, Succeeds succeeds, EndsWith ends_with, const std::string& none,
                  const std::string& what, std::vector<Finding>& out) {
  if (reaches()) return;
  std::string reason = "R is false: ";
  if (!succeeds()) {
    reason += none;
  } else {
    std::size_t g = 0;
    while (g < m.goal.size() && ends_with(g)) ++g;
    reason += g == m.goal.size() ? "no " + what + " ends with every goal literal at once"
                                 : "no " + what + " ends with " + quoted(literal_name(m, m.goal[g]));
  }
  out.push_back({Finding::Code::goal_unreachable, std::nullopt, 0, reason});
}

// The same over a solver: `target` success and the goal, each final_goal[i] goal[i] at the end.
void goal_finding(Asker& ask, const Model& m, const z3::expr& target, const z3::expr& success,
                  const std::vector<z3::expr>& final_goal, const std::string& none, const std::string& what,
                  std::vector<Finding>& out) {
  goal_finding(
      m, [&] { return ask.sat({target}); }, [&] { return ask.sat({success}); },
      [&](std::size_t i) { return ask.sat({ask.name(success && final_goal[i])}); }, none, what, out);
}

std::string unreachable_reason(NodeType parent) {
  switch (base_type(parent)) {
    case NodeType::fallback:
      return "never ticked: an earlier child of the fallback succeeds from every state that ticks it";
    case NodeType::sequence:
      return "never ticked: an earlier child of the sequence fails from every state that ticks it";
    case NodeType::parallel:
      return "never ticked: the parallel is decided before its turn from every state that ticks it";
    case NodeType::if_then_else:
      return "never ticked: the if_then_else's first child takes the other branch from every state that ticks it";
    default: return "never ticked from any allowed initial state";
  }
}

// The node findings of the execution semantics, top down, from four questions about node id:
// whether some allowed run ticks it, some successful one (reaching the goal) does, some tick
// of it fails, some succeeds.
struct NodeQuestions {
  std::function<bool(NodeId)> ticked, in_success, fails, succeeds;
};
void node_findings(const Model& m, const Deadline& deadline, const NodeQuestions& q, std::vector<Finding>& out) {
  top_down(m, deadline, [&](NodeId id, NodeId parent) {
    if (!q.ticked(id)) {
      out.push_back({Finding::Code::unreachable_child, id, 0, unreachable_reason(m.nodes[parent].type)});
      return true;
    }
    if (!q.in_success(id)) {
      out.push_back({Finding::Code::dead_node, id, 0,
                     std::string("no run that succeeds") + (m.goal.empty() ? "" : " and reaches the goal") +
                         " ticks it (nor anything below it)"});
      return true;
    }
    // A condition whose test is the same wherever the run reaches it, an action whose
    // precondition is false wherever it does (one that always holds is what a well-built tree
    // ensures, not a finding).
    const Node& n = m.nodes[id];
    if (n.type == NodeType::round_robin && !n.wrap_around && q.succeeds(n.children.back()))
      out.push_back({Finding::Code::round_robin_last_succeeds, id, 0,
                     "its last child succeeds from some allowed state, and then the round_robin returns Failure "
                     "(without wrap_around, Nav2's RoundRobin fails once its last child has returned)"});
    const bool condition = n.type == NodeType::condition;
    if (!condition && (n.type != NodeType::action || m.actions[n.action].pre.empty())) return false;
    const std::string what =
        condition ? quoted(literal_name(m, n.lit)) : "the precondition of " + quoted(m.actions[n.action].name);
    if (condition && !q.fails(id))
      out.push_back({Finding::Code::always_succeeds, id, 0,
                     what + " holds in every allowed state that ticks it: the test tests nothing"});
    else if (!q.succeeds(id))
      out.push_back({Finding::Code::always_fails, id, 0, what + " is false in every allowed state that ticks it"});
    return false;
  });
}

// The questions about each node under the execution semantics, over the tick's circuit; with
// Model::choices (an outcome form), each check asks for some combination of outcomes. A model
// found is learnt from by its run with no failure, which is one of those combinations.
class RunQuestions {
 public:
  RunQuestions(z3::context& ctx, const Model& m, const Deadline& deadline)
      : m_(m),
        seen_{std::vector<bool>(m.nodes.size()), std::vector<bool>(m.nodes.size()), std::vector<bool>(m.nodes.size()),
              std::vector<bool>(m.nodes.size())},
        e_(encode_execution(ctx, m, true)),
        ask_(ctx, deadline, [this](const z3::model& model) { learn(model); }),
        target_(ask_.name(e_.target)) {
    ask_.add(e_.definitions);
    ask_.assume(m.assume, [&](CondId c) { return e_.initial[static_cast<int>(c)]; });
  }

  void nodes(std::vector<Finding>& out) {
    ask_.sat({target_});  // a successful run, when there is one, answers for every node it ticks
    node_findings(m_, ask_.deadline(),
                  {[&](NodeId id) { return seen_.ticked[id] || ask_.sat({ticks_where(id, Outcome::any)}); },
                   [&](NodeId id) {
                     return seen_.in_success[id] || ask_.sat({ticks_where(id, Outcome::any), target_});
                   },
                   [&](NodeId id) { return seen_.lost[id] || ask_.sat({ticks_where(id, Outcome::failure)}); },
                   [&](NodeId id) { return seen_.won[id] || ask_.sat({ticks_where(id, Outcome::success)}); }},
                  out);
  }

  std::uint64_t variables() const { return m_.conditions.size() + e_.defined.size() + ask_.names(); }

  void goal(std::vector<Finding>& out) {
    goal_finding(ask_, m_, target_, ask_.name(e_.root), e_.final_goal,
                 "the tree fails from every allowed initial state", "run that succeeds", out);
  }

 private:
  enum class Outcome { any, success, failure };
  // A variable true when some tick of node `id` happens (with that outcome).
  z3::expr ticks_where(NodeId id, Outcome outcome) {
    z3::expr_vector some(ask_.ctx());
    for (const NodeTick& t : e_.ticks[id])
      some.push_back(outcome == Outcome::any ? t.ticked
                                             : t.ticked && (outcome == Outcome::success ? t.result : !t.result));
    return ask_.name(disjunction(ask_.ctx(), some));
  }

  // What the run from a model's initial state shows.
  void learn(const z3::model& model) {
    Cube full;
    for (CondId c = 0; c < m_.conditions.size(); ++c)
      full.push_back({c, model.eval(e_.initial[static_cast<int>(c)], true).is_true()});
    for_each_run(m_, full, ask_.deadline(), [&](TracedRun&& run) {
      for (const TickStep& step : run.trace) {
        seen_.ticked[step.node] = true;
        seen_.in_success[step.node] = seen_.in_success[step.node] || run.success;
        (step.success() ? seen_.won : seen_.lost)[step.node] = true;
      }
      return false;
    });
  }

  const Model& m_;
  // What the runs of the models found so far showed, by node: ticked, by a run that succeeded,
  // with each result.
  struct Seen {
    std::vector<bool> ticked, in_success, won, lost;
  } seen_;
  ExecutionEncoding e_;
  Asker ask_;
  z3::expr target_;
};

// The same questions for a tree whose runs are not one tick, from all of its runs from allowed
// states (under every combination of `outcomes`): exact, without a solver.
class RunsAlone {
 public:
  RunsAlone(const Model& m, const Deadline& deadline, OutcomeChoice outcomes)
      : m_(m),
        deadline_(deadline),
        outcomes_(outcomes),
        dont_care_(ruled_out(m)),
        ticked_(m.nodes.size()),
        in_success_(m.nodes.size()),
        won_(m.nodes.size()),
        lost_(m.nodes.size()) {
    for_each_allowed(m_, [&](TracedRun&& run) {
      reaches_ = reaches_ || run.success;
      succeeds_ = succeeds_ || run.success || run.false_goal;
      if (run.never_returns && !never_) never_ = run.states;
      for (const TickStep& step : run.trace) {
        ticked_[step.node] = true;
        in_success_[step.node] = in_success_[step.node] || run.success;
        if (step.status == TickStatus::success) won_[step.node] = true;
        if (step.status == TickStatus::failure) lost_[step.node] = true;
      }
    });
  }

  void nodes(std::vector<Finding>& out) {
    auto of = [](const std::vector<bool>& seen) { return [&seen](NodeId id) { return bool(seen[id]); }; };
    node_findings(m_, deadline_, {of(ticked_), of(in_success_), of(lost_), of(won_)}, out);
  }

  void goal(std::vector<Finding>& out) {
    if (never_) {
      std::string states;
      for (Lit l : *never_) states += (states.empty() ? "" : " & ") + literal_name(m_, l);
      out.push_back({Finding::Code::never_returns, NodeId{0}, 0,
                     "from the allowed states " + (states.empty() ? std::string("true") : states) +
                         " the root returns RUNNING forever (tickWhileRunning() would not return): they are not in R"});
    }
    goal_finding(
        m_, [&] { return reaches_; }, [&] { return succeeds_; }, [&](std::size_t i) { return ends_with(i); },
        "the tree fails from every allowed initial state", "run that succeeds", out);
  }

 private:
  template <class Visit>
  void for_each_allowed(const Model& m, Visit visit) {
    for_each_run(
        m, {}, deadline_,
        [&](TracedRun&& run) {
          if (allowed_within(dont_care_, run.states, deadline_)) visit(std::move(run));
          return true;
        },
        true, outcomes_);
  }

  // Whether some allowed run succeeds and ends with goal[i], the other goal literals aside.
  bool ends_with(std::size_t i) {
    Model one = m_;
    one.goal = {m_.goal[i]};
    bool some = false;
    for_each_allowed(one, [&](TracedRun&& run) { some = some || run.success; });
    return some;
  }

  const Model& m_;
  const Deadline& deadline_;
  OutcomeChoice outcomes_;  // every combination of outcomes, under robust and possible
  std::vector<Cube> dont_care_;
  std::vector<bool> ticked_, in_success_, won_, lost_;
  bool reaches_ = false, succeeds_ = false;
  std::optional<Cube> never_;  // the states of a run that never returns
};

// The questions about each node under the plans semantics, over the compact encoding, whose
// selectors say which nodes a plan is made of. A plan either runs to success or is no plan
// at all, so only dead nodes and the goal can be found: which child a tick reaches, what a
// test returns where it is reached, are notions of the execution semantics.
class PlanQuestions {
 public:
  PlanQuestions(z3::context& ctx, const Model& m, const Deadline& deadline)
      : m_(m),
        in_plan_(m.nodes.size(), false),
        e_(encode_compact(ctx, m)),
        ask_(ctx, deadline, [this](const z3::model& model) { learn(model); }),
        target_(ctx.bool_val(true)) {
    for (const Family& f : e_.families())
      if (f.name != "goal")
        for (unsigned k = 0; k < f.terms.size(); ++k) ask_.add(f.terms[k]);
    ask_.assume(m.assume, [&](CondId c) { return e_.state(c, 0); });
    z3::expr_vector goal(ctx);
    for (Lit l : m.goal) {
      final_goal_.push_back(e_.state(l, e_.horizon()));
      goal.push_back(final_goal_.back());
    }
    target_ = ask_.name(conjunction(ctx, goal));
  }

  void nodes(std::vector<Finding>& out) {
    ask_.sat({target_});
    top_down(m_, ask_.deadline(), [&](NodeId id, NodeId) {
      if (in_plan_[id] || ask_.sat({ask_.name(e_.selected()[id]), target_})) return false;
      out.push_back({Finding::Code::dead_node, id, 0,
                     std::string("no plan that runs") + (m_.goal.empty() ? "" : " and reaches the goal") +
                         " is made with it (nor with anything below it)"});
      return true;
    });
  }

  std::uint64_t variables() const { return e_.num_variables() + ask_.names(); }

  void goal(std::vector<Finding>& out) {
    goal_finding(ask_, m_, target_, ask_.ctx().bool_val(true), final_goal_,
                 "no plan of the tree runs from any allowed initial state", "plan that runs", out);
  }

 private:
  // The nodes of the plan a model chooses, when it reaches the goal.
  void learn(const z3::model& model) {
    if (!model.eval(target_, true).is_true()) return;
    for (NodeId id = 0; id < m_.nodes.size(); ++id)
      in_plan_[id] = in_plan_[id] || model.eval(e_.selected()[id], true).is_true();
  }

  const Model& m_;
  std::vector<bool> in_plan_;  // by node: part of a plan found that runs and reaches the goal
  Encoding e_;
  Asker ask_;
  z3::expr target_;
  std::vector<z3::expr> final_goal_;
};

// The model whose circuit answers the node questions under the outcomes of `options`: the outcome
// form of a one-tick tree (core/semantics/outcome_form.hpp), its counter false at the start;
// the tree itself under nominal outcomes or when none of its ticks may fail.
Model questioned(const Model& m, const Options& options) {
  if (options.outcomes == OutcomeMode::nominal) return m;
  const FailureBound bound = failure_bound(m, options.max_failures);
  if (bound.most == 0) return m;
  OutcomeForm form = outcome_form(m, bound.counter, false);
  for (CondId c : form.model.failure_counter) form.model.assume.push_back({{c, false}});
  return std::move(form.model);
}

// Asks the questions of `Questions` (RunQuestions, PlanQuestions) in one context.
template <class Questions>
void ask(Workspace& workspace, const Model& m, const Deadline& deadline, std::vector<Finding>& out) {
  watched(workspace, deadline, [&](z3::context& ctx) {
    Questions q(ctx, m, deadline);
    q.nodes(out);
    q.goal(out);
    return q.variables();
  });
}

}  // namespace

Diagnosis diagnose(const Model& m, const Options& options, Workspace& workspace) {
  Diagnosis out;
  const Deadline deadline{std::chrono::milliseconds(options.timeout_ms)};
  unused(m, out.findings);
  out.status = guarded(
      [&] {
        if (!allowed_within(ruled_out(m), {}, deadline)) {
          out.message = kUnsatisfiableAssumption;
          return Status::unsatisfiable_assumption;
        }
        const bool outcomes = options.semantics == Semantics::execution && options.outcomes != OutcomeMode::nominal;
        if (options.semantics == Semantics::execution && (!one_tick_exact(m) || has_one_tick_form(m))) {
          RunsAlone runs(m, deadline, outcomes ? outcome_choice(options) : OutcomeChoice{});
          runs.nodes(out.findings);
          runs.goal(out.findings);
        } else if (options.semantics == Semantics::execution)
          ask<RunQuestions>(workspace, questioned(m, options), deadline, out.findings);
        else
          ask<PlanQuestions>(workspace, m, deadline, out.findings);
        return outcomes ? outcome_findings(m, options, workspace, deadline, out.findings, out.message) : Status::solved;
      },
      deadline, options.timeout_ms, out.message);
  if (out.status != Status::solved) out.findings.clear();
  out.time_ms = deadline.elapsed_ms();
  return out;
}

}  // namespace cbt
