// The SMT-LIB2 scripts (core/encode/smtlib.cpp, `cbtreq encode`, POST /encode), read back by Z3:
// with the initial conditions c:Name@0 fixed to a state, the script is satisfiable exactly when
// the state is in R (the paper form) or in R_exec (the execution circuit), for every state of
// random trees; a script past max_bytes is refused, never cut short.
#include "core/core.hpp"
#include "tests/support.hpp"

namespace cbt::test {
namespace {

std::vector<bool> satisfying_states(const Model& m, std::string script) {
  // A Z3 context in use refuses to change :produce-unsat-cores, which a script run by a solver
  // of its own sets first; the assertions are what is read here.
  const std::string option = "(set-option :produce-unsat-cores true)\n";
  EXPECT_NE(script.find(option), std::string::npos);
  script.erase(script.find(option), option.size());
  z3::context ctx;
  z3::solver s(ctx);
  s.add(ctx.parse_string(script.c_str()));
  std::vector<bool> out(std::size_t(1) << m.conditions.size());
  for (std::uint64_t s0 = 0; s0 < out.size(); ++s0) {
    s.push();
    for (CondId c = 0; c < m.conditions.size(); ++c)
      s.add(ctx.bool_const(("c:" + m.conditions[c] + "@0").c_str()) == ctx.bool_val(bool((s0 >> c) & 1)));
    out[s0] = s.check() == z3::sat;
    s.pop();
  }
  return out;
}

std::string script_of(const Model& m, Semantics semantics) {
  const SmtlibResult r = encode_smtlib(m, 60'000, std::size_t(64) << 20, semantics);
  EXPECT_EQ(r.status, Status::solved) << r.message;
  return r.script;
}

TEST(Smtlib, ThePaperFormHoldsForExactlyTheStatesOfR) {
  for (std::uint32_t i = 0; i < 40; ++i) {
    const Model m = small_random_tree(7100, i, 12);
    EXPECT_EQ(satisfying_states(m, script_of(m, Semantics::plans)), simulate(m)) << "tree " << i;
  }
}

TEST(Smtlib, TheExecutionCircuitHoldsForExactlyTheStatesOfRExec) {
  for (std::uint32_t i = 0; i < 20; ++i) {
    const Model m = under_v3(larger_execution_tree(i));
    EXPECT_EQ(satisfying_states(m, script_of(m, Semantics::execution)), simulate_ticks(m)) << "tree " << i;
  }
}

// A tree whose runs are more than one tick is refused, never written as a circuit that does
// not follow them; the model with no node pausing is written.
TEST(Smtlib, TheCircuitIsRefusedForRunsOfSeveralTicks) {
  std::uint32_t refused = 0;
  for (std::uint32_t i = 0; i < 20; ++i) {
    const Model m = larger_execution_tree(i);
    const SmtlibResult r = encode_smtlib(m, 60'000, std::size_t(64) << 20, Semantics::execution);
    EXPECT_EQ(r.unmodelled, !one_tick_exact(m)) << "tree " << i;
    if (r.unmodelled) {
      ++refused;
      EXPECT_TRUE(r.script.empty());
      EXPECT_NE(r.message.find("one tick without RUNNING"), std::string::npos) << r.message;
    }
  }
  EXPECT_GT(refused, 0u);
}

TEST(Smtlib, AScriptPastMaxBytesIsRefusedWhole) {
  const Model m = under_v3(larger_execution_tree(5));
  for (Semantics semantics : {Semantics::plans, Semantics::execution}) {
    const SmtlibResult r = encode_smtlib(m, 60'000, 2'000, semantics);
    EXPECT_EQ(r.status, Status::too_large);
    EXPECT_TRUE(r.script.empty());
    EXPECT_NE(r.message.find("larger than 2000 bytes"), std::string::npos) << r.message;
  }
}

}  // namespace
}  // namespace cbt::test
