// Tree diagnostics (core/explain/diagnose.hpp) against the tests' own tick simulator: on random trees
// with decorators and random assumptions, the findings are exactly those brute force over
// every allowed initial state gives; and as documents, the linter and the option show them.
#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <optional>
#include <random>

#include "bench/generators.hpp"
#include "core/explain/diagnose.hpp"
#include "server/handlers.hpp"
#include "tests/run_support.hpp"
#include "tests/support.hpp"

namespace cbt {
namespace {

using test::allowed;

// What brute force says of each node over the allowed initial states: ticked at all, ticked by
// a run that succeeds (and reaches the goal), and the results it returned when ticked.
struct Seen {
  std::vector<bool> ticked, in_success, won, lost;
  bool any_success = false;
};

// With `outcomes`, over every combination of outcomes with at most outcomes->most_failures failures.
Seen simulate_all(const Model& m, std::optional<OutcomeChoice> outcomes) {
  const std::size_t n = m.nodes.size();
  Seen out{std::vector<bool>(n), std::vector<bool>(n), std::vector<bool>(n), std::vector<bool>(n)};
  auto see = [&](const std::vector<test::BruteStep>& trace, bool ok) {
    out.any_success = out.any_success || ok;
    for (const test::BruteStep& step : trace) {
      out.ticked[step.node] = true;
      out.in_success[step.node] = out.in_success[step.node] || ok;
      (step.success ? out.won : out.lost)[step.node] = true;
    }
  };
  for (std::uint64_t s0 = 0; s0 < (std::uint64_t(1) << m.conditions.size()); ++s0) {
    if (!allowed(m, s0)) continue;
    if (outcomes) {
      test::for_each_brute_outcome(m, s0, outcomes->most_failures, see);
      continue;
    }
    std::vector<test::BruteStep> trace;
    std::uint64_t s = s0;
    bool ok = test::tick_brute(m, 0, s, &trace);
    for (Lit l : m.goal) ok = ok && bool((s >> l.cond) & 1) == l.positive;
    see(trace, ok);
  }
  return out;
}

// The same from the runs of a tree whose runs are not one tick: core's run from each allowed
// full state (held against BehaviorTree.CPP by tests/conformance/), and whether one never returns.
Seen simulate_all_runs(const Model& m, bool& never, std::optional<OutcomeChoice> outcomes) {
  const std::size_t n = m.nodes.size();
  Seen out{std::vector<bool>(n), std::vector<bool>(n), std::vector<bool>(n), std::vector<bool>(n)};
  Deadline deadline{test::kTestBudget};
  for (std::uint64_t s0 = 0; s0 < (std::uint64_t(1) << m.conditions.size()); ++s0) {
    if (!allowed(m, s0)) continue;
    Cube full;
    for (CondId c = 0; c < m.conditions.size(); ++c) full.push_back({c, bool((s0 >> c) & 1)});
    for_each_run(
        m, full, deadline,
        [&](TracedRun&& run) {
          out.any_success = out.any_success || run.success;
          never = never || run.never_returns;
          for (const TickStep& step : run.trace) {
            out.ticked[step.node] = true;
            out.in_success[step.node] = out.in_success[step.node] || run.success;
            if (step.status == TickStatus::success) out.won[step.node] = true;
            if (step.status == TickStatus::failure) out.lost[step.node] = true;
          }
          return outcomes.has_value();  // one run per full state, else one per combination
        },
        true, outcomes.value_or(OutcomeChoice{}));
  }
  return out;
}

// Calls `judge` on every node but the root, in preorder, unless it flagged an ancestor (judge
// returns true to flag a node: what is below it is not asked about).
void judge_top_down(const Model& m, const std::function<bool(NodeId)>& judge) {
  std::vector<bool> flagged(m.nodes.size(), false);
  std::vector<NodeId> parent(m.nodes.size(), 0);
  for (NodeId id = 0; id < m.nodes.size(); ++id)
    for (NodeId c : m.nodes[id].children) parent[c] = id;
  for (NodeId id = 1; id < m.nodes.size(); ++id) flagged[id] = flagged[parent[id]] || judge(id);
}

// The findings the documentation promises, from brute force: codes and nodes in order; with
// `outcomes`, of the runs under every combination of outcomes.
std::vector<std::pair<Finding::Code, NodeId>> expected_node_findings(const Model& m,
                                                                     std::optional<OutcomeChoice> outcomes = {}) {
  bool never = false;
  const Seen seen = one_tick_exact(m) ? simulate_all(m, outcomes) : simulate_all_runs(m, never, outcomes);
  std::vector<std::pair<Finding::Code, NodeId>> out;
  judge_top_down(m, [&](NodeId id) {
    if (!seen.ticked[id]) {
      out.push_back({Finding::Code::unreachable_child, id});
      return true;
    }
    if (!seen.in_success[id]) {
      out.push_back({Finding::Code::dead_node, id});
      return true;
    }
    const Node& n = m.nodes[id];
    if (n.type == NodeType::round_robin && !n.wrap_around && seen.won[n.children.back()])
      out.push_back({Finding::Code::round_robin_last_succeeds, id});
    const bool condition = n.type == NodeType::condition;
    const bool action_with_pre = n.type == NodeType::action && !m.actions[n.action].pre.empty();
    if (condition && !seen.lost[id])
      out.push_back({Finding::Code::always_succeeds, id});
    else if ((condition || action_with_pre) && !seen.won[id])
      out.push_back({Finding::Code::always_fails, id});
    return false;
  });
  if (never) out.push_back({Finding::Code::never_returns, 0});
  if (!seen.any_success) out.push_back({Finding::Code::goal_unreachable, 0});
  return out;
}

// The findings under the plans semantics, from brute force: a node is dead when no plan that
// runs from an allowed state (and reaches the goal) executes a leaf below it.
std::vector<std::pair<Finding::Code, NodeId>> expected_plan_findings(const Model& m) {
  std::vector<bool> in_plan(m.nodes.size(), false);
  bool any = false;
  const std::vector<test::Plan> plans = test::plans_of(m, 0, 1'000'000);
  for (std::uint64_t s0 = 0; s0 < (std::uint64_t(1) << m.conditions.size()); ++s0) {
    if (!allowed(m, s0)) continue;
    for (const test::Plan& p : plans)
      if (test::runs(m, p, s0)) {
        any = true;
        for (const test::Step& step : p)
          for (NodeId leaf : step.leaves) in_plan[leaf] = true;
      }
  }
  for (NodeId id = static_cast<NodeId>(m.nodes.size()); id-- > 0;)  // children after parents
    for (NodeId c : m.nodes[id].children) in_plan[id] = in_plan[id] || in_plan[c];
  std::vector<std::pair<Finding::Code, NodeId>> out;
  judge_top_down(m, [&](NodeId id) {
    if (in_plan[id]) return false;
    out.push_back({Finding::Code::dead_node, id});
    return true;
  });
  if (!any) out.push_back({Finding::Code::goal_unreachable, 0});
  return out;
}

// Diagnoses 400 trees of `tree(i)` (every odd one under a random assumption) under `o` and
// expects the findings about nodes and the goal that `expected` gives; returns how often each
// code came.
std::map<Finding::Code, int> expect_brute_force_findings(
    Options o, std::uint32_t seed, const std::function<std::optional<Model>(std::uint32_t)>& tree,
    const std::function<std::vector<std::pair<Finding::Code, NodeId>>(const Model&)>& expected) {
  std::mt19937 rng(seed);
  o.timeout_ms = test::kTestBudget.count();
  Workspace workspace;
  std::map<Finding::Code, int> seen_codes;
  for (std::uint32_t i = 0; i < 400; ++i) {
    std::optional<Model> m = tree(i);
    if (!m) continue;
    if (i % 2) m->assume = test::random_assumption(*m, rng, 0, 2);  // none to two clauses of one or two literals
    const Diagnosis d = diagnose(*m, o, workspace);
    const std::string what = "tree " + std::to_string(i);
    if (d.status == Status::unsatisfiable_assumption) continue;
    EXPECT_EQ(d.status, Status::solved) << what << ": " << d.message;
    std::vector<std::pair<Finding::Code, NodeId>> got;
    for (const Finding& f : d.findings) {
      ++seen_codes[f.code];
      EXPECT_FALSE(f.reason.empty());
      if (f.code == Finding::Code::unused_action || f.code == Finding::Code::unused_condition) continue;
      got.push_back({f.code, f.code == Finding::Code::single_point_of_failure ? f.item : f.node.value_or(0)});
    }
    EXPECT_EQ(got, expected(*m)) << what;
  }
  return seen_codes;
}

Options semantics_options(Semantics semantics) {
  Options o;
  o.semantics = semantics;
  return o;
}

TEST(Diagnose, FindingsAreThoseOfBruteForceOnRandomTrees) {
  std::map<Finding::Code, int> seen_codes = expect_brute_force_findings(
      semantics_options(Semantics::execution), 41,
      [](std::uint32_t i) -> std::optional<Model> {
        bench::RandomParams p;
        p.conditions = 2 + i % 6;
        p.actions = 1 + i % 5;
        p.nodes = 3 + (7 * i) % 25;
        p.decorator_share = 0.25;
        p.btcpp_share = i % 3 == 0 ? 0.25 : 0;                    // if_then_else, always_success, always_failure
        return test::under_v3(bench::random_tree(30000 + i, p));  // the circuit's questions: one tick
      },
      [](const Model& m) { return expected_node_findings(m); });
  for (Finding::Code c : {Finding::Code::unused_action, Finding::Code::unused_condition,
                          Finding::Code::unreachable_child, Finding::Code::dead_node, Finding::Code::always_fails,
                          Finding::Code::always_succeeds, Finding::Code::goal_unreachable})
    EXPECT_GT(seen_codes[c], 3) << to_string(c);  // every code is exercised
}

// Trees whose runs are not one tick (BehaviorTree.CPP 4's pauses under parallels and reactive
// nodes, a sequence_with_memory ticked again) and, with `nav2`, trees with Nav2's nodes
// (recovery and round_robin have a one-tick form whose copies are not the tree's nodes): the
// findings come from their runs. Returns how often each code was found.
std::map<Finding::Code, int> findings_from_runs(std::uint32_t seed, bool nav2) {
  int trees = 0;
  std::map<Finding::Code, int> seen_codes = expect_brute_force_findings(
      semantics_options(Semantics::execution), 47,
      [&](std::uint32_t i) -> std::optional<Model> {
        bench::RandomParams p;
        p.conditions = 2 + i % 5;
        p.actions = 1 + i % 4;
        p.nodes = 4 + (7 * i) % 22;
        p.decorator_share = 0.3;
        p.btcpp_share = 0.25;
        p.memory_share = 0.5;
        p.nav2_share = nav2 ? 0.4 : 0;
        Model m = bench::random_tree(seed + i, p);
        if (one_tick_exact(m) && !has_one_tick_form(m)) return std::nullopt;
        ++trees;
        return m;
      },
      [](const Model& m) { return expected_node_findings(m); });
  EXPECT_GT(trees, 100);
  return seen_codes;
}

TEST(Diagnose, TreesWhoseRunsAreNotOneTickAreDiagnosedFromTheirRuns) {
  std::map<Finding::Code, int> seen_codes = findings_from_runs(46000, false);
  for (Finding::Code c : {Finding::Code::unreachable_child, Finding::Code::dead_node, Finding::Code::always_fails,
                          Finding::Code::never_returns, Finding::Code::goal_unreachable})
    EXPECT_GT(seen_codes[c], 2) << to_string(c);
}

TEST(Diagnose, TreesWithNav2NodesAreDiagnosedFromTheirRuns) {
  std::map<Finding::Code, int> seen_codes = findings_from_runs(47000, true);
  for (Finding::Code c : {Finding::Code::unreachable_child, Finding::Code::dead_node, Finding::Code::always_fails,
                          Finding::Code::goal_unreachable, Finding::Code::round_robin_last_succeeds})
    EXPECT_GT(seen_codes[c], 2) << to_string(c);
}

TEST(Diagnose, PlanFindingsAreThoseOfBruteForceOnRandomTrees) {
  std::map<Finding::Code, int> seen_codes = expect_brute_force_findings(
      semantics_options(Semantics::plans), 43,
      [](std::uint32_t i) -> std::optional<Model> {
        Model m = test::small_random_tree(60000, i, 25);
        if (!validate(m).empty()) return std::nullopt;
        return m;
      },
      expected_plan_findings);
  for (Finding::Code c : {Finding::Code::dead_node, Finding::Code::goal_unreachable})
    EXPECT_GT(seen_codes[c], 3) << to_string(c);
}

// The tree without a branch, rebuilt by recursion from the documentation's words: the recovery
// `parent` replaced by its first child, or the fallback `parent` without its child `child`.
Model brute_without(const Model& m, NodeId parent, NodeId child) {
  Model out = m;
  out.nodes.clear();
  std::function<NodeId(NodeId)> copy = [&](NodeId id) -> NodeId {
    if (id == parent && m.nodes[id].type == NodeType::recovery) return copy(m.nodes[id].children[0]);
    const auto at = static_cast<NodeId>(out.nodes.size());
    out.nodes.push_back(m.nodes[id]);
    out.nodes[at].children.clear();
    for (NodeId c : m.nodes[id].children)
      if (id != parent || c != child) {
        const NodeId copied = copy(c);
        out.nodes[at].children.push_back(copied);
      }
    return at;
  };
  copy(0);
  return out;
}

// Robust R for at most `most` failures on the allowed states, by brute force.
std::vector<bool> allowed_robust(const Model& m, std::uint32_t most) {
  std::vector<bool> r = test::simulate_outcomes(m, OutcomeMode::robust, most);
  const std::vector<bool> allowed = test::allowed_states(m);
  for (std::size_t s = 0; s < r.size(); ++s) r[s] = r[s] && allowed[s];
  return r;
}

// recovery-never-helps and single-point-of-failure from brute force, for `asked` failures at
// most, after the node findings `found`: each fallback child after the first and each
// recovery's second child, outside the flagged subtrees, whose removal leaves robust R the same
// for k = 0 .. min(asked, 8) and `asked` (unbounded: none asked); each may_fail action used
// whose one failure alone leaves no state of nominal R robust.
std::vector<std::pair<Finding::Code, NodeId>> expected_outcome_findings(
    const Model& m, std::optional<std::uint32_t> asked, const std::vector<std::pair<Finding::Code, NodeId>>& found) {
  std::vector<std::uint32_t> ks;
  for (std::uint32_t k = 0; k <= 8 && (!asked || k <= *asked); ++k) ks.push_back(k);
  if (!asked || *asked > 8) ks.push_back(asked.value_or(~std::uint32_t(0)));
  std::vector<bool> flagged(m.nodes.size(), false);
  for (const auto& [code, id] : found)
    flagged[id] = flagged[id] || code == Finding::Code::unreachable_child || code == Finding::Code::dead_node;
  for (NodeId id = 0; id < m.nodes.size(); ++id)
    for (NodeId c : m.nodes[id].children) flagged[c] = flagged[c] || flagged[id];
  std::vector<std::pair<Finding::Code, NodeId>> out;
  for (NodeId id = 0; id < m.nodes.size(); ++id) {
    const Node& n = m.nodes[id];
    const bool fallback = base_type(n.type) == NodeType::fallback;
    if (flagged[id] || (!fallback && n.type != NodeType::recovery)) continue;
    for (std::size_t i = 1; i < (fallback ? n.children.size() : 2); ++i) {
      if (flagged[n.children[i]]) continue;
      const Model cut = brute_without(m, id, n.children[i]);
      if (std::all_of(ks.begin(), ks.end(),
                      [&](std::uint32_t k) { return allowed_robust(m, k) == allowed_robust(cut, k); }))
        out.push_back({Finding::Code::recovery_never_helps, n.children[i]});
    }
  }
  const std::vector<bool> allowed = test::allowed_states(m), nominal = test::simulate_ticks(m);
  bool some = false;
  for (std::size_t s = 0; s < nominal.size(); ++s) some = some || (nominal[s] && allowed[s]);
  for (ActionId a = 0; some && a < m.actions.size(); ++a) {
    const bool used = std::any_of(m.nodes.begin(), m.nodes.end(),
                                  [&](const Node& n) { return n.type == NodeType::action && n.action == a; });
    if (!used || !m.actions[a].may_fail) continue;
    Model alone = m;
    for (ActionId b = 0; b < alone.actions.size(); ++b) alone.actions[b].may_fail = a == b;
    const std::vector<bool> r = allowed_robust(alone, 1);
    if (std::none_of(r.begin(), r.end(), [](bool b) { return b; }))
      out.push_back({Finding::Code::single_point_of_failure, a});
  }
  return out;
}

// Under robust and possible, k from 0 to unbounded: the node findings of the runs under every
// combination of outcomes, then recovery-never-helps and single-point-of-failure, as the brute
// force gives them, on random trees with may_fail actions (one tick each: the brute force's
// reach), Nav2's nodes in every fourth (diagnosed from their runs: their one-tick form copies
// nodes).
TEST(Diagnose, OutcomeFindingsAreThoseOfBruteForceOnRandomTrees) {
  std::map<Finding::Code, int> seen_codes;
  for (const auto& [mode, k] :
       std::vector<std::pair<OutcomeMode, std::optional<std::uint32_t>>>{{OutcomeMode::robust, 1},
                                                                         {OutcomeMode::possible, 0},
                                                                         {OutcomeMode::robust, std::nullopt},
                                                                         {OutcomeMode::possible, 2}}) {
    Options o = semantics_options(Semantics::execution);
    o.outcomes = mode;
    o.max_failures = k;
    const OutcomeChoice choice = outcome_choice(o);
    for (const auto& [code, times] : expect_brute_force_findings(
             o, 53,
             [&](std::uint32_t i) -> std::optional<Model> {
               bench::RandomParams p;
               p.conditions = 1 + i % 6;
               p.actions = 1 + i % 5;
               p.nodes = 1 + (7 * i) % 16;
               p.max_children = 3;
               p.decorator_share = 0.25;
               p.btcpp_share = i % 3 == 0 ? 0.2 : 0;
               p.nav2_share = i % 4 == 1 ? 0.3 : 0;
               p.may_fail_share = 0.5;
               Model m = test::under_v3(bench::random_tree(70000 + i, p));
               if (!one_tick_exact(m)) return std::nullopt;
               return m;
             },
             [&](const Model& m) {
               std::vector<std::pair<Finding::Code, NodeId>> out = expected_node_findings(m, choice);
               std::vector<std::pair<Finding::Code, NodeId>> more = expected_outcome_findings(m, k, out);
               out.insert(out.end(), more.begin(), more.end());
               return out;
             }))
      seen_codes[code] += times;
  }
  for (Finding::Code c : {Finding::Code::unreachable_child, Finding::Code::dead_node, Finding::Code::always_fails,
                          Finding::Code::always_succeeds, Finding::Code::goal_unreachable,
                          Finding::Code::recovery_never_helps, Finding::Code::single_point_of_failure})
    EXPECT_GT(seen_codes[c], 3) << to_string(c);
}

// examples/exec_outcomes_nav2.json: FollowPath's failure sets Blocked, which ClearLocalCostmap
// does not clear, so its RecoveryNode's second try fails again: only the outer BackUp helps.
// Under the door of docs/input-format.md whose Open may fail too, nothing recovers from Open.
TEST(Diagnose, TheNavigatorsLocalRecoveryNeverHelpsAndAFailingOpenBreaksTheDoor) {
  std::string nav = test::slurp(std::string(CBTREQ_SOURCE_DIR) + "/examples/exec_outcomes_nav2.json");
  nav.insert(nav.rfind("\"max_failures\""), "\"diagnose\": true, ");
  const server::Reply r = server::handle_requirements(nav, {});
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(nlohmann::json::parse(r.body)["diagnostics"], nlohmann::json::parse(R"J([
    {"pointer": "/tree/children/0/children/1/children/1", "code": "recovery-never-helps",
     "reason": "removing it leaves robust R unchanged for max_failures 0 to 1: it turns no failure into a success"}])J"));
  const std::string door = R"({"conditions": ["Locked", "HasKey"],
    "actions": {"Unlock": {"pre": ["HasKey"], "post": ["!Locked"], "may_fail": true},
                "Open": {"pre": ["!Locked"], "post": [], "may_fail": true}},
    "tree": {"type": "sequence", "children": [
      {"type": "fallback", "children": [
        {"type": "condition", "condition": "!Locked"},
        {"type": "retry", "count": 2, "child": {"type": "action", "action": "Unlock"}}]},
      {"type": "action", "action": "Open"}]},
    "options": {"semantics": "execution", "outcomes": "robust", "diagnose": true}})";
  const server::Reply d = server::handle_requirements(door, {});
  ASSERT_EQ(d.status, 200) << d.body;
  EXPECT_EQ(nlohmann::json::parse(d.body)["diagnostics"], nlohmann::json::parse(R"J([
    {"pointer": "/actions/Open", "code": "single-point-of-failure",
     "reason": "one failure of 'Open' breaks every state of nominal R: no branch of the tree recovers from it"}])J"));
  const server::Reply lint = server::handle_lint(door, {});
  ASSERT_EQ(lint.status, 200) << lint.body;
  EXPECT_EQ(lint.findings, 1);
}

TEST(Diagnose, UnusedDefinitionsAreNamed) {
  const Model m = test::model_of(R"({"conditions": ["a", "spare"],
    "actions": {"Used": {"pre": ["a"], "post": ["b"]}, "Idle": {"pre": ["lonely"]}},
    "tree": {"type": "action", "action": "Used"}})");
  Options o;
  o.semantics = Semantics::execution;
  Workspace workspace;
  const Diagnosis d = diagnose(m, o, workspace);
  ASSERT_EQ(d.status, Status::solved);
  std::vector<std::string> lines;
  for (const Finding& f : d.findings) lines.push_back(std::string(to_string(f.code)) + " " + f.reason);
  EXPECT_EQ(lines, (std::vector<std::string>{
                       "unused-action action 'Idle' is defined but no node uses it",
                       "unused-condition condition 'spare' is mentioned by no node, no action a node uses, the goal "
                       "nor the assumption",
                       "unused-condition condition 'lonely' is mentioned by no node, no action a node uses, the goal "
                       "nor the assumption"}));
}

TEST(Diagnose, TheGoalLiteralNoRunReachesIsNamed) {
  // The sequence succeeds from a, and clears c: the goal c & d fails for c.
  const Model m = test::model_of(R"({"actions": {"Go": {"pre": ["a"], "post": ["!c", "d"]}},
    "tree": {"type": "action", "action": "Go"}, "goal": ["d", "c"], "options": {"semantics": "execution"}})");
  Options o;
  o.semantics = Semantics::execution;
  Workspace workspace;
  const Diagnosis d = diagnose(m, o, workspace);
  ASSERT_EQ(d.findings.size(), 1u);
  EXPECT_EQ(d.findings[0].code, Finding::Code::goal_unreachable);
  EXPECT_EQ(d.findings[0].reason, "R is false: no run that succeeds ends with 'c'");
}

// Nav2's recovery actions in a RoundRobin without wrap_around: BackUp, the last, succeeds, and
// the RoundRobin returns Failure; with wrap_around it is no finding.
TEST(Diagnose, ARoundRobinWhoseLastChildSucceedsIsNamed) {
  const std::string doc =
      R"({"actions": {"FollowPath": {"pre": ["MapClear", "!Blocked"]}, "Clear": {"post": ["MapClear"]},
    "BackUp": {"post": ["!Blocked"]}},
    "tree": {"type": "recovery", "number_of_retries": 2, "children": [{"type": "action", "action": "FollowPath"},
      {"type": "round_robin", WRAP "children": [{"type": "action", "action": "Clear"}, {"type": "action", "action": "BackUp"}]}]},
    "options": {"semantics": "execution"}})";
  Options o;
  o.semantics = Semantics::execution;
  Workspace workspace;
  for (const bool wrap : {false, true}) {
    std::string text = doc;
    text.replace(text.find("WRAP"), 4, wrap ? R"("wrap_around": true,)" : "");
    const Diagnosis d = diagnose(test::model_of(text), o, workspace);
    const auto found = std::find_if(d.findings.begin(), d.findings.end(), [](const Finding& f) {
      return f.code == Finding::Code::round_robin_last_succeeds;
    });
    ASSERT_EQ(found != d.findings.end(), !wrap);
    if (!wrap) {
      EXPECT_EQ(found->node, NodeId{2});
      EXPECT_NE(found->reason.find("returns Failure"), std::string::npos) << found->reason;
    }
  }
}

TEST(Diagnose, UnderPlansADeadBranchAndTheGoalAreNamed) {
  // The first branch undoes its own precondition: no plan is made with it. Under the
  // execution semantics it is ticked and fails, and the fallback goes on (NeedX always fails).
  const std::string doc = R"({"actions": {"Drop": {"post": ["!x"]}, "NeedX": {"pre": ["x"], "post": ["done"]},
    "Other": {"pre": ["y"], "post": ["done"]}},
    "tree": {"type": "fallback", "children": [
      {"type": "sequence", "name": "hopeless", "children": [{"type": "action", "action": "Drop"},
                                                           {"type": "action", "action": "NeedX"}]},
      {"type": "action", "action": "Other"}]}, "goal": ["done"]})";
  Workspace workspace;
  Options o;
  const Model m = test::model_of(doc);
  Diagnosis d = diagnose(m, o, workspace);
  ASSERT_EQ(d.status, Status::solved) << d.message;
  ASSERT_EQ(d.findings.size(), 1u);
  EXPECT_EQ(d.findings[0].code, Finding::Code::dead_node);
  EXPECT_EQ(d.findings[0].node, NodeId{1});
  EXPECT_EQ(d.findings[0].reason,
            "no plan that runs and reaches the goal is made with it (nor with anything below it)");
  o.semantics = Semantics::execution;
  d = diagnose(m, o, workspace);
  ASSERT_EQ(d.findings.size(), 1u);
  EXPECT_EQ(d.findings[0].code, Finding::Code::always_fails);
  EXPECT_EQ(d.findings[0].node, NodeId{3});

  // Go clears c: no plan ends with the goal's c.
  o.semantics = Semantics::plans;
  d = diagnose(test::model_of(R"({"actions": {"Go": {"pre": ["a"], "post": ["!c", "d"]}},
    "tree": {"type": "action", "action": "Go"}, "goal": ["d", "c"]})"),
               o, workspace);
  ASSERT_EQ(d.findings.size(), 1u);
  EXPECT_EQ(d.findings[0].code, Finding::Code::goal_unreachable);
  EXPECT_EQ(d.findings[0].reason, "R is false: no plan that runs ends with 'c'");
  d = diagnose(test::model_of(R"({"actions": {"Go": {"pre": ["a", "b"]}}, "tree": {"type": "action", "action": "Go"},
    "assume": [["!a", "!b"]]})"),
               o, workspace);
  ASSERT_EQ(d.findings.size(), 1u);
  EXPECT_EQ(d.findings[0].reason, "R is false: no plan of the tree runs from any allowed initial state");
}

const char* kDoor = R"({"conditions": ["Open", "Locked", "Key", "Unused"],
  "actions": {"Unlock": {"pre": ["Locked", "Key"], "post": ["!Locked"]},
              "OpenIt": {"pre": ["!Open", "!Locked"], "post": ["Open"]},
              "Kick": {"pre": ["Open"]}},
  "tree": {"type": "fallback", "name": "get in", "children": [
    {"type": "condition", "condition": "Open", "name": "open already?"},
    {"type": "sequence", "children": [
      {"type": "fallback", "children": [{"type": "condition", "condition": "!Locked"}, {"type": "action", "action": "Unlock"}]},
      {"type": "action", "action": "OpenIt"}]},
    {"type": "action", "action": "Kick", "name": "kick it"}]}})";

TEST(Diagnose, TheOptionAddsDiagnosticsWithPointersAndNames) {
  std::string doc = kDoor;
  doc = doc.substr(0, doc.size() - 1) + R"(, "options": {"semantics": "execution", "diagnose": true}})";
  const server::Reply r = server::handle_requirements(doc, {});
  ASSERT_EQ(r.status, 200) << r.body;
  const nlohmann::json got = nlohmann::json::parse(r.body)["diagnostics"];
  EXPECT_EQ(got, nlohmann::json::parse(R"J([
    {"pointer": "/conditions/3", "code": "unused-condition",
     "reason": "condition 'Unused' is mentioned by no node, no action a node uses, the goal nor the assumption"},
    {"pointer": "/tree/children/2", "name": "kick it", "code": "dead-node",
     "reason": "no run that succeeds ticks it (nor anything below it)"}])J"))
      << got.dump(2);
  std::string plans = kDoor;  // a plan may kick an open door: not dead among the plans
  plans = plans.substr(0, plans.size() - 1) + R"(, "options": {"diagnose": true}})";
  const server::Reply p = server::handle_requirements(plans, {});
  ASSERT_EQ(p.status, 200) << p.body;
  EXPECT_EQ(nlohmann::json::parse(p.body)["diagnostics"], nlohmann::json::parse(R"J([
    {"pointer": "/conditions/3", "code": "unused-condition",
     "reason": "condition 'Unused' is mentioned by no node, no action a node uses, the goal nor the assumption"}])J"));
  std::string compared = kDoor;
  compared = compared.substr(0, compared.size() - 1) + R"(, "options": {"semantics": "compare", "diagnose": true}})";
  EXPECT_EQ(server::handle_requirements(compared, {}).status, 501);
  const api::Request with = test::parse_ok(doc), without = test::parse_ok(std::string(kDoor));
  EXPECT_NE(api::canonical_form(with), api::canonical_form(without));
}

TEST(Diagnose, LintAnswersUnderTheExecutionSemanticsWithoutR) {
  const server::Reply r = server::handle_lint(kDoor, {});  // the document says plans
  ASSERT_EQ(r.status, 200) << r.body;
  const nlohmann::json doc = nlohmann::json::parse(r.body);
  EXPECT_EQ(doc["diagnostics"].size(), 2u);
  EXPECT_EQ(r.findings, 2);
  EXPECT_EQ(doc["semantics"], "execution");
  EXPECT_FALSE(doc.contains("requirements"));
  api::Overrides plans;
  plans.set("semantics", "plans");
  const server::Reply p = server::handle_lint(kDoor, {}, plans);
  ASSERT_EQ(p.status, 200) << p.body;
  EXPECT_EQ(nlohmann::json::parse(p.body)["semantics"], "plans");
  EXPECT_EQ(p.findings, 1);
  std::string assumed = kDoor;
  assumed = assumed.substr(0, assumed.size() - 1) + R"(, "assume": [["Unused"], ["!Unused"]]})";
  EXPECT_EQ(server::handle_lint(assumed, {}).status, 422);
}

}  // namespace
}  // namespace cbt
