// BehaviorTree.CPP's scripts (api/btcpp_script.hpp) and what the XML reader writes for them:
// the parser's precedence and errors, keys through subtrees, and the answers of trees that use
// Script, ScriptCondition, Precondition and the scripting attributes. That each mapping runs as
// BehaviorTree.CPP runs it is tests/conformance/'s (Conformance.ScriptsRunAsInBehaviorTreeCpp).
#include <gtest/gtest.h>

#include <string>

#include "api/btcpp_script.hpp"
#include "api/btcpp_xml.hpp"
#include "api/response.hpp"
#include "core/core.hpp"
#include "tests/support.hpp"

namespace cbt {
namespace {

using api::script::Term;

// A term in words: keys, 1/0, !t, (a & b), (a | b), (a = b).
std::string term_text(const Term& t) {
  switch (t.op) {
    case Term::Op::key: return t.key;
    case Term::Op::constant: return t.value ? "true" : "false";
    case Term::Op::integer: return std::to_string(t.number);
    case Term::Op::negation: return "!" + term_text(t.args[0]);
    default: {
      const char* op = t.op == Term::Op::conjunction ? " & " : t.op == Term::Op::disjunction ? " | " : " = ";
      std::string out = "(";
      for (std::size_t i = 0; i < t.args.size(); ++i) out += (i ? op : "") + term_text(t.args[i]);
      return out + ")";
    }
  }
}

const api::script::Enums kEnums{{{"RED", 0}, {"BLUE", 2}}, {{0, "RED"}, {2, "BLUE"}}};

std::string read_condition(const std::string& code) {
  const api::script::Condition c = api::script::parse_condition(code, kEnums);
  if (c.error) return "error at " + std::to_string(c.error->offset) + ": " + c.error->message;
  return term_text(c.term);
}

TEST(Scripts, TheParserBindsAsBehaviorTreeCpps) {
  EXPECT_EQ(read_condition("a || b && c"), "(a | (b & c))");
  EXPECT_EQ(read_condition("(a || b) && !c"), "((a | b) & !c)");
  EXPECT_EQ(read_condition("!a == b"), "(!a = b)");                  // ! binds tighter than ==
  EXPECT_EQ(read_condition("a == b != c"), "((a = b) & !(b = c))");  // a chain: each pair
  EXPECT_EQ(read_condition("a && b && c || d"), "((a & b & c) | d)");
  EXPECT_EQ(read_condition("door == true"), "(door = true)");
  EXPECT_EQ(read_condition("A == 1 && color != BLUE && B == -0x10"), "((A = 1) & !(color = 2) & (B = -16))");
  EXPECT_EQ(read_condition("@battery_ok"), "@battery_ok");
  EXPECT_EQ(read_condition("a; b"), "b");  // a condition is its last statement
  EXPECT_EQ(read_condition("  ( ( a ) ) "), "a");
}

TEST(Scripts, WhatTheLanguageLacksIsAnErrorAtItsByte) {
  EXPECT_EQ(read_condition("battery + 1"),
            "error at 8: `+` is arithmetic, which cbtreq does not model (a key is true or false, or one of the "
            "integers the tree names)");
  EXPECT_EQ(read_condition("a > b").substr(0, 30), "error at 2: `>` compares by or");
  EXPECT_EQ(read_condition("a ? b : c").substr(0, 38), "error at 2: `?` is the ternary operato");
  EXPECT_EQ(read_condition("a & b").substr(0, 36), "error at 2: `&` is a bitwise operato");
  EXPECT_EQ(read_condition("speed == 1.5").substr(0, 43), "error at 9: the number 1.5 (not an integer)");
  EXPECT_EQ(read_condition("A == 99999999999999999999"), "error at 5: the number 99999999999999999999 is out of range");
  EXPECT_EQ(read_condition("-a").substr(0, 28), "error at 1: `-` is arithmeti");
  EXPECT_EQ(read_condition("!1").substr(0, 28), "error at 0: `!` of a number,");
  EXPECT_EQ(read_condition("color == 'red'").substr(0, 30), "error at 9: the string 'red', ");
  EXPECT_EQ(read_condition("a && (b"), "error at 7: expected `)`");
  EXPECT_EQ(read_condition("a &&"), "error at 4: the script ends where an operand is expected");
  EXPECT_EQ(read_condition(""), "error at 0: the script is empty");
  EXPECT_EQ(read_condition("; a"), "error at 0: `;` where an operand is expected");
  EXPECT_EQ(read_condition("a # b"), "error at 2: `#` is no part of BehaviorTree.CPP's scripts");
  EXPECT_EQ(read_condition("x := true; x").substr(0, 30), "error at 0: `x` is assigned in");
  EXPECT_EQ(read_condition(std::string(70, '(') + "a" + std::string(70, ')')).substr(0, 48),
            "error at 64: the expression is nested more than ");
}

TEST(Scripts, EffectsAreConstantsAssignedInOrder) {
  const api::script::Effects e = api::script::parse_effects("a := true; b = false c := !true;; n := BLUE", kEnums);
  ASSERT_FALSE(e.error);
  ASSERT_EQ(e.assignments.size(), 4u);
  EXPECT_FALSE(e.assignments[2].value);  // !true
  EXPECT_EQ(e.assignments[3].number, 2);
  const api::script::Effects copy = api::script::parse_effects("a := b && !c", kEnums);
  ASSERT_FALSE(copy.error);
  ASSERT_TRUE(copy.assignments.at(0).expression);
  EXPECT_EQ(term_text(*copy.assignments[0].expression), "(b & !c)");
  EXPECT_EQ(api::script::parse_effects("a += 1", kEnums).error->message,
            "`+=` is a compound assignment, which cbtreq does not model (a key is true or false, or one of the "
            "integers the tree names)");
  EXPECT_EQ(api::script::parse_effects("a := b := true", kEnums).error->message, "a chain of assignments");
  EXPECT_EQ(api::script::parse_effects("!a := true", kEnums).error->message, "the left of `:=` must be a key");
  EXPECT_EQ(api::script::parse_effects("a := true; a = false", kEnums).assignments.size(), 2u);
}

api::Parsed read_tree(const std::string& tree, const std::string& models = "", const std::string& semantics = "") {
  nlohmann::ordered_json doc = {{"btcpp_xml", R"(<root BTCPP_format="4" main_tree_to_execute="Main">)" + tree +
                                                  "<TreeNodesModel>" + models + "</TreeNodesModel></root>"}};
  if (!semantics.empty()) doc["options"] = {{"semantics", semantics}};
  return api::parse_request(doc.dump(), {});
}

std::string answer_of(const api::Parsed& p) {
  if (!p.request) return api::to_body(p.problem);
  Options o = p.request->options;
  o.timeout_ms = test::kTestBudget.count();
  const Result r = solve(p.request->model, o);
  EXPECT_EQ(r.status, Status::solved);
  return api::render_formula(r.requirements.formula, p.request->model);
}

// The errors as "line: detail".
std::vector<std::string> lines_of(const api::Parsed& p) {
  std::vector<std::string> out;
  for (const api::ProblemError& e : p.problem.errors)
    out.push_back((e.place ? std::to_string(e.place->line) : "?") + ": " + e.detail);
  return out;
}

constexpr const char* kDoorModel = R"(<Action ID="Open" pre="!door_open" post="door_open"/>
  <Action ID="Enter" pre="door_open" post="inside"/><SubTree ID="Main" goal="inside"/>)";

TEST(Scripts, ScriptIsAnActionAndScriptConditionItsConditions) {
  const api::Parsed p = read_tree(R"(<BehaviorTree ID="Main"><Sequence>
      <ScriptCondition code="battery_ok &amp;&amp; !stuck"/>
      <Script code="armed := false"/>
      <Fallback><ScriptCondition code="door_open == true"/><Open/></Fallback>
      <Enter _failureIf="armed"/>
    </Sequence></BehaviorTree>)",
                                  kDoorModel);
  ASSERT_TRUE(p.request) << api::to_body(p.problem);
  EXPECT_EQ(answer_of(p), "battery_ok & !stuck");
  const std::vector<Action>& actions = p.request->model.actions;
  const auto script =
      std::find_if(actions.begin(), actions.end(), [](const Action& a) { return a.name == "Script_L3"; });
  ASSERT_NE(script, actions.end());
  EXPECT_TRUE(script->pre.empty());
  ASSERT_EQ(script->post.size(), 1u);
  EXPECT_FALSE(script->post[0].positive);
  EXPECT_EQ(p.request->model_places.at("/actions/Script_L3").line, 3);
}

TEST(Scripts, TheAttributesKeepBehaviorTreeCppsOrder) {
  // _failureIf is checked before _successIf; a pre-condition's Failure runs _onFailure and _post.
  EXPECT_EQ(answer_of(read_tree(R"(<BehaviorTree ID="Main"><Sequence>
      <AlwaysFailure _failureIf="a" _successIf="b" _onFailure="x := true" _onSuccess="y := true" _post="z := true"/>
    </Sequence></BehaviorTree>)",
                                R"(<SubTree ID="Main" goal="y z !x"/>)")),
            "!x & !a & b");
  EXPECT_EQ(answer_of(read_tree(R"(<BehaviorTree ID="Main"><Fallback>
      <AlwaysSuccess _failureIf="a" _onFailure="x := true" _post="z := true"/><AlwaysFailure/>
    </Fallback></BehaviorTree>)",
                                R"(<SubTree ID="Main" goal="x z"/>)")),
            "x & !a");  // when _failureIf holds, the Fallback goes on to AlwaysFailure
  EXPECT_EQ(answer_of(read_tree(R"(<BehaviorTree ID="Main"><Fallback>
      <AlwaysSuccess _failureIf="a" _onFailure="x := true" _post="z := true"/><AlwaysSuccess/>
    </Fallback></BehaviorTree>)",
                                R"(<SubTree ID="Main" goal="x z"/>)")),
            "x | a");
}

TEST(Scripts, ASkippedChildIsPassedOverAsItsParentDoes) {
  // Under a Sequence a skipped child is a success that changed nothing; under a Fallback a
  // failure; at the root no success.
  const std::string model = std::string(kDoorModel);
  EXPECT_EQ(answer_of(read_tree(R"(<BehaviorTree ID="Main"><Sequence>
      <Open _skipIf="door_open"/><Enter/></Sequence></BehaviorTree>)",
                                model)),
            "true");
  EXPECT_EQ(answer_of(read_tree(R"(<BehaviorTree ID="Main"><Fallback>
      <Enter _skipIf="door_open"/><Sequence><Open/><Enter/></Sequence></Fallback></BehaviorTree>)",
                                model)),
            "!door_open");
  EXPECT_EQ(answer_of(read_tree(R"(<BehaviorTree ID="Main"><Enter _while="!door_open"/></BehaviorTree>)", model)),
            "false");
  EXPECT_EQ(answer_of(read_tree(R"(<BehaviorTree ID="Main"><Sequence><Precondition if="!door_open" else="SKIPPED">
      <Open/></Precondition><Enter/></Sequence></BehaviorTree>)",
                                model)),
            "true");
  EXPECT_EQ(answer_of(read_tree(R"(<BehaviorTree ID="Main"><Sequence><Precondition if="door_open" else="SUCCESS">
      <Enter/></Precondition></Sequence></BehaviorTree>)",
                                R"(<Action ID="Enter" pre="door_open" post="inside"/>)")),
            "true");
}

TEST(Scripts, KeysCrossSubtreesByTheirRemapping) {
  const std::string models = R"(<Condition ID="IsInside" literal="inside"/>)";
  const auto tree = [](const std::string& call, const std::string& key) {
    return R"(<BehaviorTree ID="Main"><Sequence>)" + call + R"(<IsInside/></Sequence></BehaviorTree>
      <BehaviorTree ID="Go"><Script code=")" +
           key + R"( := true"/></BehaviorTree>)";
  };
  EXPECT_EQ(answer_of(read_tree(tree(R"(<SubTree ID="Go" here="{inside}"/>)", "here"), models)), "true");
  EXPECT_EQ(answer_of(read_tree(tree(R"(<SubTree ID="Go" inside="{=}"/>)", "inside"), models)), "true");
  EXPECT_EQ(answer_of(read_tree(tree(R"(<SubTree ID="Go" _autoremap="true"/>)", "inside"), models)), "true");
  EXPECT_EQ(answer_of(read_tree(tree(R"(<SubTree ID="Go"/>)", "@inside"), models)), "true");
  const api::Parsed local = read_tree(tree(R"(<SubTree ID="Go"/>)", "inside"), models);
  ASSERT_FALSE(local.request);
  EXPECT_EQ(lines_of(local),
            std::vector<std::string>{"2: code: the key 'inside' is local to the blackboard of the <SubTree> at line 1, "
                                     "column 86: remap it there (inside=\"{inside}\", or _autoremap=\"true\")"});
  const api::Parsed constant = read_tree(tree(R"(<SubTree ID="Go" inside="true"/>)", "inside"), models);
  ASSERT_FALSE(constant.request);
  EXPECT_NE(lines_of(constant)[0].find("is set to the constant \"true\" by the <SubTree>"), std::string::npos);
}

TEST(Scripts, AnAssignedExpressionIsReadWhereTheScriptStands) {
  // ready := door_open && !armed reads the state the statements before it left.
  const api::Parsed p = read_tree(R"xml(<BehaviorTree ID="Main"><Sequence>
      <Script code="armed := false; ready := door_open &amp;&amp; !armed; door_open := false"/>
      <ScriptCondition code="ready"/>
      <AlwaysSuccess _post="copy := ready || (level == 2)"/>
    </Sequence></BehaviorTree>)xml",
                                  R"(<SubTree ID="Main" goal="copy"/>)");
  ASSERT_TRUE(p.request) << api::to_body(p.problem);
  EXPECT_EQ(answer_of(p), "door_open");
}

TEST(Scripts, AKeyComparedWithIntegersIsAFiniteDomain) {
  // color holds RED, GREEN or BLUE (the values the tree names; declared enums), one condition
  // each and an assumption that exactly one holds; a Script sets one and unsets the others.
  const api::Parsed p = read_tree(R"(<BehaviorTree ID="Main"><Sequence>
      <Fallback><ScriptCondition code="color != BLUE"/><Script code="color := GREEN"/></Fallback>
      <Precondition if="color == GREEN || color == RED"><Enter/></Precondition>
      <ScriptCondition code="level == 2"/>
      <Script code="level := -1"/>
    </Sequence></BehaviorTree>)",
                                  R"(<Action ID="Enter" pre="" post="inside"/>
      <SubTree ID="Main" goal="inside" enums="RED=0 GREEN=1 BLUE=2"/>)");
  ASSERT_TRUE(p.request) << api::to_body(p.problem);
  EXPECT_EQ(answer_of(p), "level_is_2");
  EXPECT_EQ(p.request->model.assume.size(), 6u);  // color: 3 pairs and a clause of all; level: 1 and 1
  const std::vector<Action>& actions = p.request->model.actions;
  const auto script =
      std::find_if(actions.begin(), actions.end(), [](const Action& a) { return a.name == "Script_L2"; });
  ASSERT_NE(script, actions.end());
  std::string post;
  for (Lit l : script->post) post += (l.positive ? " " : " !") + p.request->model.conditions[l.cond];
  EXPECT_EQ(post, " !color_is_RED color_is_GREEN !color_is_BLUE");
}

TEST(Scripts, ADomainHoldsAtMost64Values) {
  const auto compared = [](int values) {
    std::string code = "A == 0";
    for (int v = 1; v < values; ++v) code += " || A == " + std::to_string(v);
    return read_tree(R"(<BehaviorTree ID="Main"><ScriptCondition code=")" + code + R"("/></BehaviorTree>)");
  };
  EXPECT_TRUE(compared(64).request);
  const api::Parsed over = compared(65);
  ASSERT_FALSE(over.request);
  EXPECT_EQ(lines_of(over),
            std::vector<std::string>{"1: the key 'A' is compared with or assigned more than 64 integers"});
}

TEST(Scripts, ANumberIsNoTruthValue) {
  const api::Parsed p = read_tree(R"(<BehaviorTree ID="Main"><Sequence>
      <ScriptCondition code="A == 1"/>
      <ScriptCondition code="A"/>
      <Script code="A := true"/>
      <ScriptCondition code="(A == 1) == 1"/>
    </Sequence></BehaviorTree>)");
  ASSERT_FALSE(p.request);
  const std::vector<std::string> errors = lines_of(p);
  ASSERT_EQ(errors.size(), 3u) << api::to_body(p.problem);
  EXPECT_EQ(errors[0],
            "3: code=\"A\": the key 'A' holds a number (it is compared with or assigned one) and is used "
            "as a truth value");
  EXPECT_EQ(errors[1], "4: code=\"A := true\": assigns a truth value to the key 'A', which holds numbers elsewhere");
  EXPECT_EQ(errors[2], "5: code=\"(A == 1) == 1\": a number is compared with a truth value");
  // A key of a finite domain that is a condition of the model too is refused once the tree is read.
  const api::Parsed both = read_tree(R"(<BehaviorTree ID="Main"><Sequence>
      <Condition ID="IsB"/>
      <Script code="B := 3"/>
    </Sequence></BehaviorTree>)",
                                     R"(<Condition ID="IsB" literal="B"/>)");
  ASSERT_FALSE(both.request);
  EXPECT_EQ(lines_of(both), std::vector<std::string>{"3: the key 'B' meets a number here (compared with or assigned "
                                                     "an integer) and is a truth value elsewhere (a condition of the "
                                                     "tree or of a model): a key holds either"});
}

TEST(Scripts, WhatIsNotModelledIsRefusedAtItsLine) {
  const api::Parsed p = read_tree(R"(<BehaviorTree ID="Main"><Sequence>
      <Inverter><AlwaysSuccess _skipIf="a"/></Inverter>
      <Sequence><AlwaysSuccess _skipIf="a"/><AlwaysSuccess _while="b"/></Sequence>
      <AlwaysSuccess _while="c"/>
      <Repeat num_cycles="2" _while="c"><AlwaysSuccess/></Repeat>
      <AlwaysSuccess _onHalted="c := true"/>
      <Precondition if="a" else="RUNNING"><AlwaysSuccess/></Precondition>
      <IfThenElse><AlwaysSuccess _successIf="a"/><AlwaysSuccess/></IfThenElse>
      <ScriptCondition/>
    </Sequence></BehaviorTree>)");
  ASSERT_FALSE(p.request);
  const std::vector<std::string> errors = lines_of(p);
  ASSERT_EQ(errors.size(), 7u) << api::to_body(p.problem);
  EXPECT_EQ(errors[0].substr(0, 40), "2: a node that may be skipped (_skipIf, ");
  EXPECT_EQ(errors[1].substr(0, 46), "3: every child of this node may be skipped (_s");
  EXPECT_EQ(errors[2].substr(0, 47), "5: _while on Repeat, which may return RUNNING: ");
  EXPECT_EQ(errors[3].substr(0, 15), "6: _onHalted ru");
  EXPECT_EQ(errors[4], "7: else=\"RUNNING\": cbtreq models FAILURE, SUCCESS and SKIPPED");
  EXPECT_EQ(errors[5].substr(0, 56), "8: a pre-condition (_failureIf, _successIf, _skipIf, _wh");
  EXPECT_EQ(errors[6], "9: ScriptCondition needs code");
}

TEST(Scripts, TheScriptsOfAnElementAreNamedWhenTheSemanticsRefusesThem) {
  const api::Parsed p = read_tree(R"(<BehaviorTree ID="Main"><Sequence>
      <Open _onFailure="x := true"/><Enter/></Sequence></BehaviorTree>)",
                                  kDoorModel, "plans");
  ASSERT_FALSE(p.request);
  ASSERT_EQ(lines_of(p).size(), 1u) << api::to_body(p.problem);
  EXPECT_NE(lines_of(p).at(0).find("2: the _onFailure/_post script here is written with AlwaysSuccess or "
                                   "AlwaysFailure: an always_failure needs"),
            std::string::npos)
      << api::to_body(p.problem);
}

}  // namespace
}  // namespace cbt
