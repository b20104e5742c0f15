// The plans that explain each cube of R under the plans semantics (core/explain/plan_witness.hpp),
// held against the tests' own reading of the paper: every plan is a plan of the tree (one child
// at each fallback it reaches, every child of a sequence or parallel, each leaf at its step),
// runs from every state of its `states` to the goal, and the plans of a cube cover its allowed
// states.
#include <gtest/gtest.h>

#include <random>

#include "bench/generators.hpp"
#include "core/explain/plan_witness.hpp"
#include "server/handlers.hpp"
#include "tests/support.hpp"

namespace cbt {
namespace {

using test::allowed;
using test::in;

// Whether the leaves `chosen` are one plan of the subtree at `id`.
bool is_plan(const Model& m, NodeId id, const std::vector<bool>& chosen) {
  const Node& n = m.nodes[id];
  if (n.type == NodeType::action || n.type == NodeType::condition) return chosen[id];
  if (n.type != NodeType::fallback)
    return std::all_of(n.children.begin(), n.children.end(), [&](NodeId c) { return is_plan(m, c, chosen); });
  std::vector<bool> any(m.nodes.size(), false);  // some chosen leaf below
  for (NodeId i = static_cast<NodeId>(m.nodes.size()); i-- > id;) {
    any[i] = chosen[i];
    for (NodeId c : m.nodes[i].children) any[i] = any[i] || any[c];
  }
  std::size_t runs = 0;
  for (NodeId c : n.children) {
    if (!any[c]) continue;
    ++runs;
    if (!is_plan(m, c, chosen)) return false;
  }
  return runs == 1;
}

// Runs the plan's steps from state s: every leaf's precondition (a condition's literal) holds at
// its step before any effect of that step, and the goal at the end.
bool runs_from(const Model& m, const PlanWitness& w, std::uint64_t s) {
  auto holds = [&](Lit l) { return bool((s >> l.cond) & 1) == l.positive; };
  for (const std::vector<NodeId>& step : w.steps) {
    for (NodeId leaf : step) {
      const Node& n = m.nodes[leaf];
      if (n.type == NodeType::condition && !holds(n.lit)) return false;
      if (n.type == NodeType::action &&
          !std::all_of(m.actions[n.action].pre.begin(), m.actions[n.action].pre.end(), holds))
        return false;
    }
    for (NodeId leaf : step)
      if (m.nodes[leaf].type == NodeType::action)
        for (Lit l : m.actions[m.nodes[leaf].action].post)
          s = l.positive ? (s | (1ull << l.cond)) : (s & ~(1ull << l.cond));
  }
  return std::all_of(m.goal.begin(), m.goal.end(), holds);
}

TEST(PlanWitnesses, EveryPlanIsOneOfTheTreeAndRunsAndTheyCoverEachCube) {
  std::mt19937 rng(43);
  const Deadline deadline{test::kTestBudget};
  Options o;
  o.timeout_ms = test::kTestBudget.count();
  Workspace workspace;
  std::size_t plans_seen = 0, several = 0;
  for (std::uint32_t i = 0; i < 500; ++i) {
    Model m = test::small_random_tree(40000, i, 20);
    if (i % 3 == 0)
      for (std::size_t k = rng() % 3; k > 0; --k)
        m.assume.push_back({{static_cast<CondId>(rng() % m.conditions.size()), rng() % 2 == 0}});
    std::sort(m.assume.begin(), m.assume.end());
    m.assume.erase(std::unique(m.assume.begin(), m.assume.end()), m.assume.end());
    const Result res = solve(m, o, workspace);
    if (res.status == Status::unsatisfiable_assumption) continue;
    ASSERT_EQ(res.status, Status::solved);
    const std::vector<Cube>& dnf = res.requirements.dnf;
    const PlanWitnesses w = plan_witnesses(m, dnf, 100'000, deadline, workspace);
    ASSERT_EQ(w.plans.size(), dnf.size());
    const Schedule sched = schedule(m);
    const std::string what = "tree " + std::to_string(i);
    for (std::size_t k = 0; k < dnf.size(); ++k) {
      several += w.plans[k].size() > 1;
      for (const PlanWitness& plan : w.plans[k]) {
        ++plans_seen;
        ASSERT_EQ(plan.steps.size(), sched.horizon) << what;
        std::vector<bool> chosen(m.nodes.size(), false);
        for (std::uint32_t t = 0; t < plan.steps.size(); ++t)
          for (NodeId leaf : plan.steps[t]) {
            chosen[leaf] = true;
            EXPECT_EQ(sched.start[leaf], t) << what;
          }
        EXPECT_TRUE(is_plan(m, 0, chosen)) << what;
        EXPECT_TRUE(std::includes(plan.states.begin(), plan.states.end(), dnf[k].begin(), dnf[k].end())) << what;
      }
      for (std::uint64_t s = 0; s < (std::uint64_t(1) << m.conditions.size()); ++s) {
        std::size_t holders = 0;
        for (const PlanWitness& plan : w.plans[k])
          if (in(plan.states, s)) {
            ++holders;
            EXPECT_TRUE(runs_from(m, plan, s)) << what << " state " << s;
          }
        if (in(dnf[k], s) && allowed(m, s)) {
          EXPECT_GE(holders, 1u) << what << " cube " << k << " state " << s;
        }
      }
    }
  }
  EXPECT_GT(plans_seen, 400u);
  EXPECT_GT(several, 10u);  // cubes that need more than one plan are exercised
}

// A sequence of 10 fallbacks (SetA_i | SetB_i) with the goal a_0 & ... & a_9: from any state
// the plans end in 2^10 states, past what the search keeps, so the solver finds the one plan
// that reaches the goal (every SetA_i).
TEST(PlanWitnesses, TheSolverFindsThePlanWhereTheSearchGivesUp) {
  std::string actions, children, goal;
  for (int i = 0; i < 10; ++i) {
    const std::string n = std::to_string(i);
    actions += std::string(i ? ", " : "") + R"("SetA)" + n + R"(": {"post": ["a)" + n + R"("]}, "SetB)" + n +
               R"(": {"post": ["b)" + n + R"("]})";
    children += std::string(i ? ", " : "") + R"({"type": "fallback", "children": [{"type": "action", "action": "SetB)" +
                n + R"("}, {"type": "action", "action": "SetA)" + n + R"("}]})";
    goal += std::string(i ? ", " : "") + R"("a)" + n + R"(")";
  }
  const Model m = test::model_of(R"({"actions": {)" + actions + R"(}, "tree": {"type": "sequence", "children": [)" +
                                 children + R"(]}, "goal": [)" + goal + "]}");
  Workspace workspace;
  const std::vector<Cube> dnf = solve(m, Options{}, workspace).requirements.dnf;
  ASSERT_EQ(dnf, std::vector<Cube>{Cube{}});
  const Deadline deadline{test::kTestBudget};
  const PlanWitnesses w = plan_witnesses(m, dnf, 10, deadline, workspace);
  ASSERT_EQ(w.plans.size(), 1u);
  ASSERT_EQ(w.plans[0].size(), 1u);
  for (const std::vector<NodeId>& step : w.plans[0][0].steps) {
    ASSERT_EQ(step.size(), 1u);
    EXPECT_EQ(m.actions[m.nodes[step[0]].action].name[3], 'A');
  }
  EXPECT_TRUE(runs_from(m, w.plans[0][0], 0));
}

TEST(PlanWitnesses, CubesPastTheLimitAreLeftOutWhole) {
  const Model m = test::model_of(test::fallback_chain_document(3));  // 8 cubes, one plan each
  Workspace workspace;
  const std::vector<Cube> dnf = solve(m, Options{}, workspace).requirements.dnf;
  const Deadline deadline{test::kTestBudget};
  const PlanWitnesses w = plan_witnesses(m, dnf, 3, deadline, workspace);
  EXPECT_EQ(w.plans.size(), 3u);
  EXPECT_EQ(w.cubes_left_out, 5u);
}

TEST(PlanWitnesses, TheAnswerShowsStepsNodesAndNoOps) {
  // Fallback(a?, Sequence(b?, c?)): the plan of a is padded with a NoOp in front.
  const server::Reply r = server::handle_requirements(R"({"tree": {"type": "fallback", "children": [
      {"type": "condition", "condition": "a", "name": "a?"},
      {"type": "sequence", "children": [{"type": "condition", "condition": "b"}, {"type": "condition", "condition": "c"}]}]},
    "options": {"explain": true}})",
                                                      {});
  ASSERT_EQ(r.status, 200) << r.body;
  const nlohmann::json w = nlohmann::json::parse(r.body)["witnesses"];
  EXPECT_EQ(w, nlohmann::json::parse(R"([
    [{"states": ["a"], "plan": [{"noop": true},
      {"nodes": [{"pointer": "/tree/children/0", "name": "a?", "type": "condition", "condition": "a"}]}]}],
    [{"states": ["b", "c"], "plan": [
      {"nodes": [{"pointer": "/tree/children/1/children/0", "type": "condition", "condition": "b"}]},
      {"nodes": [{"pointer": "/tree/children/1/children/1", "type": "condition", "condition": "c"}]}]}]])"))
      << w.dump(2);
}

// Whether `id` lies in the subtree at `top` (children have larger ids than their parents).
bool below(const Model& m, NodeId top, NodeId id) {
  std::vector<bool> in_subtree(m.nodes.size(), false);
  in_subtree[top] = true;
  for (NodeId i = top; i < m.nodes.size(); ++i)
    if (in_subtree[i])
      for (NodeId c : m.nodes[i].children) in_subtree[c] = true;
  return in_subtree[id];
}

// The check of a partial state under the plans semantics against brute force: holds iff every
// allowed completion is in R; its plans run and cover them; a counterexample is allowed and
// outside R, and each alternative's failure names a leaf of it and one of its preconditions, or
// a goal literal.
TEST(PlanCheck, HoldsExactlyWhenEveryAllowedCompletionIsInR) {
  std::mt19937 rng(47);
  const Deadline deadline{test::kTestBudget};
  Workspace workspace;
  std::size_t held = 0, failed = 0, failures_named = 0;
  for (std::uint32_t i = 0; i < 500; ++i) {
    Model m = test::small_random_tree(50000, i, 20);
    if (i % 3 == 0) m.assume.push_back({{static_cast<CondId>(rng() % m.conditions.size()), rng() % 2 == 0}});
    const std::vector<bool> r = test::simulate(m);
    const Result res = solve(m, Options{}, workspace);
    ASSERT_EQ(res.status, Status::solved);
    Cube state;
    for (CondId c = 0; c < m.conditions.size(); ++c)
      if (rng() % 3 == 0) state.push_back({c, rng() % 2 == 0});
    const PlanCheck check = check_state_plans(m, state, res.requirements.dnf, 100'000, deadline, workspace);
    const std::string what = "tree " + std::to_string(i);
    bool some = false, all = true;
    for (std::uint64_t s = 0; s < r.size(); ++s)
      if (in(state, s) && allowed(m, s)) {
        some = true;
        all = all && r[s];
      }
    ASSERT_EQ(check.ruled_out, !some) << what;
    if (!some) continue;
    ASSERT_EQ(check.holds, all) << what;
    if (check.holds) {
      ++held;
      EXPECT_FALSE(check.more_plans);
      for (std::uint64_t s = 0; s < r.size(); ++s) {
        if (!in(state, s) || !allowed(m, s)) continue;
        EXPECT_TRUE(std::any_of(check.plans.begin(), check.plans.end(),
                                [&](const PlanWitness& p) { return in(p.states, s) && runs_from(m, p, s); }))
            << what << " state " << s;
      }
      continue;
    }
    ++failed;
    std::uint64_t ce = 0;
    for (CondId c = 0; c < m.conditions.size(); ++c) ce |= std::uint64_t(check.counterexample[c]) << c;
    EXPECT_TRUE(in(state, ce) && allowed(m, ce) && !r[ce]) << what;
    const std::size_t alternatives = m.nodes[0].type == NodeType::fallback ? m.nodes[0].children.size() : 1;
    ASSERT_EQ(check.alternatives.size(), alternatives) << what;
    for (const PlanFailure& f : check.alternatives) {
      ASSERT_TRUE(f.explained) << what;
      if (f.false_goal) {
        EXPECT_NE(std::find(m.goal.begin(), m.goal.end(), *f.false_goal), m.goal.end()) << what;
        continue;
      }
      ASSERT_TRUE(f.leaf && f.false_literal) << what;
      ++failures_named;
      EXPECT_TRUE(below(m, f.alternative, *f.leaf)) << what;
      const Node& leaf = m.nodes[*f.leaf];
      const std::vector<Lit> pre =
          leaf.type == NodeType::condition ? std::vector<Lit>{leaf.lit} : m.actions[leaf.action].pre;
      EXPECT_NE(std::find(pre.begin(), pre.end(), *f.false_literal), pre.end()) << what;
      EXPECT_EQ(schedule(m).start[*f.leaf], f.step) << what;
    }
  }
  EXPECT_GT(held, 20u);
  EXPECT_GT(failed, 20u);
  EXPECT_GT(failures_named, 20u);
}

TEST(PlanCheck, TheAnswerSaysWhereEachAlternativeFails) {
  // The paper's tree from a state where the object does not work: both plans (the condition,
  // or PassObject) reach UseObject at step 1, whose precondition ObjectFunctioning is false.
  const server::Reply r = server::handle_requirements(R"({"actions": {
      "PassObject": {"pre": ["!ObjectNear"], "post": ["ObjectNear"]},
      "UseObject": {"pre": ["ObjectNear", "ObjectFunctioning"]}},
    "tree": {"type": "sequence", "children": [
      {"type": "fallback", "children": [{"type": "condition", "condition": "ObjectNear"}, {"type": "action", "action": "PassObject"}]},
      {"type": "action", "action": "UseObject", "name": "use it"}]},
    "initial_state": {"ObjectFunctioning": false}})",
                                                      {});
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(nlohmann::json::parse(r.body)["check"], nlohmann::json::parse(R"({
    "state": {"ObjectFunctioning": false}, "holds": false,
    "counterexample": {"ObjectNear": false, "ObjectFunctioning": false},
    "alternatives": [{"pointer": "/tree", "fails_at": {"pointer": "/tree/children/1", "name": "use it",
      "type": "action", "action": "UseObject", "step": 1, "false_literal": "ObjectFunctioning"}}],
    "nearest_fixes": [{"changes": ["ObjectFunctioning"], "state": {"ObjectFunctioning": true},
      "plan": {"states": ["!ObjectNear", "ObjectFunctioning"], "plan": [
        {"nodes": [{"pointer": "/tree/children/0/children/1", "type": "action", "action": "PassObject"}]},
        {"nodes": [{"pointer": "/tree/children/1", "name": "use it", "type": "action", "action": "UseObject"}]}]}}],
    "why": [{"depth": 0, "pointer": "/tree",
      "text": "sequence: action UseObject \"use it\" at plan step 2: needs ObjectFunctioning"}],
    "more_fixes": false})"))
      << r.body;
}

}  // namespace
}  // namespace cbt
