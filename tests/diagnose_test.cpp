// Tree diagnostics (core/diagnose.hpp) against the tests' own tick simulator: on random trees
// with decorators and random assumptions, the findings are exactly those brute force over
// every allowed initial state gives; and as documents, the linter and the option show them.
#include <gtest/gtest.h>

#include <random>

#include "bench/generators.hpp"
#include "core/diagnose.hpp"
#include "server/handlers.hpp"
#include "tests/support.hpp"

namespace cbt {
namespace {

// What brute force says of each node over the allowed initial states: ticked at all, ticked by
// a run that succeeds (and reaches the goal), and the results it returned when ticked.
struct Seen {
  std::vector<bool> ticked, in_success, won, lost;
  bool any_success = false;
};

Seen simulate_all(const Model& m) {
  const std::size_t n = m.nodes.size();
  Seen out{std::vector<bool>(n), std::vector<bool>(n), std::vector<bool>(n), std::vector<bool>(n)};
  for (std::uint64_t s0 = 0; s0 < (std::uint64_t(1) << m.conditions.size()); ++s0) {
    auto holds = [&](Lit l) { return bool((s0 >> l.cond) & 1) == l.positive; };
    if (!std::all_of(m.assume.begin(), m.assume.end(),
                     [&](const Clause& c) { return std::any_of(c.begin(), c.end(), holds); }))
      continue;
    std::vector<test::BruteStep> trace;
    std::uint64_t s = s0;
    bool ok = test::tick_brute(m, 0, s, &trace);
    for (Lit l : m.goal) ok = ok && bool((s >> l.cond) & 1) == l.positive;
    out.any_success = out.any_success || ok;
    for (const test::BruteStep& step : trace) {
      out.ticked[step.node] = true;
      out.in_success[step.node] = out.in_success[step.node] || ok;
      (step.success ? out.won : out.lost)[step.node] = true;
    }
  }
  return out;
}

// The findings the documentation promises, from brute force: codes and nodes in order.
std::vector<std::pair<Finding::Code, NodeId>> expected_node_findings(const Model& m) {
  const Seen seen = simulate_all(m);
  std::vector<std::pair<Finding::Code, NodeId>> out;
  std::vector<bool> flagged(m.nodes.size(), false);
  std::vector<NodeId> parent(m.nodes.size(), 0);
  for (NodeId id = 0; id < m.nodes.size(); ++id)
    for (NodeId c : m.nodes[id].children) parent[c] = id;
  for (NodeId id = 1; id < m.nodes.size(); ++id) {
    if (flagged[parent[id]]) {
      flagged[id] = true;
      continue;
    }
    if (!seen.ticked[id]) {
      flagged[id] = true;
      out.push_back({Finding::Code::unreachable_child, id});
      continue;
    }
    if (!seen.in_success[id]) {
      flagged[id] = true;
      out.push_back({Finding::Code::dead_node, id});
      continue;
    }
    const Node& n = m.nodes[id];
    const bool condition = n.type == NodeType::condition;
    const bool action_with_pre = n.type == NodeType::action && !m.actions[n.action].pre.empty();
    if (condition && !seen.lost[id])
      out.push_back({Finding::Code::always_succeeds, id});
    else if ((condition || action_with_pre) && !seen.won[id])
      out.push_back({Finding::Code::always_fails, id});
  }
  if (!seen.any_success) out.push_back({Finding::Code::goal_unreachable, 0});
  return out;
}

std::vector<Clause> random_assumption(const Model& m, std::mt19937& rng) {
  std::vector<Clause> out;
  for (std::size_t i = rng() % 3; i > 0; --i) {
    Clause c;
    for (std::size_t k = 1 + rng() % 2; k > 0; --k) {
      const Lit l{static_cast<CondId>(rng() % m.conditions.size()), rng() % 2 == 0};
      if (std::none_of(c.begin(), c.end(), [&](Lit o) { return o.cond == l.cond; })) c.push_back(l);
    }
    std::sort(c.begin(), c.end());
    out.push_back(std::move(c));
  }
  return out;
}

TEST(Diagnose, FindingsAreThoseOfBruteForceOnRandomTrees) {
  std::mt19937 rng(41);
  Options o;
  o.semantics = Semantics::execution;
  o.timeout_ms = 60'000;
  Workspace workspace;
  std::map<Finding::Code, int> seen_codes;
  for (std::uint32_t i = 0; i < 400; ++i) {
    bench::RandomParams p;
    p.conditions = 2 + i % 6;
    p.actions = 1 + i % 5;
    p.nodes = 3 + (7 * i) % 25;
    p.decorator_share = 0.25;
    Model m = bench::random_tree(30000 + i, p);
    if (i % 2) m.assume = random_assumption(m, rng);
    const Diagnosis d = diagnose(m, o, workspace);
    const std::string what = "tree " + std::to_string(i);
    if (d.status == Status::unsatisfiable_assumption) continue;
    ASSERT_EQ(d.status, Status::solved) << what << ": " << d.message;
    std::vector<std::pair<Finding::Code, NodeId>> got;
    for (const Finding& f : d.findings) {
      ++seen_codes[f.code];
      EXPECT_FALSE(f.reason.empty());
      if (f.code == Finding::Code::unused_action || f.code == Finding::Code::unused_condition) continue;
      got.push_back({f.code, f.node.value_or(0)});
    }
    EXPECT_EQ(got, expected_node_findings(m)) << what;
  }
  for (Finding::Code c : {Finding::Code::unused_action, Finding::Code::unused_condition,
                          Finding::Code::unreachable_child, Finding::Code::dead_node, Finding::Code::always_fails,
                          Finding::Code::always_succeeds, Finding::Code::goal_unreachable})
    EXPECT_GT(seen_codes[c], 3) << to_string(c);  // every code is exercised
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
  std::string plans = kDoor;
  plans = plans.substr(0, plans.size() - 1) + R"(, "options": {"diagnose": true}})";
  EXPECT_EQ(server::handle_requirements(plans, {}).status, 501);
  const api::Request with = test::parse_ok(doc), without = test::parse_ok(std::string(kDoor));
  EXPECT_NE(api::canonical_form(with), api::canonical_form(without));
}

TEST(Diagnose, LintAnswersUnderTheExecutionSemanticsWithoutR) {
  const server::Reply r = server::handle_lint(kDoor, {});  // the document says plans
  ASSERT_EQ(r.status, 200) << r.body;
  const nlohmann::json doc = nlohmann::json::parse(r.body);
  EXPECT_EQ(doc["diagnostics"].size(), 2u);
  EXPECT_EQ(r.cubes, 2);
  EXPECT_EQ(doc["semantics"], "execution");
  EXPECT_FALSE(doc.contains("requirements"));
  std::string assumed = kDoor;
  assumed = assumed.substr(0, assumed.size() - 1) + R"(, "assume": [["Unused"], ["!Unused"]]})";
  EXPECT_EQ(server::handle_lint(assumed, {}).status, 422);
}

}  // namespace
}  // namespace cbt
