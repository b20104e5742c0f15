// The time-indexed encoding on its own: which variables each form declares, and what the
// transition system and the plans formula force, asked of Z3 directly.
#include <gtest/gtest.h>

#include <optional>
#include <string>

#include "core/core.hpp"
#include "core/encode/encoding.hpp"
#include "tests/support.hpp"

namespace cbt {
namespace {

using test::lit_named;
using test::model_of;

// sequence(Go, y?) with Go: pre x, post y; z is declared and untouched.
const char* kGoThenCheck = R"({"conditions": ["x", "y", "z"], "actions": {"Go": {"pre": ["x"], "post": ["y"]}},
  "tree": {"type": "sequence", "children": [{"type": "action", "action": "Go"},
                                            {"type": "condition", "condition": "y"}]}})";

std::vector<std::string> family_names(const Encoding& e) {
  std::vector<std::string> names;
  for (const Family& f : e.families()) names.push_back(f.name);
  return names;
}

z3::solver asserting(const Encoding& e) {
  z3::solver s = boolean_solver(e.ctx());
  for (const Family& f : e.families()) s.add(f.terms);
  return s;
}

TEST(Encoding, ThePaperFormHasEveryActionAndConditionAtEveryStep) {
  Model m = model_of(kGoThenCheck);
  z3::context ctx;
  Encoding e = encode_paper(ctx, m, true);
  const std::size_t actions = e.sched().actions.size();  // Go and (check y)
  ASSERT_EQ(actions, 2u);
  ASSERT_EQ(e.horizon(), 2u);
  EXPECT_EQ(e.num_variables(), actions * 2 + 3 * 3);
  EXPECT_TRUE(e.full_state());
  EXPECT_EQ(family_names(e), (std::vector<std::string>{"pre", "post", "frame_delete", "frame_add", "plans"}));
  for (const Family& f : e.families()) EXPECT_EQ(f.labels.size(), f.terms.size()) << f.name;
  EXPECT_GE(paper_size_estimate(m), e.num_variables());
}

TEST(Encoding, TheCompactFormGivesVariablesOnlyWhereSomethingCanHappen) {
  Model m = model_of(kGoThenCheck);
  z3::context ctx;
  Encoding e = encode_compact(ctx, m);
  const ActionId go = 0, check = e.sched().node_action[2];
  EXPECT_EQ(e.slots(0), (std::vector<ActionId>{go}));
  EXPECT_EQ(e.slots(1), (std::vector<ActionId>{check}));
  EXPECT_TRUE(e.action(check, 0).is_false());
  EXPECT_TRUE(e.action(go, 1).is_false());
  EXPECT_FALSE(e.full_state());
  // z and x are written by nobody: one variable from step 0 to the horizon; y changes at 1.
  EXPECT_TRUE(z3::eq(e.state(lit_named(m, "z").cond, 0), e.state(lit_named(m, "z").cond, 2)));
  EXPECT_TRUE(z3::eq(e.state(lit_named(m, "x").cond, 0), e.state(lit_named(m, "x").cond, 2)));
  EXPECT_FALSE(z3::eq(e.state(lit_named(m, "y").cond, 0), e.state(lit_named(m, "y").cond, 1)));
  EXPECT_LT(e.num_variables(), encode_paper(ctx, m, false).num_variables());
}

// Both forms force the same things: Go's precondition at step 0, its effect at step 1, and
// the frame axioms keep z.
TEST(Encoding, BothFormsForcePreconditionsEffectsAndFrames) {
  Model m = model_of(kGoThenCheck);
  const CondId x = lit_named(m, "x").cond, y = lit_named(m, "y").cond, z = lit_named(m, "z").cond;
  for (bool paper : {true, false}) {
    SCOPED_TRACE(paper ? "paper form" : "compact form");
    z3::context ctx;
    Encoding e = paper ? encode_paper(ctx, m, false) : encode_compact(ctx, m);
    z3::solver s = asserting(e);
    EXPECT_EQ(s.check(), z3::sat);
    z3::expr_vector no_x(ctx);
    no_x.push_back(!e.state(x, 0));
    EXPECT_EQ(s.check(no_x), z3::unsat);  // Go needs x
    z3::expr_vector no_y_after(ctx);
    no_y_after.push_back(!e.state(y, 1));
    EXPECT_EQ(s.check(no_y_after), z3::unsat);  // Go makes y
    z3::expr_vector z_changes(ctx);
    z_changes.push_back(e.state(z, 0) != e.state(z, 2));
    EXPECT_EQ(s.check(z_changes), z3::unsat);  // nothing writes z
    z3::expr_vector y_free_before(ctx);
    y_free_before.push_back(!e.state(y, 0));
    EXPECT_EQ(s.check(y_free_before), z3::sat);  // y need not hold before Go
  }
}

// In a fallback exactly one child's plan runs: with two alternatives that each need their
// own condition, the plans formula lets either one run and never both at one step.
TEST(Encoding, ThePlansFormulaRunsOneAlternativeOfAFallback) {
  Model m = model_of(R"({"actions": {"A": {"pre": ["a"]}, "B": {"pre": ["b"]}},
    "tree": {"type": "fallback", "children": [{"type": "action", "action": "A"}, {"type": "action", "action": "B"}]}})");
  for (bool paper : {true, false}) {
    SCOPED_TRACE(paper ? "paper form" : "compact form");
    z3::context ctx;
    Encoding e = paper ? encode_paper(ctx, m, false) : encode_compact(ctx, m);
    z3::solver s = asserting(e);
    z3::expr_vector both(ctx);
    both.push_back(e.action(0, 0));
    both.push_back(e.action(1, 0));
    EXPECT_EQ(s.check(both), z3::unsat);
    z3::expr_vector only_b(ctx);
    only_b.push_back(!e.state(lit_named(m, "a").cond, 0));
    EXPECT_EQ(s.check(only_b), z3::sat);
    EXPECT_TRUE(s.get_model().eval(e.action(1, 0)).is_true());
    z3::expr_vector neither(ctx);
    neither.push_back(!e.state(lit_named(m, "a").cond, 0));
    neither.push_back(!e.state(lit_named(m, "b").cond, 0));
    EXPECT_EQ(s.check(neither), z3::unsat);
  }
}

TEST(Encoding, AGoalIsItsOwnFamilyAtTheHorizon) {
  Model m = model_of(R"({"conditions": ["g"], "actions": {"A": {}}, "tree": {"type": "action", "action": "A"},
    "goal": ["g"]})");
  z3::context ctx;
  Encoding e = encode_paper(ctx, m, true);
  EXPECT_EQ(family_names(e).back(), "goal");
  z3::solver s = asserting(e);
  z3::expr_vector not_g(ctx);
  not_g.push_back(!e.state(lit_named(m, "g").cond, 0));
  EXPECT_EQ(s.check(not_g), z3::unsat);  // A does not make g, so g must hold from the start
}

// A condition nothing reads (declared only, or only written) cannot constrain R, so the solver
// engines never see it: the same R and the same encoding however many there are (issue 11: 13
// idle conditions took qe 28 s).
TEST(Encoding, TheSolverEnginesSeeOnlyConditionsSomethingReads) {
  auto document = [](std::size_t idle) {
    std::string conditions = R"("c0", "w")";
    for (std::size_t i = 1; i <= idle; ++i) conditions += ", \"c" + std::to_string(i) + "\"";
    return R"({"conditions": [)" + conditions + R"(], "actions": {"A0": {"pre": ["!c0"], "post": ["w"]}},
      "tree": {"type": "action", "action": "A0"}})";
  };
  std::optional<std::uint64_t> variables[2];
  for (const Engine engine : {Engine::qe, Engine::allsat})
    for (const std::size_t idle : {0, 64}) {
      const Model m = model_of(document(idle));
      Options o;
      o.engine = engine;
      o.summary_limit = 0;  // allsat by enumeration
      const Result r = solve(m, o);
      ASSERT_EQ(r.status, Status::solved);
      EXPECT_EQ(r.requirements.dnf, (std::vector<Cube>{{lit_named(m, "c0").negated()}})) << to_string(engine) << idle;
      auto& seen = variables[engine == Engine::qe];
      if (!seen) seen = r.stats.encoding_variables;
      EXPECT_EQ(r.stats.encoding_variables, *seen) << to_string(engine) << " with " << idle << " idle conditions";
    }
}

}  // namespace
}  // namespace cbt
