// Shared by the tests: parsing shortcuts and a brute-force simulator that knows nothing of the
// encoding. Random trees come from bench/generators.hpp.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "api/request.hpp"
#include "api/response.hpp"
#include "bench/generators.hpp"
#include "core/core.hpp"
#include "core/internal.hpp"

namespace cbt::test {

// How many times slower than a release build this build may run (measured: ThreadSanitizer
// parses the hostile XML documents 50 times slower). A bound on wall time that only guards
// against a hang or a quadratic pass is scaled by it; the release build keeps it tight.
#if defined(__SANITIZE_THREAD__)
inline constexpr int kSlowdown = 50;
#elif defined(__SANITIZE_ADDRESS__)
inline constexpr int kSlowdown = 10;
#else
inline constexpr int kSlowdown = 1;
#endif

// The time budget of a solve in a test. It only guards against a hang: no test's answer depends
// on it, so a slower build (and a slow shared machine) must not run out of it.
inline constexpr std::chrono::milliseconds kTestBudget{60'000 * kSlowdown};

inline api::Request parse_ok(const std::string& json) {
  api::Parsed p = api::parse_request(json, api::Limits{});
  if (!p.request) {
    ADD_FAILURE() << "parse failed: " << api::to_body(p.problem);
    return {};
  }
  return std::move(*p.request);
}

inline Model model_of(const std::string& json) { return parse_ok(json).model; }

// The literal of the condition called `name` in `m`.
// Literals of hand-written cubes, condition c true or false: {x(0), nx(2)} is A & !C.
namespace lits {
constexpr Lit x(CondId c) { return {c, true}; }
constexpr Lit nx(CondId c) { return {c, false}; }
}  // namespace lits

// Whether state s (bit c is condition c) satisfies the model's assumption.
inline bool allowed(const Model& m, std::uint64_t s) {
  auto holds = [&](Lit l) { return bool((s >> l.cond) & 1) == l.positive; };
  return std::all_of(m.assume.begin(), m.assume.end(),
                     [&](const Clause& c) { return std::any_of(c.begin(), c.end(), holds); });
}

inline Lit lit_named(const Model& m, const std::string& name, bool positive = true) {
  const auto at = std::find(m.conditions.begin(), m.conditions.end(), name) - m.conditions.begin();
  EXPECT_LT(static_cast<std::size_t>(at), m.conditions.size()) << name;
  return {static_cast<CondId>(at), positive};
}

// R by the summaries and the walk (nullopt past `limit`), sorted.
inline std::optional<std::vector<Cube>> summarized(const Model& m, std::size_t limit = 65'536,
                                                   Semantics semantics = Semantics::plans) {
  Deadline deadline{kTestBudget};
  Stats stats;
  std::optional<std::vector<Cube>> cubes = summarize(m, semantics, deadline, limit, stats, nullptr);
  if (cubes) std::sort(cubes->begin(), cubes->end());
  return cubes;
}

inline api::Problem parse_fail(const std::string& json, const api::Limits& limits = {}) {
  api::Parsed p = api::parse_request(json, limits);
  EXPECT_FALSE(p.request) << "expected a problem for: " << json;
  return p.problem;
}

// The three ways to R: allsat by per-node summaries, allsat by enumeration alone (summaries
// off), and qe. Each is checked on its own by the case and random tests.
struct Method {
  std::string name;
  Options options;
};
inline std::vector<Method> every_method(Options base) {
  std::vector<Method> out;
  base.engine = Engine::allsat;
  out.push_back({"summaries", base});
  base.summary_limit = 0;
  out.push_back({"enumeration", base});
  base.engine = Engine::qe;
  out.push_back({"elimination", base});
  return out;
}

// One step of a plan: the merged preconditions and postconditions of the actions at it, and
// the leaves that execute there.
struct Step {
  std::vector<Lit> pre, post;
  std::vector<NodeId> leaves;
};
using Plan = std::vector<Step>;

// Every plan of the subtree at `id`, straight from the node rules of section 1 of the paper
// (a fallback offers each child's plans, a sequence concatenates, a parallel runs its children
// in one step). No time indices, no padding: NoOps change nothing. Stops at `cap` plans.
inline std::vector<Plan> plans_of(const Model& m, NodeId id, std::size_t cap) {
  const Node& n = m.nodes[id];
  switch (base_type(n.type)) {
    case NodeType::action: return {{Step{m.actions[n.action].pre, m.actions[n.action].post, {id}}}};
    case NodeType::condition: return {{Step{{n.lit}, {}, {id}}}};
    case NodeType::parallel: {
      Step s;
      for (NodeId c : n.children) {
        Plan p = plans_of(m, c, cap)[0];
        s.pre.insert(s.pre.end(), p[0].pre.begin(), p[0].pre.end());
        s.post.insert(s.post.end(), p[0].post.begin(), p[0].post.end());
        s.leaves.insert(s.leaves.end(), p[0].leaves.begin(), p[0].leaves.end());
      }
      return {{s}};
    }
    case NodeType::fallback: {
      std::vector<Plan> all;
      for (NodeId c : n.children)
        for (Plan& p : plans_of(m, c, cap)) {
          if (all.size() >= cap) return all;
          all.push_back(std::move(p));
        }
      return all;
    }
    case NodeType::sequence: {
      std::vector<Plan> acc{{}};
      for (NodeId c : n.children) {
        std::vector<Plan> next;
        std::vector<Plan> tail = plans_of(m, c, cap);
        for (const Plan& a : acc)
          for (const Plan& b : tail) {
            if (next.size() >= cap) break;
            Plan p = a;
            p.insert(p.end(), b.begin(), b.end());
            next.push_back(std::move(p));
          }
        acc = std::move(next);
      }
      return acc;
    }
    case NodeType::inverter:
    case NodeType::force_success:
    case NodeType::force_failure:
    case NodeType::repeat:
    case NodeType::retry:
    case NodeType::always_success:
    case NodeType::always_failure:
    case NodeType::if_then_else:
    case NodeType::parallel_all:
    default: break;  // the execution semantics' only; base_type() gives none of the others
  }
  return {};
}

// Whether plan `p` runs from state s0 (bit c is condition c) and ends in the goal.
inline bool runs(const Model& m, const Plan& p, std::uint64_t s0) {
  auto holds = [](std::uint64_t s, Lit l) { return bool((s >> l.cond) & 1) == l.positive; };
  std::uint64_t s = s0;
  for (const Step& st : p) {
    for (Lit l : st.pre)
      if (!holds(s, l)) return false;
    for (Lit l : st.post) s = l.positive ? (s | (1ull << l.cond)) : (s & ~(1ull << l.cond));
  }
  return std::all_of(m.goal.begin(), m.goal.end(), [&](Lit l) { return holds(s, l); });
}

// R as a truth table over the initial states (bit c of the index is condition c).
inline std::vector<bool> simulate(const Model& m, std::size_t cap = 200'000) {
  std::vector<Plan> plans = plans_of(m, 0, cap);
  std::vector<bool> r(std::size_t(1) << m.conditions.size(), false);
  for (std::uint64_t s0 = 0; s0 < r.size(); ++s0)
    r[s0] = std::any_of(plans.begin(), plans.end(), [&](const Plan& p) { return runs(m, p, s0); });
  return r;
}

// A node's tick as tick_brute saw it: the state before it, what it returned.
struct BruteStep {
  NodeId node;
  bool success;
  std::uint64_t before;
  std::optional<std::uint32_t> retry;  // set by the nearest recovery above it (TickStep::retry)
};

// The outcomes of one combination, for the may_fail actions' ticks whose pre holds, in order:
// `schedule` (true: Failure), until `most` have failed (the later ones succeed). A tick past the
// schedule sets ran_out (the run is then unfinished: the schedule must be longer).
struct BruteOutcomes {
  std::vector<bool> schedule;
  std::uint32_t most = ~std::uint32_t(0);
  std::size_t used = 0;
  std::uint32_t failures = 0;
  bool ran_out = false;
  bool fails() {
    if (failures >= most) return false;
    if (used == schedule.size()) {
      ran_out = true;
      return false;
    }
    failures += schedule[used] ? 1 : 0;
    return schedule[used++];
  }
};

inline bool tick_brute_node(const Model& m, NodeId id, std::uint64_t& s, std::vector<BruteStep>* trace,
                            BruteOutcomes* outcomes);

// One tick from the state `s` (bit c is condition c), written from the rules of the issue that
// defines the execution semantics and nothing of core/: Success or Failure, `s` updated; each
// node's tick appended to `trace` in the order the ticks begin, when given.
// With `outcomes`, may_fail actions fail as it says.
inline bool tick_brute(const Model& m, NodeId id, std::uint64_t& s, std::vector<BruteStep>* trace = nullptr,
                       BruteOutcomes* outcomes = nullptr) {
  const std::size_t at = trace ? trace->size() : 0;
  if (trace) trace->push_back({id, false, s, std::nullopt});
  const bool success = tick_brute_node(m, id, s, trace, outcomes);
  if (trace) (*trace)[at].success = success;
  return success;
}

inline bool tick_brute_node(const Model& m, NodeId id, std::uint64_t& s, std::vector<BruteStep>* trace,
                            BruteOutcomes* outcomes) {
  auto holds = [&](Lit l) { return bool((s >> l.cond) & 1) == l.positive; };
  const Node& n = m.nodes[id];
  switch (base_type(n.type)) {  // one tick without RUNNING (core/model/model.hpp)
    case NodeType::action: {
      const Action& a = m.actions[n.action];
      for (Lit l : a.pre)
        if (!holds(l)) return false;
      const bool failed = a.may_fail && outcomes && outcomes->fails();
      for (Lit l : failed ? a.post_fail : a.post) s = l.positive ? (s | (1ull << l.cond)) : (s & ~(1ull << l.cond));
      return !failed;
    }
    case NodeType::condition: return holds(n.lit);
    case NodeType::sequence:
      for (NodeId c : n.children)
        if (!tick_brute(m, c, s, trace, outcomes)) return false;
      return true;
    case NodeType::fallback:
      for (NodeId c : n.children)
        if (tick_brute(m, c, s, trace, outcomes)) return true;
      return false;
    case NodeType::parallel: {
      const std::size_t k = n.children.size();
      const std::size_t need = n.success_threshold ? n.success_threshold : k;
      const std::size_t fail = n.failure_threshold ? n.failure_threshold : k - need + 1;
      std::size_t won = 0, lost = 0;
      for (NodeId c : n.children) {
        if (tick_brute(m, c, s, trace, outcomes))
          ++won;
        else
          ++lost;
        if (won >= need) return true;
        if (lost >= fail || k - lost < need) return false;
      }
      ADD_FAILURE() << "a parallel ran out of children undecided";
      return false;
    }
    case NodeType::inverter: return !tick_brute(m, n.children[0], s, trace, outcomes);
    case NodeType::force_success: tick_brute(m, n.children[0], s, trace, outcomes); return true;
    case NodeType::force_failure: tick_brute(m, n.children[0], s, trace, outcomes); return false;
    case NodeType::repeat:
      for (std::uint32_t i = 0; i < n.count; ++i)
        if (!tick_brute(m, n.children[0], s, trace, outcomes)) return false;
      return true;
    case NodeType::retry:
      for (std::uint32_t i = 0; i < n.count; ++i)
        if (tick_brute(m, n.children[0], s, trace, outcomes)) return true;
      return false;
    case NodeType::always_success: return true;
    case NodeType::always_failure: return false;
    case NodeType::recovery: {  // one tick of Nav2's RecoveryNode, children without memory
      // child `c` ticked in retry `k`: the steps it adds that no nearer recovery claimed are k's
      auto attempt = [&](std::size_t c, std::uint32_t k) {
        const std::size_t from = trace ? trace->size() : 0;
        const bool ok = tick_brute(m, n.children[c], s, trace, outcomes);
        for (std::size_t j = from; trace && j < trace->size(); ++j)
          if (!(*trace)[j].retry) (*trace)[j].retry = k;
        return ok;
      };
      if (attempt(0, 0)) return true;
      for (std::uint32_t i = 1; i <= n.count; ++i) {
        if (!attempt(1, i)) return false;
        if (attempt(0, i)) return true;
      }
      return false;
    }
    case NodeType::round_robin:  // its first tick: from the first child
      for (std::size_t i = 0; i < n.children.size(); ++i)
        if (tick_brute(m, n.children[i], s, trace, outcomes)) return n.wrap_around || i + 1 < n.children.size();
      return false;
    case NodeType::if_then_else:
      if (tick_brute(m, n.children[0], s, trace, outcomes)) return tick_brute(m, n.children[1], s, trace, outcomes);
      return n.children.size() == 3 && tick_brute(m, n.children[2], s, trace, outcomes);
    case NodeType::parallel_all: {
      std::uint32_t failed = 0;
      for (NodeId c : n.children) failed += tick_brute(m, c, s, trace, outcomes) ? 0 : 1;
      return failed < (n.failure_threshold ? n.failure_threshold : 1);
    }
    default: break;  // base_type() gives none of the others
  }
  return false;
}

// The model as BehaviorTree.CPP 3.x runs it: nothing returns RUNNING, so where no
// sequence_with_memory is ticked again its runs are one tick (one_tick_exact()) and the circuit,
// the summaries and the ternary tick answer it; the tests of those use it.
inline Model under_v3(Model m) {
  m.btcpp_version = 3;
  return m;
}

// What the circuit, the summaries and the ternary tick are given for `m`: its one-tick form
// (core/semantics/tick.hpp) where it has one, as solve() gives them.
inline Model circuit_form(const Model& m) { return has_one_tick_form(m) ? one_tick_form(m).value() : m; }

inline std::vector<bool> state_of(std::uint64_t s, std::size_t C) {
  std::vector<bool> v(C);
  for (std::size_t c = 0; c < C; ++c) v[c] = (s >> c) & 1;
  return v;
}

// R_exec as a truth table over the initial states (bit c of the index is condition c): by the
// brute-force tick where one run is one tick without RUNNING (one_tick_exact()), else by
// core's tick_from(), which tests/conformance/ holds against BehaviorTree.CPP itself.
inline std::vector<bool> simulate_ticks(const Model& m) {
  std::vector<bool> r(std::size_t(1) << m.conditions.size(), false);
  const bool one_tick = one_tick_exact(m);
  for (std::uint64_t s0 = 0; s0 < r.size(); ++s0) {
    if (!one_tick) {
      r[s0] = tick_from(m, state_of(s0, m.conditions.size())).success;
      continue;
    }
    std::uint64_t s = s0;
    bool ok = tick_brute(m, 0, s);
    for (Lit l : m.goal) ok = ok && bool((s >> l.cond) & 1) == l.positive;
    r[s0] = ok;
  }
  return r;
}

// The states the model's assumption allows, as a truth table.
inline std::vector<bool> allowed_states(const Model& m) {
  std::vector<bool> out(std::size_t(1) << m.conditions.size());
  for (std::uint64_t s = 0; s < out.size(); ++s)
    out[s] = std::all_of(m.assume.begin(), m.assume.end(), [&](const Clause& c) {
      return std::any_of(c.begin(), c.end(), [&](Lit l) { return bool((s >> l.cond) & 1) == l.positive; });
    });
  return out;
}

// The brute-force tick from the state s0 under every combination of outcomes with at most
// `most` failures, depth-first (a combination cut short by a tick past its schedule is taken
// again one outcome longer, each way): visit(trace, ok) for each, ok when it succeeded and
// ended in the goal. Requires: one_tick_exact(m).
template <class Visit>
void for_each_brute_outcome(const Model& m, std::uint64_t s0, std::uint32_t most, Visit visit) {
  std::vector<std::vector<bool>> todo = {{}};
  while (!todo.empty()) {
    BruteOutcomes o{std::move(todo.back()), most};
    todo.pop_back();
    std::uint64_t s = s0;
    std::vector<BruteStep> trace;
    bool ok = tick_brute(m, 0, s, &trace, &o);
    if (o.ran_out) {
      for (bool fail : {false, true}) {
        todo.push_back(o.schedule);
        todo.back().push_back(fail);
      }
      continue;
    }
    for (Lit l : m.goal) ok = ok && bool((s >> l.cond) & 1) == l.positive;
    visit(trace, ok);
  }
}

// R under `mode` as a truth table, by the brute-force tick of every initial state under every
// combination of outcomes with at most `most` failures. Requires: one_tick_exact(m).
inline std::vector<bool> simulate_outcomes(const Model& m, OutcomeMode mode, std::uint32_t most = ~std::uint32_t(0)) {
  if (mode == OutcomeMode::nominal) return simulate_ticks(m);
  std::vector<bool> r(std::size_t(1) << m.conditions.size(), false);
  for (std::uint64_t s0 = 0; s0 < r.size(); ++s0) {
    bool any = false, every = true;
    for_each_brute_outcome(m, s0, most, [&](const std::vector<BruteStep>&, bool ok) {
      any = any || ok;
      every = every && ok;
    });
    r[s0] = mode == OutcomeMode::robust ? every : any;
  }
  return r;
}

// A run's trace with each node's ticks that resumed it from RUNNING merged into the tick that
// started it, which takes the status of the last: where one_tick_exact() holds, what one tick
// without RUNNING would have traced.
inline std::vector<TickStep> merged_resumptions(const std::vector<TickStep>& trace) {
  std::vector<TickStep> out;
  std::vector<std::pair<NodeId, std::size_t>> open;  // node, its step in `out`, while RUNNING
  for (const TickStep& step : trace) {
    auto it = std::find_if(open.begin(), open.end(), [&](const auto& o) { return o.first == step.node; });
    std::size_t at = out.size();
    if (it == open.end()) {
      out.push_back(step);
    } else {
      at = it->second;
      out[at].status = step.status;
      open.erase(it);
    }
    if (step.status == TickStatus::running) open.push_back({step.node, at});
  }
  return out;
}

// A document with a chain of k fallbacks (a_i | b_i) in sequence: R has 2^k prime cubes, so a
// large k is slow on purpose. `options` is the text of the "options" object, or empty.
inline std::string fallback_chain_document(int k, const std::string& options = "") {
  std::string json = R"({"tree": {"type": "sequence", "children": [)";
  for (int i = 0; i < k; ++i)
    json += std::string(i ? "," : "") + R"({"type": "fallback", "children": [{"type": "condition", "condition": "a)" +
            std::to_string(i) + R"("}, {"type": "condition", "condition": "b)" + std::to_string(i) + R"("}]})";
  return json + "]}" + (options.empty() ? "" : ", \"options\": " + options) + "}";
}

// Whether the state `s` (bit c is condition c) lies in `cube`.
inline bool in(const Cube& cube, std::uint64_t s) {
  return std::all_of(cube.begin(), cube.end(), [&](Lit l) { return bool((s >> l.cond) & 1) == l.positive; });
}

// What the brute-force tick from `s` says, against the run claimed for it: the result, the
// nodes in order with their statuses, and for each failed leaf a literal false at that moment
// (an action's first false precondition).
inline void expect_replays(const Model& m, const TracedRun& run, std::uint64_t s, const std::string& where) {
  if (!one_tick_exact(m)) {  // the run from the full state s, to which the cube's run must be equal
    Cube full;
    for (CondId c = 0; c < m.conditions.size(); ++c) full.push_back({c, bool((s >> c) & 1)});
    Deadline deadline{kTestBudget};
    TracedRun own;
    for_each_run(m, full, deadline, [&](TracedRun&& r) {
      own = std::move(r);
      return false;
    });
    EXPECT_EQ(run.success, own.success) << where;
    EXPECT_EQ(run.never_returns, own.never_returns) << where;
    EXPECT_EQ(run.false_goal, own.false_goal) << where;
    ASSERT_EQ(run.trace.size(), own.trace.size()) << where;
    for (std::size_t i = 0; i < own.trace.size(); ++i) {
      EXPECT_EQ(run.trace[i].node, own.trace[i].node) << where << " step " << i;
      EXPECT_EQ(run.trace[i].status, own.trace[i].status) << where << " step " << i;
      EXPECT_EQ(run.trace[i].retry, own.trace[i].retry) << where << " step " << i;
      EXPECT_EQ(run.trace[i].false_literal, own.trace[i].false_literal) << where << " step " << i;
    }
    return;
  }
  const std::vector<TickStep> merged = merged_resumptions(run.trace);
  std::vector<BruteStep> trace;
  std::uint64_t end = s;
  bool success = tick_brute(m, 0, end, &trace);
  std::optional<Lit> false_goal;
  for (Lit l : m.goal)
    if (success && !false_goal && bool((end >> l.cond) & 1) != l.positive) false_goal = l;
  EXPECT_EQ(run.success, success && !false_goal) << where;
  EXPECT_EQ(run.false_goal, false_goal) << where;
  ASSERT_EQ(merged.size(), trace.size()) << where;
  for (std::size_t i = 0; i < trace.size(); ++i) {
    EXPECT_EQ(merged[i].node, trace[i].node) << where << " step " << i;
    EXPECT_EQ(merged[i].success(), trace[i].success) << where << " step " << i;
    EXPECT_EQ(merged[i].retry, trace[i].retry.value_or(0)) << where << " step " << i;
    const Node& n = m.nodes[trace[i].node];
    const bool leaf = n.type == NodeType::action || n.type == NodeType::condition;
    ASSERT_EQ(merged[i].false_literal.has_value(), leaf && !trace[i].success) << where << " step " << i;
    if (!merged[i].false_literal) continue;
    const Lit l = *merged[i].false_literal;
    const std::uint64_t before = trace[i].before;
    EXPECT_NE(bool((before >> l.cond) & 1), l.positive) << where << " step " << i;
    if (n.type == NodeType::condition) {
      EXPECT_EQ(l, n.lit);
    }
    if (n.type == NodeType::action) {
      const std::vector<Lit>& pre = m.actions[n.action].pre;
      auto first_false =
          std::find_if(pre.begin(), pre.end(), [&](Lit p) { return bool((before >> p.cond) & 1) != p.positive; });
      ASSERT_NE(first_false, pre.end());
      EXPECT_EQ(l, *first_false) << where << " step " << i;
    }
  }
}

// Some clauses (least_clauses to least_clauses + 2 of them) of one to most_literals literals
// over m's conditions.
inline std::vector<Clause> random_assumption(const Model& m, std::mt19937& rng, std::size_t least_clauses = 1,
                                             std::size_t most_literals = 3) {
  std::vector<Clause> out;
  const std::size_t clauses = least_clauses + rng() % 3;
  for (std::size_t i = 0; i < clauses; ++i) {
    Clause c;
    const std::size_t size = 1 + rng() % most_literals;
    for (std::size_t k = 0; k < size; ++k) {
      const Lit l{static_cast<CondId>(rng() % m.conditions.size()), rng() % 2 == 0};
      if (std::none_of(c.begin(), c.end(), [&](Lit o) { return o.cond == l.cond; })) c.push_back(l);
    }
    std::sort(c.begin(), c.end());
    out.push_back(std::move(c));
  }
  return out;
}

// The i-th small random tree of a test's family (seeds from `first_seed`): 1..8 conditions,
// 1..5 actions, at most 1..`nodes` nodes, plans-semantics nodes only.
inline Model small_random_tree(std::uint32_t first_seed, std::uint32_t i, std::size_t nodes) {
  bench::RandomParams p;
  p.conditions = 1 + i % 8;
  p.actions = 1 + i % 5;
  p.nodes = 1 + (7 * i) % nodes;
  return bench::random_tree(first_seed + i, p);
}

// The i-th of 300 execution trees of 10 to 69 nodes over 8 conditions, with decorators and
// parallels of subtrees; every third with if_then_else nodes and always_* leaves too.
inline Model larger_execution_tree(std::uint32_t i) {
  bench::RandomParams p;
  p.conditions = 8;
  p.actions = 6;
  p.nodes = 10 + i % 60;
  p.max_children = 4;
  p.parallel_share = 0.3;
  p.decorator_share = 0.3;
  if (i % 3 == 2) p.btcpp_share = 0.25;
  if (i % 4 == 3) p.nav2_share = 0.2;
  return bench::random_tree(1207 + i, p);
}

}  // namespace cbt::test
