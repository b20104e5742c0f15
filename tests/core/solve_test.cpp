// Hand-worked trees. Each case states its reasoning; both engines must give the stated
// formula and DNF by each method (literals are rendered with their names, cubes sorted by size then by
// condition in declaration order).
#include "tests/support.hpp"

namespace cbt::test {
namespace {

struct Expected {
  std::string formula;
  std::vector<std::vector<std::string>> dnf;
  std::uint32_t horizon;
};

void expect_case(const std::string& json, const Expected& want) {
  api::Request req = parse_ok(json);
  if (req.model.nodes.empty()) return;
  for (const Method& method : every_method(req.options)) {
    Result res = solve(req.model, method.options);
    ASSERT_EQ(res.status, Status::solved) << res.message;
    EXPECT_EQ(to_string(res.stats.path), method.name);
    std::vector<std::vector<std::string>> dnf;
    for (const Cube& c : res.requirements.dnf) {
      dnf.emplace_back();
      for (Lit l : c) dnf.back().push_back(api::render_literal(l, req.model));
    }
    EXPECT_EQ(api::render_formula(res.requirements.formula, req.model), want.formula) << method.name;
    EXPECT_EQ(dnf, want.dnf) << method.name;
    EXPECT_EQ(res.horizon, want.horizon);
    // The truth table agrees with the simulator too.
    std::vector<bool> truth = simulate(req.model);
    for (std::uint64_t s = 0; s < truth.size(); ++s)
      EXPECT_EQ(evaluate(res.requirements.dnf, state_of(s, req.model.conditions.size())), truth[s]);
  }
}

// Section 4 of the paper: either the object is near (condition node) or PassObject brings it
// (which needs !ObjectNear); then UseObject needs ObjectNear (true on both paths) and
// ObjectFunctioning (untouched): R = (!ON & OF) | (ON & OF) = OF.
TEST(Cases, PaperExample) {
  expect_case(R"({
    "conditions": ["ObjectNear", "ObjectFunctioning"],
    "actions": {
      "PassObject": {"pre": ["!ObjectNear"], "post": ["ObjectNear"]},
      "UseObject":  {"pre": ["ObjectNear", "ObjectFunctioning"], "post": []}},
    "tree": {"type": "sequence", "children": [
      {"type": "fallback", "children": [
        {"type": "condition", "condition": "ObjectNear"},
        {"type": "action", "action": "PassObject"}]},
      {"type": "action", "action": "UseObject"}]}})",
              {"ObjectFunctioning", {{"ObjectFunctioning"}}, 2});
}

// A fallback between Door and !Door: one of the two checks passes in every state. R = true.
TEST(Cases, ValidRequirements) {
  expect_case(R"({"tree": {"type": "fallback", "children": [
      {"type": "condition", "condition": "Door"},
      {"type": "condition", "condition": "!Door"}]}})",
              {"true", {{}}, 1});
}

// Door then !Door with nothing in between that could change it: no state passes. R = false.
TEST(Cases, UnsatisfiableRequirements) {
  expect_case(R"({"tree": {"type": "sequence", "children": [
      {"type": "condition", "condition": "Door"},
      {"type": "condition", "condition": "!Door"}]}})",
              {"false", {}, 2});
}

// Open needs the door closed and opens it: R = !Open.
TEST(Cases, NegativePrecondition) {
  expect_case(R"({"actions": {"Open": {"pre": ["!Open"], "post": ["Open"]}},
      "tree": {"type": "action", "action": "Open"}})",
              {"!Open", {{"!Open"}}, 1});
}

// A negated condition node checks that Door is false, then Enter needs Light: R = Light & !Door
// (conditions are numbered as they appear: declared, then actions, tree, goal).
TEST(Cases, NegatedConditionNode) {
  expect_case(R"({"actions": {"Enter": {"pre": ["Light"], "post": ["Inside"]}},
      "tree": {"type": "sequence", "children": [
        {"type": "condition", "condition": "!Door"},
        {"type": "action", "action": "Enter"}]}})",
              {"Light & !Door", {{"Light", "!Door"}}, 2});
}

// Parallel children run in one step, so all their preconditions are read before any effect:
// Charge makes Full, but Drive, in the same step, still needs Full at time 0. Then the check
// of Moved at step 1 sees Drive's effect. R = Plugged & Full.
TEST(Cases, ParallelReadsBeforeWriting) {
  expect_case(R"({"actions": {
        "Charge": {"pre": ["Plugged"], "post": ["Full"]},
        "Drive":  {"pre": ["Full"], "post": ["Moved"]}},
      "tree": {"type": "sequence", "children": [
        {"type": "parallel", "children": [
          {"type": "action", "action": "Charge"},
          {"type": "action", "action": "Drive"}]},
        {"type": "condition", "condition": "Moved"}]}})",
              {"Plugged & Full", {{"Plugged", "Full"}}, 2});
}

// A parallel with a condition child: the check and the action share the step. R = Armed & Key.
TEST(Cases, ParallelWithConditionChild) {
  expect_case(R"({"actions": {"Fire": {"pre": ["Armed"], "post": ["!Armed"]}},
      "tree": {"type": "parallel", "children": [
        {"type": "condition", "condition": "Key"},
        {"type": "action", "action": "Fire"}]}})",
              {"Armed & Key", {{"Armed", "Key"}}, 1});
}

// Fallback children of lengths 1 and 2: the check of Done is padded with one NoOp, so both
// branches end at step 2, where the final check of Done runs (a sequence child starts after
// the whole length of the ones before it). Branch 1: Done. Branch 2: Fetch needs !Have, Use
// then needs Have (made by Fetch) and makes Done. R = Done | !Have.
TEST(Cases, FallbackChildrenOfDifferentLengths) {
  expect_case(R"({"actions": {
        "Fetch": {"pre": ["!Have"], "post": ["Have"]},
        "Use":   {"pre": ["Have"], "post": ["Done"]}},
      "tree": {"type": "sequence", "children": [
        {"type": "fallback", "children": [
          {"type": "condition", "condition": "Done"},
          {"type": "sequence", "children": [
            {"type": "action", "action": "Fetch"},
            {"type": "action", "action": "Use"}]}]},
        {"type": "condition", "condition": "Done"}]}})",
              {"!Have | Done", {{"!Have"}, {"Done"}}, 3});
}

// One action used twice: Latch needs !Locked and locks, so the second Latch finds Locked and
// fails in every state. R = false.
TEST(Cases, ActionUsedTwiceFails) {
  expect_case(R"({"actions": {"Latch": {"pre": ["!Locked"], "post": ["Locked"]}},
      "tree": {"type": "sequence", "children": [
        {"type": "action", "action": "Latch"},
        {"type": "action", "action": "Latch"}]}})",
              {"false", {}, 2});
}

// One action used twice without preconditions, then a check of its effect: R = true.
TEST(Cases, ActionUsedTwiceSucceeds) {
  expect_case(R"({"actions": {"Push": {"post": ["Moved"]}},
      "tree": {"type": "sequence", "children": [
        {"type": "action", "action": "Push"},
        {"type": "action", "action": "Push"},
        {"type": "condition", "condition": "Moved"}]}})",
              {"true", {{}}, 3});
}

// Declared conditions that nothing reads stay in "conditions" and out of R: R = X.
TEST(Cases, UnusedDeclaredConditions) {
  std::string json = R"({"conditions": ["X", "Y", "Z"],
      "actions": {"Go": {"pre": ["X"]}, "Unused": {"pre": ["W"]}},
      "tree": {"type": "action", "action": "Go"}})";
  expect_case(json, {"X", {{"X"}}, 1});
  EXPECT_EQ(parse_ok(json).model.conditions, (std::vector<std::string>{"X", "Y", "Z", "W"}));
}

// Frame axioms: what an action does not touch keeps its value. Clear makes !A, so the check of
// A after it fails: R = false; but B, untouched, passes exactly when it held at time 0.
TEST(Cases, FrameAxiomsKeepUntouchedConditions) {
  expect_case(R"({"actions": {"Clear": {"post": ["!A"]}},
      "tree": {"type": "sequence", "children": [
        {"type": "condition", "condition": "A"},
        {"type": "action", "action": "Clear"},
        {"type": "condition", "condition": "A"}]}})",
              {"false", {}, 3});
  expect_case(R"({"actions": {"Clear": {"post": ["!A"]}},
      "tree": {"type": "sequence", "children": [
        {"type": "action", "action": "Clear"},
        {"type": "condition", "condition": "B"}]}})",
              {"B", {{"B"}}, 2});
}

// A goal is read in the final state: Open makes Open, so goal Open always holds after it
// (R = true) and goal !Open never does (R = false); goal B is untouched, so it joins R.
TEST(Cases, Goal) {
  const std::string tree = R"("actions": {"Open": {"post": ["Open"]}}, "tree": {"type": "action", "action": "Open"})";
  expect_case("{" + tree + R"(, "goal": ["Open"]})", {"true", {{}}, 1});
  expect_case("{" + tree + R"(, "goal": ["!Open"]})", {"false", {}, 1});
  expect_case("{" + tree + R"(, "goal": ["B"]})", {"B", {{"B"}}, 1});
}

// The plans give cubes a and !a & b; the minimizer expands !a & b to the prime b: R = a | b.
TEST(Cases, PrimeExpansion) {
  expect_case(R"({"tree": {"type": "fallback", "children": [
      {"type": "condition", "condition": "a"},
      {"type": "sequence", "children": [
        {"type": "condition", "condition": "!a"},
        {"type": "condition", "condition": "b"}]}]}})",
              {"a | b", {{"a"}, {"b"}}, 2});
}

// (a | b) & (c | d): four prime cubes, and the formula factors the most frequent literal.
TEST(Cases, TwoFallbacksInSequence) {
  expect_case(R"({"tree": {"type": "sequence", "children": [
      {"type": "fallback", "children": [
        {"type": "condition", "condition": "a"}, {"type": "condition", "condition": "b"}]},
      {"type": "fallback", "children": [
        {"type": "condition", "condition": "c"}, {"type": "condition", "condition": "d"}]}]}})",
              {"(a | b) & (c | d)", {{"a", "c"}, {"a", "d"}, {"b", "c"}, {"b", "d"}}, 2});
}

// Three alternatives, one of which repairs its own precondition: Heat needs !Warm and makes
// Warm; the check of Warm follows. R = true (either Warm already, or Heat makes it).
TEST(Cases, RepairingFallback) {
  expect_case(R"({"actions": {"Heat": {"pre": ["!Warm"], "post": ["Warm"]}},
      "tree": {"type": "sequence", "children": [
        {"type": "fallback", "children": [
          {"type": "condition", "condition": "Warm"},
          {"type": "action", "action": "Heat"}]},
        {"type": "condition", "condition": "Warm"}]}})",
              {"true", {{}}, 2});
}

}  // namespace
}  // namespace cbt::test

namespace cbt::test {
namespace {

// A workspace reused across solves gives the same answers, across its periodic renewal and
// right after a solve that its watchdog interrupted (the interrupted context is replaced).
TEST(Workspace, ReusedAcrossSolvesAndAfterATimeout) {
  Workspace ws;
  api::Request paper = parse_ok(R"({
    "actions": {"PassObject": {"pre": ["!ObjectNear"], "post": ["ObjectNear"]},
                "UseObject": {"pre": ["ObjectNear", "ObjectFunctioning"]}},
    "tree": {"type": "sequence", "children": [
      {"type": "fallback", "children": [{"type": "condition", "condition": "ObjectNear"},
                                        {"type": "action", "action": "PassObject"}]},
      {"type": "action", "action": "UseObject"}]}})");
  for (unsigned i = 0; i < kRenewAfter + 10; ++i) {
    Result r = solve(paper.model, paper.options, ws);
    ASSERT_EQ(r.status, Status::solved);
    EXPECT_EQ(api::render_formula(r.requirements.formula, paper.model), "ObjectFunctioning");
  }
  api::Request slow = parse_ok(fallback_chain_document(16, R"({"timeout_ms": 30, "max_cubes": 100000})"));
  EXPECT_EQ(solve(slow.model, slow.options, ws).status, Status::timeout);
  Result after = solve(paper.model, paper.options, ws);
  ASSERT_EQ(after.status, Status::solved);
  EXPECT_EQ(api::render_formula(after.requirements.formula, paper.model), "ObjectFunctioning");
}

}  // namespace
}  // namespace cbt::test
