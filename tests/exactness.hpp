// Exactness against brute force, shared by the random tests and the slow suite: an answer
// equals the simulator's truth table, every cube is prime, the cover is irredundant.
#pragma once

#include <string>
#include <vector>

#include "bench/generators.hpp"
#include "tests/support.hpp"

namespace cbt::test {

// Checks a solved answer against the truth table of R: on the states `allowed` marks (all when
// not given) the answer is R; every cube is prime and the cover irredundant up to the others
// (the don't-cares of an assumption).
inline void expect_exact(const Model& m, const Result& res, const std::vector<bool>& truth, const std::string& what,
                         const std::vector<bool>* allowed = nullptr) {
  ASSERT_EQ(res.status, Status::solved) << what << ": " << res.message;
  const std::size_t C = m.conditions.size();
  const auto& dnf = res.requirements.dnf;
  auto is_allowed = [&](std::uint64_t s) { return !allowed || (*allowed)[s]; };
  for (std::uint64_t s = 0; s < truth.size(); ++s) {
    if (!is_allowed(s)) continue;
    auto st = state_of(s, C);
    ASSERT_EQ(evaluate(dnf, st), truth[s]) << what << ": dnf wrong at state " << s;
    ASSERT_EQ(evaluate(res.requirements.formula, st), truth[s]) << what << ": formula wrong at state " << s;
  }
  auto some_state_in = [&](const Cube& cube, auto pred) {
    for (std::uint64_t s = 0; s < truth.size(); ++s) {
      bool in = is_allowed(s);
      for (Lit l : cube) in = in && bool((s >> l.cond) & 1) == l.positive;
      if (in && pred(s)) return true;
    }
    return false;
  };
  for (std::size_t i = 0; i < dnf.size(); ++i) {
    for (std::size_t k = 0; k < dnf[i].size(); ++k) {  // prime: dropping any literal leaves R
      Cube smaller = dnf[i];
      smaller.erase(smaller.begin() + static_cast<std::ptrdiff_t>(k));
      EXPECT_TRUE(some_state_in(smaller, [&](std::uint64_t s) { return !truth[s]; }))
          << what << ": cube " << i << " is not prime";
    }
    EXPECT_TRUE(some_state_in(dnf[i],
                              [&](std::uint64_t s) {  // irredundant: covers a state alone
                                auto st = state_of(s, C);
                                for (std::size_t j = 0; j < dnf.size(); ++j)
                                  if (j != i && evaluate(std::vector<Cube>{dnf[j]}, st)) return false;
                                return true;
                              }))
        << what << ": cube " << i << " is redundant";
  }
  bool all = true, any = false;
  for (std::uint64_t s = 0; s < truth.size(); ++s)
    if (is_allowed(s)) {
      all = all && truth[s];
      any = any || truth[s];
    }
  EXPECT_EQ(res.requirements.valid, all) << what;
  EXPECT_EQ(res.requirements.satisfiable, any) << what;
}

// The method named (see every_method) against the simulator on the first `trees` of 500 small
// random trees; one test per method, so ctest spreads them over the cores. Under the execution
// semantics the trees have decorators and parallels of subtrees with thresholds (and, at
// `btcpp_share` and `nav2_share`, the nodes those draw), and the truth is the tick simulator's.
inline void method_equals_the_simulator(const std::string& name, std::uint32_t trees,
                                        Semantics semantics = Semantics::plans, double btcpp_share = 0,
                                        double nav2_share = 0) {
  const bool execution = semantics == Semantics::execution;
  int solved = 0, nontrivial = 0;
  for (std::uint32_t i = 0; i < trees; ++i) {
    bench::RandomParams p;
    p.conditions = 1 + i % 10;
    p.actions = 1 + i % 5;
    p.nodes = 1 + (7 * i) % 14;
    p.max_children = 3;
    p.parallel_share = 0.25;
    p.decorator_share = execution ? 0.25 : 0;
    p.btcpp_share = btcpp_share;
    p.nav2_share = nav2_share;
    Model m = bench::random_tree(20261213 + i, p);
    if (i % 2) m.btcpp_version = 3;  // one tick without RUNNING: the engines answer it, not the runs
    ASSERT_TRUE(validate(m, semantics).empty()) << "generator made an invalid tree, seed index " << i;
    std::vector<bool> truth = execution ? simulate_ticks(m) : simulate(m);
    Options o;
    o.timeout_ms = kTestBudget.count();
    o.semantics = semantics;
    for (const Method& method : every_method(o)) {
      if (method.name != name) continue;
      Result res = solve(m, method.options);
      // these summaries stay far below the limit; a run that is more than one tick without
      // RUNNING is solved from the runs
      EXPECT_EQ(to_string(res.stats.path), !execution || one_tick_exact(m) ? method.name : "runs");
      expect_exact(m, res, truth, "tree " + std::to_string(i) + " " + method.name);
      if (::testing::Test::HasFatalFailure()) return;
      ++solved;
      if (res.requirements.satisfiable && !res.requirements.valid) ++nontrivial;
    }
  }
  EXPECT_EQ(solved, static_cast<int>(trees));
  EXPECT_GT(nontrivial, static_cast<int>(trees) / 5);  // the generator must not make only trivial trees
}

}  // namespace cbt::test
