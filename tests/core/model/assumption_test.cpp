// Domain assumptions (core/model/assumption.hpp), held against brute force: on every state the
// assumption allows the answer is R, and it is prime and irredundant up to the states it rules
// out; the check of a state, its runs and the witnesses keep to allowed states; the request's
// "assume" is read, normalized and refused where it is wrong.
#include <gtest/gtest.h>

#include <random>

#include "api/request.hpp"
#include "bench/generators.hpp"
#include "core/explain/compare.hpp"
#include "core/model/assumption.hpp"
#include "server/handlers.hpp"
#include "tests/exactness.hpp"
#include "tests/support.hpp"

namespace cbt {
namespace {

using test::in;
using test::random_assumption;

bench::RandomParams small_trees(std::uint32_t i, bool execution) {
  bench::RandomParams p;
  p.conditions = 2 + i % 7;
  p.actions = 1 + i % 5;
  p.nodes = 1 + (7 * i) % 20;
  p.decorator_share = execution ? 0.25 : 0;
  return p;
}

// Every method on random trees with random assumptions: R on the allowed states, prime and
// irredundant up to the others; no allowed state is a 422 of its own.
void answers_agree_with_r_where_allowed(Semantics semantics) {
  const bool execution = semantics == Semantics::execution;
  std::mt19937 rng(execution ? 5 : 3);
  std::size_t shorter = 0, unsatisfiable = 0;
  for (std::uint32_t i = 0; i < 250; ++i) {
    Model m = bench::random_tree(20261215 + i, small_trees(i, execution));
    const std::vector<bool> truth = execution ? test::simulate_ticks(m) : test::simulate(m);
    Options o;
    o.semantics = semantics;
    o.timeout_ms = test::kTestBudget.count();
    const Result free = solve(m, o);
    m.assume = random_assumption(m, rng);
    const std::vector<bool> allowed = test::allowed_states(m);
    const bool any = std::find(allowed.begin(), allowed.end(), true) != allowed.end();
    for (const test::Method& method : test::every_method(o)) {
      if (method.name == "elimination" && i % 5 != 0) continue;  // the slowest: every fifth tree
      const Result res = solve(m, method.options);
      const std::string what = "tree " + std::to_string(i) + " " + method.name;
      if (!any) {
        EXPECT_EQ(res.status, Status::unsatisfiable_assumption) << what;
        ++unsatisfiable;
        continue;
      }
      test::expect_exact(m, res, truth, what, &allowed);
      if (::testing::Test::HasFatalFailure()) return;
      std::size_t literals = 0, free_literals = 0;
      for (const Cube& c : res.requirements.dnf) literals += c.size();
      for (const Cube& c : free.requirements.dnf) free_literals += c.size();
      if (literals < free_literals) ++shorter;
    }
  }
  EXPECT_GT(shorter, 50u);  // the don't-cares do shorten answers
  EXPECT_GT(unsatisfiable, 0u);
}

TEST(Assumption, PlansAnswersAreRWhereAllowedPrimeAndIrredundantUpToTheRest) {
  answers_agree_with_r_where_allowed(Semantics::plans);
}

TEST(Assumption, ExecutionAnswersAreRWhereAllowedPrimeAndIrredundantUpToTheRest) {
  answers_agree_with_r_where_allowed(Semantics::execution);
}

TEST(Assumption, RuledOutAndAllowedWithin) {
  Model m;
  m.conditions = {"a", "b", "c"};
  m.assume = {{{0, false}, {1, false}}, {{2, true}}};  // (!a | !b) & c
  const std::vector<Cube> ruled = ruled_out(m);
  EXPECT_EQ(ruled, (std::vector<Cube>{{{0, true}, {1, true}}, {{2, false}}}));
  const Deadline deadline{test::kTestBudget};
  EXPECT_TRUE(allowed_within(ruled, {}, deadline));
  EXPECT_FALSE(allowed_within(ruled, {{0, true}, {1, true}}, deadline));
  EXPECT_FALSE(allowed_within(ruled, {{2, false}}, deadline));
  EXPECT_TRUE(allowed_within(ruled, {{0, true}}, deadline));
  const std::optional<std::vector<bool>> s = uncovered_state(3, ruled, {}, {{0, true}}, deadline);
  ASSERT_TRUE(s);
  EXPECT_EQ(*s, (std::vector<bool>{true, false, true}));
  m.assume.push_back({{2, false}});
  EXPECT_FALSE(allowed_within(ruled_out(m), {}, deadline));
}

// The check of a random partial state under a random assumption, against brute force: holds
// iff every allowed completion is in R; the runs replay, succeed and cover exactly the allowed
// states of the given one; a counterexample is allowed; a state with no allowed completion is
// ruled out.
TEST(Assumption, TheCheckOfAStateKeepsToAllowedStates) {
  std::mt19937 rng(17);
  const Deadline deadline{test::kTestBudget};
  Options o;
  o.semantics = Semantics::execution;
  std::size_t held = 0, failed = 0, ruled = 0;
  for (std::uint32_t i = 0; i < 300; ++i) {
    Model m = bench::random_tree(7000 + i, small_trees(i, true));
    m.assume = random_assumption(m, rng);
    const std::vector<bool> allowed = test::allowed_states(m);
    if (std::find(allowed.begin(), allowed.end(), true) == allowed.end()) continue;
    const std::vector<bool> r = test::simulate_ticks(m);
    const Result res = solve(m, o);
    ASSERT_EQ(res.status, Status::solved);
    Cube state;
    for (CondId c = 0; c < m.conditions.size(); ++c)
      if (rng() % 3 == 0) state.push_back({c, rng() % 2 == 0});
    const std::string what = "tree " + std::to_string(i);
    const StateCheck check = check_state(m, state, res.requirements.dnf, 100'000, deadline);
    bool some = false, all = true;
    for (std::uint64_t s = 0; s < r.size(); ++s)
      if (in(state, s) && allowed[s]) {
        some = true;
        all = all && r[s];
      }
    ASSERT_EQ(check.ruled_out, !some) << what;
    if (!some) {
      ++ruled;
      continue;
    }
    ASSERT_EQ(check.holds, all) << what;
    if (check.holds) {
      ++held;
      for (std::uint64_t s = 0; s < r.size(); ++s) {
        std::size_t holders = 0;
        for (const TracedRun& run : check.runs)
          if (in(run.states, s)) {
            ++holders;
            EXPECT_TRUE(run.success) << what;
            test::expect_replays(m, run, s, what + " state " + std::to_string(s));
          }
        if (in(state, s) && allowed[s]) {
          EXPECT_EQ(holders, 1u) << what << " state " << s;
        }
        if (!in(state, s)) {
          EXPECT_EQ(holders, 0u) << what << " state " << s;
        }
      }
      for (const TracedRun& run : check.runs) EXPECT_TRUE(allowed_within(ruled_out(m), run.states, deadline)) << what;
      continue;
    }
    ++failed;
    std::uint64_t ce = 0;
    for (CondId c = 0; c < m.conditions.size(); ++c) ce |= std::uint64_t(check.counterexample[c]) << c;
    EXPECT_TRUE(in(state, ce)) << what;
    EXPECT_TRUE(allowed[ce]) << what;
    EXPECT_FALSE(r[ce]) << what;
    ASSERT_TRUE(check.failing_run) << what;
    test::expect_replays(m, *check.failing_run, ce, what);
  }
  EXPECT_GT(held, 20u);  // every verdict is exercised
  EXPECT_GT(failed, 20u);
  EXPECT_GT(ruled, 5u);
}

// Each cube's runs replay, succeed and cover the cube's allowed states exactly.
TEST(Assumption, WitnessesCoverTheAllowedStatesOfEachCube) {
  std::mt19937 rng(23);
  const Deadline deadline{test::kTestBudget};
  Options o;
  o.semantics = Semantics::execution;
  for (std::uint32_t i = 0; i < 300; ++i) {
    Model m = bench::random_tree(9000 + i, small_trees(i, true));
    m.assume = random_assumption(m, rng);
    const std::vector<bool> allowed = test::allowed_states(m);
    const Result res = solve(m, o);
    if (res.status == Status::unsatisfiable_assumption) continue;
    ASSERT_EQ(res.status, Status::solved);
    const std::vector<Cube>& dnf = res.requirements.dnf;
    const Witnesses w = witnesses(m, dnf, 100'000, deadline);
    ASSERT_EQ(w.runs.size(), dnf.size());
    for (std::size_t k = 0; k < dnf.size(); ++k)
      for (std::uint64_t s = 0; s < allowed.size(); ++s) {
        std::size_t holders = 0;
        for (const TracedRun& run : w.runs[k])
          if (in(run.states, s)) {
            ++holders;
            EXPECT_TRUE(run.success);
            test::expect_replays(m, run, s, "tree " + std::to_string(i));
          }
        if (in(dnf[k], s) && allowed[s]) {
          EXPECT_EQ(holders, 1u) << "tree " << i << " cube " << k << " state " << s;
        }
      }
  }
}

// The differences of a comparison are exact on allowed states, and their examples allowed.
TEST(Assumption, ComparisonsDifferOnlyWhereAllowed) {
  std::mt19937 rng(29);
  Options o;
  o.semantics = Semantics::compare;
  std::size_t examples = 0;
  for (std::uint32_t i = 0; i < 200; ++i) {
    bench::RandomParams p = small_trees(i, false);
    Model m = bench::random_tree(11000 + i, p);
    m.assume = random_assumption(m, rng);
    const std::vector<bool> allowed = test::allowed_states(m);
    Workspace workspace;
    const Comparison c = compare(m, o, workspace);
    if (c.status == Status::unsatisfiable_assumption) continue;
    ASSERT_EQ(c.status, Status::solved);
    const std::vector<bool> plans = test::simulate(m), exec = test::simulate_ticks(m);
    for (std::uint64_t s = 0; s < allowed.size(); ++s) {
      if (!allowed[s]) continue;
      const std::vector<bool> st = test::state_of(s, m.conditions.size());
      EXPECT_EQ(evaluate(c.only_plans.dnf, st), plans[s] && !exec[s]) << "tree " << i;
      EXPECT_EQ(evaluate(c.only_execution.dnf, st), exec[s] && !plans[s]) << "tree " << i;
    }
    for (const Difference* d : {&c.only_plans, &c.only_execution}) {
      ASSERT_EQ(d->example.has_value(), !d->dnf.empty());
      if (!d->example) continue;
      ++examples;
      std::uint64_t s = 0;
      for (CondId v = 0; v < m.conditions.size(); ++v) s |= std::uint64_t((*d->example)[v]) << v;
      EXPECT_TRUE(allowed[s]) << "tree " << i;
      EXPECT_TRUE(evaluate(d->dnf, *d->example)) << "tree " << i;
    }
  }
  EXPECT_GT(examples, 5u);
}

const char* kDoor = R"({"conditions": ["Open", "Locked", "Key"],
  "actions": {"Unlock": {"pre": ["Locked", "Key"], "post": ["!Locked"]},
              "OpenIt": {"pre": ["!Open", "!Locked"], "post": ["Open"]}},
  "tree": {"type": "fallback", "children": [
    {"type": "condition", "condition": "Open"},
    {"type": "sequence", "children": [
      {"type": "fallback", "children": [{"type": "condition", "condition": "!Locked"}, {"type": "action", "action": "Unlock"}]},
      {"type": "action", "action": "OpenIt"}]}]}})";

std::string door_with(const std::string& rest) {
  std::string doc = kDoor;
  return doc.substr(0, doc.size() - 1) + ", " + rest + "}";
}

TEST(Assumption, IsReadAsSortedClausesWithoutRepeats) {
  // A literal twice, a clause true everywhere, a clause twice, literals out of order.
  const api::Request req = test::parse_ok(
      door_with(R"("assume": [["!Locked", "!Open", "!Open"], ["Key", "!Key"], ["!Open", "!Locked"], ["Key"]])"));
  const Model& m = req.model;
  EXPECT_EQ(m.assume, (std::vector<Clause>{{test::lit_named(m, "Open", false), test::lit_named(m, "Locked", false)},
                                           {test::lit_named(m, "Key")}}));
  const api::Request plain = test::parse_ok(kDoor);
  EXPECT_NE(api::canonical_form(req), api::canonical_form(plain));
  EXPECT_EQ(api::canonical_form(req),
            api::canonical_form(test::parse_ok(door_with(R"("assume": [["Key"], ["!Open", "!Locked"]])"))));
}

TEST(Assumption, BadClausesAreErrorsAtTheirPointers) {
  api::Problem p = test::parse_fail(door_with(R"("assume": {"Key": true})"));
  EXPECT_EQ(p.status, 400);
  EXPECT_EQ(p.errors.at(0).pointer, "/assume");
  p = test::parse_fail(door_with(R"("assume": [["Key"], "Open", [3, "Nowhere", "!Open", "9x"]])"));
  EXPECT_EQ(p.status, 400);
  std::vector<std::string> pointers;
  for (const api::ProblemError& e : p.errors) pointers.push_back(e.pointer);
  EXPECT_EQ(pointers, (std::vector<std::string>{"/assume/1", "/assume/2/0", "/assume/2/3", "/assume/2/1"}));
  EXPECT_NE(p.errors.at(3).detail.find("unknown condition 'Nowhere'"), std::string::npos) << p.errors.at(3).detail;
  p = test::parse_fail(door_with(R"("assume": [["Key"], []])"));
  EXPECT_EQ(p.status, 422);
  EXPECT_EQ(p.errors.at(0).pointer, "/assume/1");
}

TEST(Assumption, AnUnsatisfiableOneAndAStateItRulesOutAre422) {
  server::Reply r =
      server::handle_requirements(door_with(R"("assume": [["Key"], ["!Key", "Open"], ["!Open"]])"), {}, {}, nullptr);
  EXPECT_EQ(r.status, 422);
  EXPECT_NE(r.body.find("unsatisfiable-assumption"), std::string::npos) << r.body;
  EXPECT_NE(r.body.find("\"pointer\": \"/assume\""), std::string::npos) << r.body;
  r = server::handle_requirements(
      door_with(R"("assume": [["!Open", "!Locked"]], "initial_state": {"Open": true, "Locked": true},
                   "options": {"semantics": "execution"})"),
      {}, {}, nullptr);
  EXPECT_EQ(r.status, 422);
  EXPECT_NE(r.body.find("\"pointer\": \"/initial_state\""), std::string::npos) << r.body;
}

TEST(Assumption, TheAnswerNamesItAndIsShorter) {
  // The door opens unless it is locked without a key: R = Open | !Locked | Key. Assuming a
  // key, every state works.
  server::Reply free = server::handle_requirements(kDoor, {}, {}, nullptr);
  EXPECT_NE(free.body.find("\"formula\": \"Open | !Locked | Key\""), std::string::npos) << free.body;
  EXPECT_EQ(free.body.find("\"assume\""), std::string::npos);
  server::Reply r = server::handle_requirements(door_with(R"("assume": [["Key"]])"), {}, {}, nullptr);
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_NE(r.body.find("\"formula\": \"true\""), std::string::npos) << r.body;
  EXPECT_NE(r.body.find("\"valid\": true"), std::string::npos) << r.body;
  EXPECT_NE(r.body.find("\"assume\": [\n    [\n      \"Key\"\n    ]\n  ]"), std::string::npos) << r.body;
}

}  // namespace
}  // namespace cbt
