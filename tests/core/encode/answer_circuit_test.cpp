// R as a circuit (core/encode/answer_circuit.hpp): on random execution trees it is the tick's
// result on every state, simplified as it says; solve() answers with it past max_cubes, its
// satisfiable and valid right under assumptions; a state check on it gives the verdict and
// the nearest fixes the DNF gives; its SMT-LIB2 term is the same function to Z3.
#include <gtest/gtest.h>

#include <random>
#include <set>
#include <tuple>

#include "api/response.hpp"
#include "bench/generators.hpp"
#include "core/core.hpp"
#include "core/encode/answer_circuit.hpp"
#include "core/explain/compare.hpp"
#include "core/explain/failure_profile.hpp"
#include "core/encode/execution.hpp"
#include "core/model/assumption.hpp"
#include "tests/support.hpp"

namespace cbt {
namespace {

using test::circuit_form;
using test::larger_execution_tree;
using test::simulate_ticks;
using test::state_of;

Circuit circuit_of(const Model& m) {
  z3::context ctx;
  return answer_circuit(CircuitGates(encode_execution(ctx, circuit_form(m))));
}

// Arguments before their node, inner nodes of the arity their op needs, no constant but a
// constant root, no two equal nodes, no double negation.
void expect_simplified(const Circuit& c) {
  ASSERT_FALSE(c.nodes.empty());
  std::set<std::tuple<Circuit::Op, CondId, std::vector<std::uint32_t>>> seen;
  for (std::uint32_t i = 0; i < c.nodes.size(); ++i) {
    const Circuit::Node& n = c.nodes[i];
    for (std::uint32_t a : n.args) EXPECT_LT(a, i);
    const bool constant = n.op == Circuit::Op::constant_false || n.op == Circuit::Op::constant_true;
    if (constant) {
      EXPECT_EQ(c.nodes.size(), 1u);
    }
    if (n.op == Circuit::Op::negation) {
      ASSERT_EQ(n.args.size(), 1u);
      EXPECT_NE(c.nodes[n.args[0]].op, Circuit::Op::negation);
    }
    if (n.op == Circuit::Op::conjunction || n.op == Circuit::Op::disjunction) {
      EXPECT_GE(n.args.size(), 2u);
    }
    EXPECT_TRUE(seen.insert({n.op, n.var, n.args}).second) << "node " << i << " twice";
  }
}

TEST(AnswerCircuit, IsTheTicksResultOnEveryStateAndSimplified) {
  int trees = 0, constant = 0;
  for (std::uint32_t i = 0; i < 300; ++i) {
    const Model m = larger_execution_tree(i);
    if (!validate(m, Semantics::execution).empty() || !one_tick_exact(m)) continue;
    if (has_one_tick_form(m) && !one_tick_form(m)) continue;
    const Circuit c = circuit_of(m);
    expect_simplified(c);
    const std::vector<bool> r = simulate_ticks(m);
    const CircuitGates gates = gates_of(c, m.conditions.size());
    CircuitValues values(gates);
    for (std::uint64_t s = 0; s < r.size(); ++s) {
      const std::vector<bool> state = state_of(s, m.conditions.size());
      ASSERT_EQ(evaluate(c, state), r[s]) << "tree " << i << " state " << s;
      std::vector<Lanes> lanes;
      for (bool v : state) lanes.push_back(v ? Lanes{1, 0} : Lanes{0, 1});
      ASSERT_EQ(values.target(lanes, {}).one & 1, r[s] ? 1u : 0u) << "tree " << i << " state " << s;
    }
    constant += c.nodes.size() == 1 && c.nodes[0].op != Circuit::Op::var;
    ++trees;
  }
  EXPECT_GE(trees, 120);
  EXPECT_GT(constant, 0);
  EXPECT_GE(trees - constant, 60);
}

// solve() with max_cubes 1: an R of two or more cubes is answered by its circuit, exact, with
// satisfiable and valid over the allowed states; the others by the DNF, as before.
TEST(AnswerCircuit, PastMaxCubesSolveAnswersWithIt) {
  std::mt19937 rng(37);
  int circuits = 0;
  for (std::uint32_t i = 0; i < 900; ++i) {
    Model m = larger_execution_tree(i);
    if (i % 2) m.assume = test::random_assumption(m, rng, 0, 2);
    if (!validate(m, Semantics::execution).empty() || !allowed_within(ruled_out(m), {}, Deadline(test::kTestBudget)))
      continue;
    Options o;
    o.semantics = Semantics::execution;
    o.timeout_ms = test::kTestBudget.count();
    const Result full = solve(m, o);
    ASSERT_EQ(full.status, Status::solved) << i;
    o.max_cubes = 1;
    const Result small = solve(m, o);
    if (!one_tick_exact(m)) {  // the runs path has no circuit: past max_cubes it stays too large
      EXPECT_FALSE(small.requirements.circuit);
      if (full.requirements.dnf.size() > 1) {
        EXPECT_EQ(small.status, Status::too_large) << i;
      }
      continue;
    }
    ASSERT_EQ(small.status, Status::solved) << i << small.message;
    if (!small.requirements.circuit) {  // the engine's cubes were few enough
      EXPECT_EQ(small.requirements.dnf, full.requirements.dnf) << i;
      continue;
    }
    EXPECT_TRUE(small.requirements.dnf.empty());
    const std::vector<bool> r = simulate_ticks(m), allowed = test::allowed_states(m);
    bool some = false, every = true;
    for (std::uint64_t s = 0; s < r.size(); ++s) {
      ASSERT_EQ(evaluate(*small.requirements.circuit, state_of(s, m.conditions.size())), r[s]) << i << " " << s;
      if (!allowed[s]) continue;
      some = some || r[s];
      every = every && r[s];
    }
    EXPECT_EQ(small.requirements.satisfiable, some) << i;
    EXPECT_EQ(small.requirements.valid, every) << i;
    EXPECT_EQ(full.requirements.satisfiable, some) << i;
    ++circuits;
  }
  EXPECT_GE(circuits, 50);
}

// A check against the circuit: the verdict, a counterexample that is allowed and outside R,
// and the same nearest fixes as against the DNF (both are exact).
TEST(AnswerCircuit, AStateCheckOnItIsTheDnfsCheck) {
  std::mt19937 rng(41);
  int checked = 0, failing = 0;
  for (std::uint32_t i = 0; i < 300; ++i) {
    Model m = larger_execution_tree(i);
    if (i % 2) m.assume = test::random_assumption(m, rng, 0, 2);
    if (!validate(m, Semantics::execution).empty() || !one_tick_exact(m)) continue;
    if (!allowed_within(ruled_out(m), {}, Deadline(test::kTestBudget))) continue;
    Options o;
    o.semantics = Semantics::execution;
    o.timeout_ms = test::kTestBudget.count();
    const Result full = solve(m, o);
    ASSERT_EQ(full.status, Status::solved);
    Requirements circuit;
    circuit.circuit = circuit_of(m);
    const std::vector<bool> r = simulate_ticks(m), allowed = test::allowed_states(m);
    for (int k = 0; k < 8; ++k) {
      Cube state;
      for (CondId c = 0; c < m.conditions.size(); ++c)
        if (rng() % 3) state.push_back({c, rng() % 2 == 0});
      const Deadline d(test::kTestBudget);
      const StateCheck a = check_state(m, state, full.requirements, 10, d), b = check_state(m, state, circuit, 10, d);
      ASSERT_EQ(a.ruled_out, b.ruled_out);
      ASSERT_EQ(a.holds, b.holds) << i;
      EXPECT_EQ(a.runs.size(), b.runs.size());
      if (a.holds || a.ruled_out) continue;
      std::uint64_t s = 0;
      for (CondId c = 0; c < m.conditions.size(); ++c) s |= std::uint64_t(b.counterexample[c]) << c;
      EXPECT_TRUE(allowed[s] && !r[s] && test::in(state, s)) << i;
      ASSERT_TRUE(b.failing_run);
      EXPECT_FALSE(b.failing_run->success);
      EXPECT_EQ(a.fixes.size, b.fixes.size) << i;
      EXPECT_EQ(a.fixes.more, b.fixes.more) << i;
      ASSERT_EQ(a.fixes.fixes.size(), b.fixes.fixes.size()) << i;
      std::set<Cube> by_dnf, by_circuit;  // the search's order depends on the cubes of F it met
      for (std::size_t f = 0; f < a.fixes.fixes.size(); ++f) {
        by_dnf.insert(a.fixes.fixes[f].changes);
        by_circuit.insert(b.fixes.fixes[f].changes);
        EXPECT_TRUE(b.fix_runs[f].success);
      }
      if (!a.fixes.more) {  // past max_fixes, which ones are listed depends on that order too
        EXPECT_EQ(by_dnf, by_circuit) << i;
      }
      ++failing;
    }
    ++checked;
  }
  EXPECT_GE(checked, 120);
  EXPECT_GE(failing, 200);
}

// On random 1000/64 trees (64 conditions: no truth table) the circuit solve() answers with
// past max_cubes is the brute-force tick on random states.
TEST(AnswerCircuit, OnLargeTreesItIsTheTickOnRandomStates) {
  std::mt19937_64 rng(43);
  int circuits = 0;
  for (std::uint32_t seed = 1; seed <= 40 && circuits < 8; ++seed) {
    const Model m = bench::random_tree(seed, bench::load_params(1000, 64));
    if (!one_tick_exact(m)) continue;
    Options o;
    o.semantics = Semantics::execution;
    o.timeout_ms = test::kTestBudget.count();
    o.max_cubes = 1;
    const Result r = solve(m, o);
    ASSERT_EQ(r.status, Status::solved) << seed << r.message;
    if (!r.requirements.circuit) continue;
    int inside = 0;
    for (int k = 0; k < 400; ++k) {
      const std::uint64_t s0 = rng();
      std::uint64_t s = s0;
      bool ok = test::tick_brute(m, 0, s);
      for (Lit l : m.goal) ok = ok && bool((s >> l.cond) & 1) == l.positive;
      ASSERT_EQ(evaluate(*r.requirements.circuit, state_of(s0, m.conditions.size())), ok) << seed << " " << s0;
      inside += ok;
    }
    EXPECT_EQ(r.requirements.satisfiable, true) << seed;  // every seed's R has a state (their DNFs)
    ++circuits;
  }
  EXPECT_GE(circuits, 6);
}

// The explanations made of DNFs (the failure profile, compare's differences) refuse an R that
// came as a circuit, as too large, rather than read its empty DNF.
TEST(AnswerCircuit, WhatNeedsTheDnfRefusesIt) {
  const api::Request chain = test::parse_ok(test::fallback_chain_document(
      4, R"({"max_cubes": 3, "semantics": "execution", "may_fail_all": true, "failure_profile": true})"));
  Workspace workspace;
  const FailureProfile p = failure_profile(chain.model, chain.options, workspace);
  EXPECT_EQ(p.status, Status::too_large) << p.message;
  EXPECT_NE(p.message.find("max_cubes"), std::string::npos);
  int compared = 0;
  for (std::uint32_t i = 0; i < 2000 && compared < 3; ++i) {
    const Model m = test::small_random_tree(900, i, 24);
    if (!validate(m, Semantics::compare).empty()) continue;
    Options o;
    o.timeout_ms = test::kTestBudget.count();
    o.semantics = Semantics::plans;
    const Result plans = solve(m, o);
    o.semantics = Semantics::execution;
    const Result execution = solve(m, o);
    // past max_cubes under execution only: the plans answer comes, the execution one is a circuit
    if (execution.requirements.dnf.size() <= plans.stats.cubes_found || !one_tick_exact(m)) continue;
    o.max_cubes = plans.stats.cubes_found;
    const Comparison c = compare(m, o, workspace);
    EXPECT_EQ(c.status, Status::too_large) << i << c.message;
    ++compared;
  }
  EXPECT_GE(compared, 1);
}

// The SMT-LIB2 term read back by Z3 is the circuit's function.
TEST(AnswerCircuit, ItsSmtlibTermIsTheSameFunctionToZ3) {
  int terms = 0;
  for (std::uint32_t i = 0; i < 300; i += 5) {
    const Model m = larger_execution_tree(i);
    if (!validate(m, Semantics::execution).empty() || !one_tick_exact(m)) continue;
    const Circuit c = circuit_of(m);
    std::string script;
    for (const std::string& name : m.conditions) script += "(declare-const |" + name + "| Bool)\n";
    script += "(assert " + api::circuit_smtlib(c, m) + ")\n";
    z3::context ctx;
    z3::solver s(ctx);
    s.add(ctx.parse_string(script.c_str()));
    for (std::uint64_t st = 0; st < (std::uint64_t(1) << m.conditions.size()); ++st) {
      const std::vector<bool> state = state_of(st, m.conditions.size());
      z3::expr_vector given(ctx);
      for (CondId k = 0; k < m.conditions.size(); ++k) {
        const z3::expr v = ctx.bool_const(m.conditions[k].c_str());
        given.push_back(state[k] ? v : !v);
      }
      ASSERT_EQ(s.check(given) == z3::sat, evaluate(c, state)) << i << " " << st;
    }
    const nlohmann::ordered_json j = api::circuit_object(c, m);
    ASSERT_EQ(j["nodes"].size(), c.nodes.size());
    EXPECT_EQ(j["smtlib"], api::circuit_smtlib(c, m));
    ++terms;
  }
  EXPECT_GE(terms, 40);
}

}  // namespace
}  // namespace cbt
