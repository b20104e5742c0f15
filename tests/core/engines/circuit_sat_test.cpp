// The execution circuit as clauses in CaDiCaL (core/engines/circuit_sat.hpp): under a whole
// state the target is the tick's result (nominal trees) or the circuit's value under the
// choices (the outcome forms), either way round; a refutation's failed assumptions refute
// alone; blocking clauses stay; a deadline that passes stops it.
#include <gtest/gtest.h>

#include <random>

#include "bench/generators.hpp"
#include "core/encode/circuit_values.hpp"
#include "core/encode/execution.hpp"
#include "core/engines/circuit_sat.hpp"
#include "core/semantics/outcome_form.hpp"
#include "tests/support.hpp"

namespace cbt {
namespace {

const Deadline kLong{std::chrono::minutes(1)};

// The literals fixing condition c of `state` for every c, then `extra`.
std::vector<int> fixing(const CircuitSat& sat, const std::vector<bool>& state, std::vector<int> extra) {
  for (CondId c = 0; c < state.size(); ++c) extra.push_back(sat.literal({c, state[c]}));
  return extra;
}

// Whether the target is `expected` under the assumptions, and the other value refuted; the
// refutation's failed assumptions refute alone.
void expect_target(CircuitSat& sat, const std::vector<int>& fixed, bool expected, const std::string& where) {
  for (const bool wanted : {true, false}) {
    std::vector<int> a = fixed;
    a.push_back(wanted ? sat.target() : -sat.target());
    const bool satisfiable = sat.solve(a, kLong);
    ASSERT_EQ(satisfiable, wanted == expected) << where;
    if (satisfiable) continue;
    std::vector<int> core;
    for (int l : a)
      if (sat.failed(l)) core.push_back(l);
    EXPECT_FALSE(sat.solve(core, kLong)) << where << ": the failed assumptions do not refute alone";
  }
}

TEST(CircuitSat, UnderEveryStateTheTargetIsTheTicksResult) {
  for (std::uint32_t i = 0; i < 120; ++i) {
    const Model m = test::under_v3(test::larger_execution_tree(i));  // one tick: what the circuit answers
    const std::vector<bool> truth = test::simulate_ticks(m);
    z3::context ctx;
    const ExecutionEncoding e = encode_execution(ctx, test::circuit_form(m));
    CircuitSat sat{CircuitGates(e)};
    for (std::uint64_t s = 0; s < truth.size(); s += 1 + i % 7)
      expect_target(sat, fixing(sat, test::state_of(s, m.conditions.size()), {}), truth[s],
                    "tree " + std::to_string(i) + " state " + std::to_string(s));
  }
}

TEST(CircuitSat, UnderChoicesTheTargetIsTheCircuitsValue) {
  std::mt19937 rng(11);
  int trees = 0;
  for (std::uint32_t seed = 1; seed <= 80; ++seed) {
    bench::RandomParams p;
    p.conditions = 4;
    p.actions = 4;
    p.nodes = 14;
    p.decorator_share = 0.3;
    p.may_fail_share = 0.6;
    const Model m = bench::random_tree(seed, p);
    if (!one_tick_exact(m) || has_one_tick_form(m)) continue;
    const OutcomeForm form = outcome_form(m, seed % 2 ? std::optional<std::uint32_t>(1) : std::nullopt, seed % 3 == 0);
    z3::context ctx;
    const ExecutionEncoding e = encode_execution(ctx, form.model);
    if (e.choices.size() == 0) continue;
    const CircuitGates gates(e);
    CircuitSat sat(gates);
    CircuitValues values(gates);
    const std::size_t n = form.model.conditions.size();
    for (int round = 0; round < 16; ++round) {
      std::vector<bool> state(n), choices(e.choices.size());
      std::vector<Lanes> lanes(n);
      for (CondId c = 0; c < n; ++c) {
        state[c] = rng() % 2 == 0;
        lanes[c] = state[c] ? Lanes{1, 0} : Lanes{0, 1};
      }
      std::vector<int> chosen;
      for (std::size_t o = 0; o < choices.size(); ++o) {
        choices[o] = rng() % 2 == 0;
        chosen.push_back(choices[o] ? sat.choice(o) : -sat.choice(o));
      }
      expect_target(sat, fixing(sat, state, chosen), (values.target(lanes, choices).one & 1) != 0,
                    "seed " + std::to_string(seed) + " round " + std::to_string(round));
    }
    ++trees;
  }
  EXPECT_GT(trees, 20);
}

TEST(CircuitSat, BlockingClausesStayAndAPassedDeadlineStops) {
  Model m = test::model_of(R"({"tree": {"type": "fallback", "children": [
    {"type": "condition", "condition": "a"}, {"type": "condition", "condition": "b"}]},
    "options": {"semantics": "execution"}})");
  z3::context ctx;
  const ExecutionEncoding e = encode_execution(ctx, m);
  CircuitSat sat{CircuitGates(e)};
  int models = 0;
  while (sat.solve({sat.target()}, kLong)) {  // R = a | b: three states, each blocked
    std::vector<int> blocking;
    for (CondId c = 0; c < 2; ++c)
      blocking.push_back(sat.value(sat.literal({c, true})) ? -sat.literal({c, true}) : sat.literal({c, true}));
    sat.add_clause(blocking);
    ASSERT_LE(++models, 3);
  }
  EXPECT_EQ(models, 3);
  EXPECT_TRUE(sat.solve({-sat.target()}, kLong));  // !a & !b
  const Deadline passed{std::chrono::milliseconds(0)};
  EXPECT_THROW(sat.solve({-sat.target()}, passed), TimeoutError);
}

}  // namespace
}  // namespace cbt
