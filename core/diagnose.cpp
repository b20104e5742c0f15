#include "core/diagnose.hpp"

#include <algorithm>

#include "core/assumption.hpp"
#include "core/encode.hpp"
#include "core/encode_execution.hpp"
#include "core/internal.hpp"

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

// The questions about each node, asked of one solver holding the circuit and the assumption.
class Questions {
 public:
  Questions(z3::context& ctx, const Model& m, const Deadline& deadline)
      : ctx_(ctx),
        m_(m),
        deadline_(deadline),
        seen_{std::vector<bool>(m.nodes.size()), std::vector<bool>(m.nodes.size()), std::vector<bool>(m.nodes.size()),
              std::vector<bool>(m.nodes.size())},
        e_(encode_execution(ctx, m, true)),
        s_(boolean_solver(ctx)),
        target_(name(e_.target)) {
    s_.add(e_.definitions);
    for (const Clause& clause : m.assume) {
      z3::expr_vector lits(ctx);
      for (Lit l : clause) lits.push_back(l.positive ? e_.initial[static_cast<int>(l.cond)] : !e_.initial[static_cast<int>(l.cond)]);
      s_.add(disjunction(ctx, lits));
    }
  }

  void nodes(std::vector<Finding>& out) {
    std::vector<bool> flagged(m_.nodes.size(), false);  // unreachable or dead, with its subtree
    std::vector<NodeId> parent(m_.nodes.size(), 0);
    for (NodeId id = 0; id < m_.nodes.size(); ++id)
      for (NodeId c : m_.nodes[id].children) parent[c] = id;
    sat({target_});  // a successful run, when there is one, answers for every node it ticks
    for (NodeId id = 1; id < m_.nodes.size(); ++id) {  // the root's fate is the goal's finding
      if (flagged[parent[id]]) {
        flagged[id] = true;
        continue;
      }
      deadline_.throw_if_expired();
      if (!seen_.ticked[id] && !sat({ticks_where(id, Outcome::any)})) {
        flagged[id] = true;
        out.push_back({Finding::Code::unreachable_child, id, 0, unreachable_reason(m_.nodes[parent[id]].type)});
        continue;
      }
      if (!seen_.in_success[id] && !sat({ticks_where(id, Outcome::any), target_})) {
        flagged[id] = true;
        out.push_back({Finding::Code::dead_node, id, 0,
                       std::string("no run that succeeds") + (m_.goal.empty() ? "" : " and reaches the goal") +
                           " ticks it (nor anything below it)"});
        continue;
      }
      leaf(id, out);
    }
  }

  std::uint64_t variables() const { return m_.conditions.size() + e_.defined.size() + names_; }

  void goal(std::vector<Finding>& out) {
    if (sat({target_})) return;
    std::string reason = "R is false: ";
    if (!sat({name(e_.root)})) {
      reason += "the tree fails from every allowed initial state";
    } else {
      const auto g = std::find_if(e_.final_goal.begin(), e_.final_goal.end(),
                                  [&](const z3::expr& holds) { return !sat({name(e_.root && holds)}); });
      reason += g == e_.final_goal.end()
                    ? "no run that succeeds ends with every goal literal at once"
                    : "no run that succeeds ends with " +
                          quoted(literal_name(m_, m_.goal[static_cast<std::size_t>(g - e_.final_goal.begin())]));
    }
    out.push_back({Finding::Code::goal_unreachable, std::nullopt, 0, reason});
  }

 private:
  static std::string unreachable_reason(NodeType parent) {
    switch (parent) {
      case NodeType::fallback: return "never ticked: an earlier child of the fallback succeeds from every state that ticks it";
      case NodeType::sequence: return "never ticked: an earlier child of the sequence fails from every state that ticks it";
      case NodeType::parallel: return "never ticked: the parallel is decided before its turn from every state that ticks it";
      default: return "never ticked from any allowed initial state";
    }
  }

  // A condition whose test is the same wherever the tick reaches it, an action whose
  // precondition is false wherever it does (one that always holds is what a well-built tree
  // ensures, not a finding).
  void leaf(NodeId id, std::vector<Finding>& out) {
    const Node& n = m_.nodes[id];
    const bool condition = n.type == NodeType::condition;
    if (!condition && (n.type != NodeType::action || m_.actions[n.action].pre.empty())) return;
    const std::string what =
        condition ? quoted(literal_name(m_, n.lit)) : "the precondition of " + quoted(m_.actions[n.action].name);
    if (condition && !seen_.lost[id] && !sat({ticks_where(id, Outcome::failure)}))
      out.push_back({Finding::Code::always_succeeds, id, 0, what + " holds in every allowed state that ticks it: the test tests nothing"});
    else if (!seen_.won[id] && !sat({ticks_where(id, Outcome::success)}))
      out.push_back({Finding::Code::always_fails, id, 0, what + " is false in every allowed state that ticks it"});
  }

  enum class Outcome { any, success, failure };
  // A variable true when some tick of node `id` happens (with that outcome).
  z3::expr ticks_where(NodeId id, Outcome outcome) {
    z3::expr_vector some(ctx_);
    for (const NodeTick& t : e_.ticks[id])
      some.push_back(outcome == Outcome::any ? t.ticked : t.ticked && (outcome == Outcome::success ? t.result : !t.result));
    return name(disjunction(ctx_, some));
  }

  // What the run from a model's initial state shows, to spare the questions it answers.
  void learn(const z3::model& model) {
    Cube full;
    for (CondId c = 0; c < m_.conditions.size(); ++c)
      full.push_back({c, model.eval(e_.initial[static_cast<int>(c)], true).is_true()});
    for_each_run(m_, full, deadline_, [&](TracedRun&& run) {
      for (const TickStep& step : run.trace) {
        seen_.ticked[step.node] = true;
        seen_.in_success[step.node] = seen_.in_success[step.node] || run.success;
        (step.success ? seen_.won : seen_.lost)[step.node] = true;
      }
      return false;
    });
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
    learn(s_.get_model());
    return true;
  }

  z3::context& ctx_;
  const Model& m_;
  const Deadline& deadline_;
  unsigned names_ = 0;  // before target_, which is named first
  // What the runs of the models found so far showed, by node: ticked, by a run that succeeded,
  // with each result.
  struct Seen {
    std::vector<bool> ticked, in_success, won, lost;
  } seen_;
  ExecutionEncoding e_;
  z3::solver s_;
  z3::expr target_;
};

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
        watched(workspace, deadline, [&](z3::context& ctx) {
          Questions q(ctx, m, deadline);
          q.nodes(out.findings);
          q.goal(out.findings);
          return q.variables();
        });
        return Status::solved;
      },
      deadline, options.timeout_ms, out.message);
  if (out.status != Status::solved) out.findings.clear();
  out.time_ms = deadline.elapsed_ms();
  return out;
}

}  // namespace cbt
