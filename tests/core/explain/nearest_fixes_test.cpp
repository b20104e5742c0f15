// The nearest fixes of a failing state (core/explain/nearest_fixes.hpp) against brute force: every
// way of changing the state (each fixed condition kept or flipped, each free one left free or
// fixed either way) whose allowed completions all lie in R, and of which some is allowed, by
// the truth table of R; the fewest changes, and every change set of that size. Both semantics,
// with and without assumptions; the runs and plans the checks give each fix hold from its state.
#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>

#include "bench/generators.hpp"
#include "core/explain/nearest_fixes.hpp"
#include "core/explain/plan_witness.hpp"
#include "core/model/assumption.hpp"
#include "tests/support.hpp"

namespace cbt {
namespace {

using test::in;
using test::random_assumption;

// The fixes by brute force: the fewest changes and every change set of that size (none when R
// has no allowed state). `r` and `allowed` are truth tables over the states.
std::pair<std::uint32_t, std::set<Cube>> brute_fixes(std::size_t n, const Cube& q, const std::vector<bool>& r,
                                                     const std::vector<bool>& allowed) {
  std::vector<std::int8_t> given(n, -1);
  for (Lit l : q) given[l.cond] = l.positive;
  std::uint32_t best = ~std::uint32_t(0);
  std::set<Cube> out;
  std::uint64_t candidates = 1;
  for (std::size_t c = 0; c < n; ++c) candidates *= 3;
  for (std::uint64_t k = 0; k < candidates; ++k) {
    // digit c: 0 keep, 1 the condition false, 2 true (a change unless q already has that value)
    Cube changes, cube;
    std::uint64_t digits = k;
    bool valid = true;
    for (CondId c = 0; c < n; ++c, digits /= 3) {
      const auto d = static_cast<int>(digits % 3);
      if (d == 0) {
        if (given[c] >= 0) cube.push_back({c, given[c] == 1});
        continue;
      }
      const bool v = d == 2;
      if (given[c] == static_cast<std::int8_t>(v)) valid = false;  // the same as keeping it
      changes.push_back({c, v});
      cube.push_back({c, v});
    }
    if (!valid || changes.size() > best) continue;
    bool some = false, inside = true;
    for (std::uint64_t s = 0; s < r.size() && inside; ++s)
      if (allowed[s] && in(cube, s)) {
        some = true;
        inside = r[s];
      }
    if (!some || !inside) continue;
    if (changes.size() < best) out.clear();
    best = static_cast<std::uint32_t>(changes.size());
    out.insert(changes);
  }
  return {out.empty() ? 0 : best, out};
}

std::string cubes_text(const std::set<Cube>& cubes) {
  std::string out;
  for (const Cube& c : cubes) {
    out += "{";
    for (Lit l : c) out += (l.positive ? "" : "!") + std::to_string(l.cond) + " ";
    out += "}";
  }
  return out;
}

bench::RandomParams fix_trees(std::uint32_t i, bool execution) {
  bench::RandomParams p;
  p.conditions = 2 + i % 6;
  p.actions = 1 + i % 5;
  p.nodes = 3 + (7 * i) % 30;
  p.decorator_share = execution ? 0.3 : 0;
  p.nav2_share = execution && i % 4 == 1 ? 0.2 : 0;
  return p;
}

// A random partial state: each condition fixed with probability 1/2.
Cube random_half_cube(const Model& m, std::mt19937& rng) {
  Cube c;
  for (CondId v = 0; v < m.conditions.size(); ++v)
    if (rng() % 2 == 0) c.push_back({v, rng() % 2 == 0});
  return c;
}

// Whether the state `s` of the cube `c` is allowed by the truth table.
bool some_allowed(const Cube& c, const std::vector<bool>& allowed) {
  for (std::uint64_t s = 0; s < allowed.size(); ++s)
    if (allowed[s] && in(c, s)) return true;
  return false;
}

void fixes_are_those_of_brute_force(Semantics semantics) {
  const bool execution = semantics == Semantics::execution;
  std::mt19937 rng(execution ? 23 : 29);
  const Deadline deadline{test::kTestBudget};
  std::map<std::uint32_t, std::size_t> sizes;  // how many checks had fixes of each size
  std::size_t assumed = 0, many = 0;
  for (std::uint32_t i = 0; i < 400; ++i) {
    Model m = bench::random_tree(20261225 + i, fix_trees(i, execution));
    if (i % 2 == 1) m.assume = random_assumption(m, rng);
    const std::vector<bool> r = execution ? test::simulate_ticks(m) : test::simulate(m);
    const std::vector<bool> allowed = test::allowed_states(m);
    Options o;
    o.semantics = semantics;
    Workspace workspace;
    const Result res = solve(m, o, workspace);
    if (res.status == Status::unsatisfiable_assumption) continue;
    ASSERT_EQ(res.status, Status::solved) << "tree " << i;
    for (int t = 0; t < 4; ++t) {
      const Cube q = random_half_cube(m, rng);
      bool inside = true;
      for (std::uint64_t s = 0; s < r.size(); ++s) inside = inside && (!allowed[s] || !in(q, s) || r[s]);
      if (inside || !some_allowed(q, allowed)) continue;
      const auto [size, expected] = brute_fixes(m.conditions.size(), q, r, allowed);
      const std::string where = "tree " + std::to_string(i) + " check " + std::to_string(t);
      const Fixes f = nearest_fixes(m.conditions.size(), q, res.requirements.dnf, ruled_out(m), 1'000, deadline);
      EXPECT_FALSE(f.more || f.stopped) << where;
      EXPECT_EQ(f.size, size) << where;
      std::set<Cube> got;
      for (const Fix& fix : f.fixes) {
        got.insert(fix.changes);
        Cube state = q;
        for (Lit l : fix.changes) {
          std::erase_if(state, [&](Lit kept) { return kept.cond == l.cond; });
          state.push_back(l);
        }
        std::sort(state.begin(), state.end());
        EXPECT_EQ(fix.state, state) << where;
      }
      EXPECT_EQ(got.size(), f.fixes.size()) << where << ": a fix listed twice";
      EXPECT_EQ(got, expected) << where;
      ++sizes[size];
      assumed += m.assume.empty() ? 0 : 1;
      many += expected.size() > 1 ? 1 : 0;

      // The checks give each fix a run or plan that holds from its state; POST /check's, from
      // the runs alone, gives the same fixes.
      if (execution) {
        const StandaloneCheck alone = check_state_alone(m, q, o, workspace);
        ASSERT_EQ(alone.status, Status::solved) << where;
        EXPECT_FALSE(alone.solved_r) << where;
        std::set<Cube> by_runs;
        for (const Fix& fix : alone.check.fixes.fixes) by_runs.insert(fix.changes);
        EXPECT_EQ(by_runs, expected) << where << " (by the runs) " << cubes_text(by_runs) << " vs "
                                     << cubes_text(expected) << " q " << cubes_text({q}) << " assume "
                                     << m.assume.size() << " stopped " << alone.check.fixes.stopped;
        EXPECT_EQ(alone.check.fixes.size, size) << where << " (by the runs)";
        EXPECT_EQ(alone.check.fix_runs.size(), alone.check.fixes.fixes.size()) << where;
        const StateCheck c = check_state(m, q, res.requirements.dnf, 1'000, deadline, o);
        ASSERT_FALSE(c.holds) << where;
        ASSERT_EQ(c.fix_runs.size(), c.fixes.fixes.size()) << where;
        for (std::size_t k = 0; k < c.fix_runs.size(); ++k) {
          EXPECT_TRUE(c.fix_runs[k].success) << where;
          for (std::uint64_t s = 0; s < r.size(); ++s)
            if (allowed[s] && in(c.fix_runs[k].states, s)) {
              EXPECT_TRUE(in(c.fixes.fixes[k].state, s)) << where;
              test::expect_replays(m, c.fix_runs[k], s, where);
              break;
            }
        }
      } else {
        const PlanCheck c = check_state_plans(m, q, res.requirements.dnf, 1'000, deadline, workspace);
        ASSERT_FALSE(c.holds) << where;
        ASSERT_EQ(c.fix_plans.size(), c.fixes.fixes.size()) << where;
        for (std::size_t k = 0; k < c.fix_plans.size(); ++k) {
          EXPECT_TRUE(some_allowed(c.fix_plans[k].states, allowed)) << where;
          for (std::uint64_t s = 0; s < r.size(); ++s)
            if (allowed[s] && in(c.fix_plans[k].states, s)) {
              EXPECT_TRUE(in(c.fixes.fixes[k].state, s) && r[s]) << where;
            }
        }
      }
    }
  }
  // Every size from none (R false where allowed) to three changes is exercised, with
  // assumptions, and with several fixes of the fewest changes.
  for (std::uint32_t size = 0; size <= 3; ++size) EXPECT_GT(sizes[size], 0u) << size << " changes";
  EXPECT_GT(assumed, 50u);
  EXPECT_GT(many, 50u);
}

TEST(NearestFixes, AreThoseOfBruteForceUnderExecution) { fixes_are_those_of_brute_force(Semantics::execution); }

TEST(NearestFixes, AreThoseOfBruteForceUnderPlans) { fixes_are_those_of_brute_force(Semantics::plans); }

// R = a & b & c & d over four conditions; the state !a & !b: the fix sets a and b, and fixes c
// and d (left free), four changes; with room for none, `more`; with a budget of a few points,
// the search stops and says no fix has fewer changes than where it stopped.
TEST(NearestFixes, SayWhenThereAreMoreAndWhenTheSearchStopped) {
  const Deadline deadline{test::kTestBudget};
  const std::vector<Cube> dnf = {{{0, true}, {1, true}, {2, true}, {3, true}}};
  const Cube q = {{0, false}, {1, false}};
  const Fixes f = nearest_fixes(4, q, dnf, {}, 10, deadline);
  ASSERT_EQ(f.fixes.size(), 1u);
  EXPECT_EQ(f.size, 4u);
  EXPECT_EQ(f.fixes[0].changes, dnf[0]);
  EXPECT_EQ(f.fixes[0].state, dnf[0]);
  EXPECT_FALSE(f.more || f.stopped);

  const Fixes none = nearest_fixes(4, q, dnf, {}, 0, deadline);
  EXPECT_TRUE(none.fixes.empty());
  EXPECT_TRUE(none.more);
  EXPECT_EQ(none.size, 4u);

  const Fixes stopped = nearest_fixes(4, q, dnf, {}, 10, deadline, 3);
  EXPECT_TRUE(stopped.stopped);
  EXPECT_TRUE(stopped.fixes.empty());
  EXPECT_LT(stopped.size, 4u);
  EXPECT_GT(stopped.size, 0u);

  // With the states where d is true ruled out, R has no allowed state: no fix.
  const Fixes ruled = nearest_fixes(4, q, dnf, {{{3, true}}}, 10, deadline);
  EXPECT_TRUE(ruled.fixes.empty());
  EXPECT_EQ(ruled.size, 0u);
}

}  // namespace
}  // namespace cbt
