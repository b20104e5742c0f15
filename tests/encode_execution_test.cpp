// The execution circuit: its definitions give every initial state exactly one value of every
// intermediate variable, and the target's value is the tick's result.
#include <gtest/gtest.h>

#include "bench/generators.hpp"
#include "core/encode_execution.hpp"
#include "core/tick.hpp"
#include "tests/support.hpp"

namespace cbt {
namespace {

// A random tree of 12 nodes over 4 conditions, with decorators, and on odd seeds if_then_else,
// always_success and always_failure.
Model small_tree(std::uint32_t seed) {
  bench::RandomParams p;
  p.conditions = 4;
  p.actions = 4;
  p.nodes = 12;
  p.decorator_share = 0.3;
  p.btcpp_share = seed % 2 ? 0.3 : 0;
  return bench::random_tree(seed, p);
}

TEST(EncodeExecution, OnRandomTreesTheTargetIsTheTicksResultForEveryInitialState) {
  int differ = 0;
  for (std::uint32_t seed = 1; seed <= 60; ++seed) {
    Model m = small_tree(seed);
    ASSERT_TRUE(check(m, Semantics::execution).empty());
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

// What the allsat engine solves: the inlined target under an initial state simplifies to a
// constant, so it reads no intermediate variable, and that constant is the tick's result.
TEST(EncodeExecution, TheInlinedTargetReadsTheInitialStateAloneAndIsTheTicksResult) {
  int succeed = 0;
  for (std::uint32_t seed = 1; seed <= 60; ++seed) {
    Model m = small_tree(seed);
    z3::context ctx;
    ExecutionEncoding e = encode_execution(ctx, m);
    z3::expr inlined = inlined_target(e);
    for (std::uint64_t s0 = 0; s0 < 16; ++s0) {
      const std::vector<bool> state = test::state_of(s0, 4);
      z3::expr_vector values(ctx);
      for (CondId c = 0; c < 4; ++c) values.push_back(ctx.bool_val(state[c]));
      const z3::expr value = inlined.substitute(e.initial, values).simplify();
      ASSERT_TRUE(value.is_true() || value.is_false()) << seed << " state " << s0 << ": " << value;
      EXPECT_EQ(value.is_true(), tick_from(m, state).success) << seed << " state " << s0;
      succeed += value.is_true();
    }
  }
  EXPECT_GT(succeed, 60);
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

}  // namespace
}  // namespace cbt
