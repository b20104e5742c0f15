// The execution circuit: its definitions give every initial state exactly one value of every
// intermediate variable, and the target's value is the tick's result; its values without a
// solver are Z3's.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <unordered_map>

#include "bench/generators.hpp"
#include "core/encode/circuit_values.hpp"
#include "core/encode/encoding.hpp"
#include "core/encode/execution.hpp"
#include "core/semantics/outcome_form.hpp"
#include "core/semantics/tick.hpp"
#include "tests/support.hpp"

namespace cbt {
namespace {

// A random tree of 12 nodes over 4 conditions, with decorators, and on odd seeds if_then_else,
// always_success and always_failure; `may_fail_share` of its actions may fail.
Model small_tree(std::uint32_t seed, double may_fail_share = 0) {
  bench::RandomParams p;
  p.conditions = 4;
  p.actions = 4;
  p.nodes = 12;
  p.decorator_share = 0.3;
  p.btcpp_share = seed % 2 ? 0.3 : 0;
  p.may_fail_share = may_fail_share;
  return bench::random_tree(seed, p);
}

TEST(EncodeExecution, OnRandomTreesTheTargetIsTheTicksResultForEveryInitialState) {
  int differ = 0;
  for (std::uint32_t seed = 1; seed <= 60; ++seed) {
    Model m = small_tree(seed);
    ASSERT_TRUE(validate(m, Semantics::execution).empty());
    z3::context ctx;
    ExecutionEncoding e = encode_execution(ctx, m);
    EXPECT_LE(m.conditions.size() + e.defined.size(), execution_size_estimate(m)) << seed;
    z3::solver s = boolean_solver(ctx);
    s.add(e.definitions);
    for (std::uint64_t s0 = 0; s0 < 16; ++s0) {
      const std::vector<bool> state = test::state_of(s0, 4);
      z3::expr_vector fixed(ctx);
      for (CondId c = 0; c < 4; ++c) fixed.push_back(state[c] ? e.initial[c] : !e.initial[c]);
      ASSERT_EQ(s.check(fixed), z3::sat) << seed;
      z3::model model = s.get_model();
      // one model: no other value of any defined variable is possible under this state
      z3::expr_vector other(ctx);
      for (unsigned k = 0; k < e.defined.size(); ++k)
        other.push_back(model.eval(e.defined[static_cast<int>(k)], true).is_true() ? !e.defined[static_cast<int>(k)]
                                                                                   : e.defined[static_cast<int>(k)]);
      s.push();
      s.add(z3::mk_or(other));
      EXPECT_EQ(s.check(fixed), z3::unsat) << seed << " state " << s0;
      s.pop();
      const bool target = model.eval(e.target, true).is_true();
      EXPECT_EQ(target, tick_from(m, state).success) << seed << " state " << s0;
      differ += target;
    }
  }
  EXPECT_GT(differ, 60);  // the trees are not all failing
}

// The depth of a term's operators, 0 for a variable or a constant.
unsigned depth(const z3::expr& e, std::unordered_map<unsigned, unsigned>& memo) {
  if (!e.is_app() || e.num_args() == 0) return 0;
  if (const auto it = memo.find(e.id()); it != memo.end()) return it->second;
  unsigned d = 0;
  for (unsigned i = 0; i < e.num_args(); ++i) d = std::max(d, depth(e.arg(i), memo));
  return memo[e.id()] = d + 1;
}

// What the allsat engine solves: under each initial state the inlined circuit's definitions
// give its target one value, the tick's result.
void expect_inlined_circuit_is_the_tick(const Model& m, int& succeed) {
  z3::context ctx;
  ExecutionEncoding e = encode_execution(ctx, m);
  InlinedCircuit circuit = inlined(e);
  z3::solver s = boolean_solver(ctx);
  s.add(circuit.definitions);
  for (std::uint64_t s0 = 0; s0 < (std::uint64_t(1) << m.conditions.size()); ++s0) {
    const std::vector<bool> state = test::state_of(s0, m.conditions.size());
    z3::expr_vector fixed(ctx);
    for (CondId c = 0; c < m.conditions.size(); ++c) fixed.push_back(state[c] ? e.initial[c] : !e.initial[c]);
    const bool success = tick_from(m, state).success;
    fixed.push_back(success ? !circuit.target : circuit.target);
    EXPECT_EQ(s.check(fixed), z3::unsat) << "state " << s0;  // the target cannot take the other value
    succeed += success;
  }
}

// Most small trees are inlined whole: the target reads the time-0 variables alone.
TEST(EncodeExecution, TheInlinedCircuitIsTheTicksResultForEveryInitialState) {
  int succeed = 0, whole = 0;
  for (std::uint32_t seed = 1; seed <= 60; ++seed) {
    Model m = small_tree(seed);
    z3::context ctx;
    ExecutionEncoding e = encode_execution(ctx, m);
    whole += inlined(e).definitions.empty();
    expect_inlined_circuit_is_the_tick(m, succeed);
  }
  EXPECT_GT(succeed, 60);
  EXPECT_GE(whole, 50);  // 56 of 60 when written
}

// A sequence of 60 actions that set and clear b threads one term through all of them: past
// kInlineDepth a variable keeps its definition, so no term the solver gets is much deeper
// (a kept definition's term reads terms of at most that depth).
TEST(EncodeExecution, TheInlinedCircuitKeepsADefinitionWhereATermWouldPassTheDepthBound) {
  std::string children;
  for (int i = 0; i < 60; ++i)
    children += std::string(i ? ", " : "") + R"({"type": "action", "action": ")" + (i % 2 ? "Clear" : "Set") + "\"}";
  const Model m = test::model_of(
      R"({"actions": {"Set": {"pre": ["a"], "post": ["b"]}, "Clear": {"pre": ["b"], "post": ["!b"]}},
    "tree": {"type": "fallback", "children": [{"type": "sequence", "children": [)" +
      children + R"(]}, {"type": "condition", "condition": "b"}]}, "options": {"semantics": "execution"}})");
  z3::context ctx;
  ExecutionEncoding e = encode_execution(ctx, m);
  InlinedCircuit circuit = inlined(e);
  EXPECT_FALSE(circuit.definitions.empty());
  EXPECT_LT(circuit.definitions.size(), e.definitions.size() / 4);
  std::unordered_map<unsigned, unsigned> memo;
  for (unsigned i = 0; i < circuit.definitions.size(); ++i)
    EXPECT_LE(depth(circuit.definitions[static_cast<int>(i)].arg(1), memo), 2 * kInlineDepth);
  int succeed = 0;
  expect_inlined_circuit_is_the_tick(m, succeed);
  EXPECT_EQ(succeed, 3);  // a & b, a & !b: the sequence succeeds; !a & b: the condition
}

TEST(EncodeExecution, ACircuitPastTheLimitIsRefusedBeforeItIsBuilt) {
  Model m;
  m.conditions = {"a"};
  Node p{NodeType::parallel, 0, {}, {}};
  for (NodeId i = 1; i <= 5000; ++i) p.children.push_back(i);
  p.success_threshold = 2500;
  m.nodes.push_back(p);
  for (int i = 0; i < 5000; ++i) m.nodes.push_back({NodeType::condition, 0, {0, true}, {}});
  EXPECT_GT(execution_size_estimate(m), kMaxPaperSize);
  z3::context ctx;
  EXPECT_THROW(encode_execution(ctx, m), TooLargeError);
}

// The circuit's values without a solver (core/encode/circuit_values.hpp) on the outcome forms
// of random trees: every known lane is the value Z3 gives the circuit under that state and those
// choices, and a lane of a cube with unknowns is known only where every state of the cube agrees.
// The target by Z3 under the full state s and the choices.
bool solved_target(z3::solver& s, const ExecutionEncoding& e, std::uint64_t state, const std::vector<bool>& choices) {
  z3::expr_vector fixed(s.ctx());
  for (unsigned c = 0; c < e.initial.size(); ++c)
    fixed.push_back((state >> c) & 1 ? e.initial[static_cast<int>(c)] : !e.initial[static_cast<int>(c)]);
  for (unsigned o = 0; o < e.choices.size(); ++o)
    fixed.push_back(choices[o] ? e.choices[static_cast<int>(o)] : !e.choices[static_cast<int>(o)]);
  EXPECT_EQ(s.check(fixed), z3::sat);
  return s.get_model().eval(e.target, true).is_true();
}

TEST(CircuitValues, EqualZ3sValueOfTheCircuitAndTernaryLanesAreSound) {
  std::mt19937 rng(37);
  int trees = 0, unknown_known = 0;
  for (std::uint32_t seed = 1; seed <= 40; ++seed) {
    const Model m = small_tree(seed, 0.6);
    if (!one_tick_exact(m) || has_one_tick_form(m)) continue;
    const OutcomeForm form = outcome_form(m, seed % 2 ? std::optional<std::uint32_t>(1) : std::nullopt, seed % 3 == 0);
    z3::context ctx;
    const ExecutionEncoding e = encode_execution(ctx, form.model);
    z3::solver s = boolean_solver(ctx);
    s.add(e.definitions);
    const CircuitGates gates(e);
    CircuitValues values(gates);
    const std::size_t n = form.model.conditions.size(), states = std::size_t(1) << n;
    ASSERT_LE(states, 64u);
    for (int round = 0; round < 4; ++round) {
      std::vector<bool> choices(e.choices.size());
      for (std::size_t o = 0; o < choices.size(); ++o) choices[o] = rng() % 2 == 0;
      std::vector<bool> truth(states);
      std::vector<Lanes> lanes(n);
      for (std::uint64_t st = 0; st < states; ++st) {
        truth[st] = solved_target(s, e, st, choices);
        for (CondId c = 0; c < n; ++c) ((st >> c) & 1 ? lanes[c].one : lanes[c].zero) |= std::uint64_t(1) << st;
      }
      const Lanes all = values.target(lanes, choices);
      for (std::uint64_t st = 0; st < states; ++st) {
        EXPECT_EQ((all.one >> st) & 1, truth[st] ? 1u : 0u) << "seed " << seed << " state " << st;
        EXPECT_EQ((all.zero >> st) & 1, truth[st] ? 0u : 1u) << "seed " << seed << " state " << st;
      }
      for (int k = 0; k < 8; ++k) {  // a random cube in lane 0
        std::fill(lanes.begin(), lanes.end(), Lanes{});
        Cube cube;
        for (CondId c = 0; c < n; ++c)
          if (rng() % 2 == 0) {
            cube.push_back({c, rng() % 2 == 0});
            (cube.back().positive ? lanes[c].one : lanes[c].zero) = 1;
          }
        const Lanes v = values.target(lanes, choices);
        bool every = true, none = true;
        for (std::uint64_t st = 0; st < states; ++st)
          if (test::in(cube, st)) (truth[st] ? none : every) = false;
        EXPECT_TRUE(!(v.one & 1) || every) << "seed " << seed;
        EXPECT_TRUE(!(v.zero & 1) || none) << "seed " << seed;
        unknown_known += (v.one | v.zero) & 1 ? 1 : 0;
      }
    }
    ++trees;
  }
  EXPECT_GT(trees, 20);
  EXPECT_GT(unknown_known, 50);  // the ternary lanes decide many cubes, or the test tests little
}

}  // namespace
}  // namespace cbt
