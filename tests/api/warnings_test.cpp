// The document's warnings (api/request.hpp, Warning; docs/input-format.md, "Warnings"): a name
// used but not declared, names that differ only in case or '_', with the name most likely
// meant (api/suggest.hpp); options.strict refusing them; every answer carrying them.
#include <gtest/gtest.h>

#include "api/option_table.hpp"
#include "api/response.hpp"
#include "api/suggest.hpp"
#include "server/handlers.hpp"
#include "tests/support.hpp"

namespace cbt::test {
namespace {

// code, pointer, suggestion of each warning
std::vector<std::vector<std::string>> warnings_of(const api::Request& r) {
  std::vector<std::vector<std::string>> out;
  for (const api::Warning& w : r.warnings) out.push_back({w.code, w.pointer, w.suggestion});
  return out;
}

TEST(Suggest, TheNearestNameWithinTheEditsItsLengthAllows) {
  const std::vector<std::string_view> known = {"ObjectNear", "ObjectFunctioning", "HasKey", "Open", "A"};
  EXPECT_EQ(api::nearest_name("ObjectNeer", known), "ObjectNear");  // a substitution
  EXPECT_EQ(api::nearest_name("ObejctNear", known), "ObjectNear");  // two neighbours swapped
  EXPECT_EQ(api::nearest_name("ObjctNar", known), "ObjectNear");    // two deletions
  EXPECT_EQ(api::nearest_name("ObjNar", known), "");                // four edits
  EXPECT_EQ(api::nearest_name("has_key", known), "HasKey");         // case and '_'
  EXPECT_EQ(api::nearest_name("HASKEY", known), "HasKey");
  EXPECT_EQ(api::nearest_name("Opne", known), "Open");    // 4 characters: 1 edit
  EXPECT_EQ(api::nearest_name("Opxx", known), "");        // ... not 2
  EXPECT_EQ(api::nearest_name("B", known), "");           // none for 3 characters or fewer
  EXPECT_EQ(api::nearest_name("a", known), "A");          // but case still
  EXPECT_EQ(api::nearest_name("ObjectNear", known), "");  // itself is no suggestion
  EXPECT_EQ(api::folded("Has_Key"), "haskey");
}

const char* kTypo = R"({"conditions": ["ObjectNear", "ObjectFunctioning", "HasKey"],
  "actions": {"Pass": {"pre": ["!ObjectNeer"], "post": ["ObjectNear"]},
              "Use": {"pre": ["ObjectFunctioning", "ObjectNear", "has_key"]}},
  "tree": {"type": "sequence", "children": [
    {"type": "fallback", "children": [{"type": "condition", "condition": "ObjectNear"},
                                      {"type": "action", "action": "Pass"}]},
    {"type": "action", "action": "Use"}]},
  "goal": ["Dne"])";

TEST(Warnings, ANameUsedButNotDeclaredIsAWarningAtItsFirstUseWithTheNameMeant) {
  const api::Request r = parse_ok(std::string(kTypo) + "}");
  EXPECT_EQ(warnings_of(r),
            (std::vector<std::vector<std::string>>{{"undeclared-condition", "/actions/Pass/pre/0", "ObjectNear"},
                                                   {"undeclared-condition", "/actions/Use/pre/2", "HasKey"},
                                                   {"undeclared-condition", "/goal/0", ""}}));
  EXPECT_EQ(r.warnings[0].detail,
            "condition 'ObjectNeer' is not declared in \"conditions\" (did you mean 'ObjectNear'?)");
  EXPECT_EQ(r.warnings[2].detail, "condition 'Dne' is not declared in \"conditions\"");
  // the answer is still given, with the typo as a condition of its own
  EXPECT_EQ(r.model.conditions.size(), 6u);
  // the same document with its sections in another order: the same warnings at the same uses
  const api::Request reordered = parse_ok(R"({"goal": ["Dne"], "tree": {"type": "sequence", "children": [
    {"type": "fallback", "children": [{"type": "condition", "condition": "ObjectNear"},
                                      {"type": "action", "action": "Pass"}]},
    {"type": "action", "action": "Use"}]},
    "actions": {"Pass": {"pre": ["!ObjectNeer"], "post": ["ObjectNear"]},
                "Use": {"pre": ["ObjectFunctioning", "ObjectNear", "has_key"]}},
    "conditions": ["ObjectNear", "ObjectFunctioning", "HasKey"]})");
  EXPECT_EQ(warnings_of(reordered), warnings_of(r));
  EXPECT_EQ(api::canonical_form(reordered), api::canonical_form(r));
  // without a declaration nothing is undeclared
  EXPECT_TRUE(parse_ok(R"({"actions": {"Pass": {"pre": ["!ObjectNeer"]}},
    "tree": {"type": "action", "action": "Pass"}})")
                  .warnings.empty());
}

TEST(Warnings, NamesThatDifferOnlyInCaseOrUnderscoreAreAWarning) {
  const api::Request r = parse_ok(R"({"actions": {"Grab": {"pre": ["HasKey"]}, "grab": {"pre": ["has_key"]},
    "Open": {}}, "tree": {"type": "sequence", "children": [{"type": "action", "action": "Grab"},
    {"type": "action", "action": "grab"}, {"type": "action", "action": "Open"}]}})");
  EXPECT_EQ(warnings_of(r), (std::vector<std::vector<std::string>>{{"similar-names", "/actions/grab/pre/0", "HasKey"},
                                                                   {"similar-names", "/actions/grab", "Grab"}}));
  EXPECT_EQ(r.warnings[0].detail, "conditions 'has_key' and 'HasKey' differ only in case or '_'");
  // with a declaration, among the declared names (an undeclared one is warned of as such)
  const api::Request d = parse_ok(R"({"conditions": ["HasKey"], "actions": {"Grab": {"pre": ["has_key"]}},
    "tree": {"type": "action", "action": "Grab"}})");
  EXPECT_EQ(warnings_of(d),
            (std::vector<std::vector<std::string>>{{"undeclared-condition", "/actions/Grab/pre/0", "HasKey"}}));
}

TEST(Warnings, StrictRefusesThemAndAnUnknownActionNamesTheNearestDefinedOne) {
  const api::Problem p = parse_fail(std::string(kTypo) + R"(, "options": {"strict": true}})");
  EXPECT_EQ(p.status, 422);
  ASSERT_EQ(p.errors.size(), 3u) << api::to_body(p);
  EXPECT_EQ(p.errors[0].pointer, "/actions/Pass/pre/0");
  EXPECT_EQ(p.errors[0].detail,
            "condition 'ObjectNeer' is not declared in \"conditions\" (did you mean 'ObjectNear'?) (options.strict)");
  EXPECT_TRUE(parse_ok(R"({"conditions": ["a"], "tree": {"type": "condition", "condition": "a"},
    "options": {"strict": true}})")
                  .warnings.empty());
  const api::Problem state = parse_fail(std::string(kTypo) + R"(, "initial_state": {"ObjectFar": true}})");
  ASSERT_EQ(state.errors.size(), 1u) << api::to_body(state);  // a state's unknown name: the one meant
  EXPECT_EQ(state.errors[0].detail,
            "unknown condition 'ObjectFar' (not declared in \"conditions\" nor used by the document); did you mean "
            "'ObjectNear'?");
  const api::Problem unknown = parse_fail(R"({"actions": {"Unlock": {}},
    "tree": {"type": "action", "action": "Unlokc"}})");
  ASSERT_EQ(unknown.errors.size(), 1u);
  EXPECT_EQ(unknown.errors[0].detail, "unknown action 'Unlokc' (did you mean 'Unlock'?)");
}

TEST(Warnings, AtMostAHundredAreListedAndTheOthersCounted) {
  std::string doc = R"({"conditions": ["declared"], "actions": {"A": {"pre": [)";
  for (int i = 0; i < 150; ++i) doc += (i ? ", \"" : "\"") + std::string("u") + std::to_string(i) + "\"";
  doc += R"(]}}, "tree": {"type": "action", "action": "A"}})";
  const api::Request r = parse_ok(doc);
  EXPECT_EQ(r.warnings.size(), api::kMostWarnings);
  EXPECT_EQ(r.warnings_left_out, 50u);
  EXPECT_EQ(r.warnings.back().pointer, "/actions/A/pre/99");
}

// Every answer carries them: the requirements, a check, the validation, the linter's (as
// findings); and the cache key holds them, since two documents of one model may differ in them.
TEST(Warnings, EveryAnswerCarriesThem) {
  const std::string doc = std::string(kTypo) + R"(, "options": {"semantics": "execution"}})";
  for (const server::Reply& r : {server::handle_requirements(doc, {}), server::handle_validate(doc, {})}) {
    ASSERT_EQ(r.status, 200) << r.body;
    const nlohmann::json body = nlohmann::json::parse(r.body);
    ASSERT_EQ(body["warnings"].size(), 3u) << r.body;
    EXPECT_EQ(body["warnings"][0], nlohmann::json::parse(R"J({"code": "undeclared-condition",
      "pointer": "/actions/Pass/pre/0",
      "detail": "condition 'ObjectNeer' is not declared in \"conditions\" (did you mean 'ObjectNear'?)",
      "suggestion": "ObjectNear"})J"));
  }
  const std::string checked = std::string(kTypo) + R"(, "initial_state": {"ObjectNear": true}})";
  const server::Reply c = server::handle_check(checked, {}, {});
  ASSERT_EQ(c.status, 200) << c.body;
  EXPECT_EQ(nlohmann::json::parse(c.body)["warnings"].size(), 3u);
  const server::Reply lint = server::handle_lint(doc, {});
  ASSERT_EQ(lint.status, 200) << lint.body;
  const nlohmann::json findings = nlohmann::json::parse(lint.body)["diagnostics"];
  ASSERT_GE(findings.size(), 3u);
  EXPECT_EQ(findings[0]["code"], "undeclared-condition");
  EXPECT_EQ(findings[0]["reason"],
            "condition 'ObjectNeer' is not declared in \"conditions\" (did you mean 'ObjectNear'?)");
  EXPECT_FALSE(nlohmann::json::parse(
                   server::handle_requirements(R"({"tree": {"type": "condition", "condition": "a"}})", {}).body)
                   .contains("warnings"));
  // one model, two warnings: two cache keys
  const api::Request declared =
      parse_ok(R"({"conditions": ["a", "b"], "tree": {"type": "condition", "condition": "b"}})");
  const api::Request typo = parse_ok(R"({"conditions": ["a"], "tree": {"type": "condition", "condition": "b"}})");
  EXPECT_EQ(declared.model.conditions, typo.model.conditions);
  EXPECT_NE(api::canonical_form(declared), api::canonical_form(typo));
}

// Read from XML, a warning carries the line of what it is about: the model entry's for the
// model's parts, the node's element for a literal of the tree (a condition's ID, a script).
TEST(Warnings, FromXmlTheyNameTheLineOfTheEntryOrTheNode) {
  const std::string xml = R"(<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <Sequence>
      <Fallback>
        <Condition ID="IsObjectNear"/>
        <Action ID="PassObject"/>
      </Fallback>
      <Action ID="UseObject" _skipIf="ObjectFunctionin"/>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <SubTree ID="Main" conditions="ObjectNear ObjectFunctioning"/>
    <Action ID="PassObject" pre="!ObjectNeer" post="ObjectNear"/>
    <Action ID="UseObject" pre="ObjectFunctioning ObjectNear" post=""/>
    <Condition ID="IsObjectNear" literal="ObjectNaer"/>
  </TreeNodesModel>
</root>)";
  const api::Request r = parse_ok(nlohmann::json{{"btcpp_xml", xml}}.dump());
  std::vector<std::pair<std::string, int>> placed;
  for (const api::Warning& w : r.warnings) {
    const nlohmann::ordered_json item = api::warning_object(r, w);
    placed.emplace_back(w.pointer, item.value("line", 0));
  }
  EXPECT_EQ(placed, (std::vector<std::pair<std::string, int>>{{"/actions/PassObject/pre/0", 13},
                                                              {"/tree/children/0/children/0/condition", 5},
                                                              {"/tree/children/1/children/0/condition", 8}}));
}

TEST(NodeAt, TheDeepestNodeAPointerIsIn) {
  const api::Request r = parse_ok(R"({"tree": {"type": "sequence", "children": [
    {"type": "inverter", "child": {"type": "condition", "condition": "A"}},
    {"type": "condition", "condition": "B"}]}, "options": {"semantics": "execution"}})");
  EXPECT_EQ(api::node_at(r.model, "/tree"), 0u);
  EXPECT_EQ(api::node_at(r.model, "/tree/children/0/child/condition"), 2u);
  EXPECT_EQ(api::node_at(r.model, "/tree/children/1"), 3u);
  EXPECT_EQ(api::node_at(r.model, "/tree/children/2"), 0u);   // no such child: the node it is in
  EXPECT_EQ(api::node_at(r.model, "/tree/children/01"), 0u);  // nor an index with a leading 0
  EXPECT_EQ(api::node_at(r.model, "/tree/children/1x"), 0u);
  EXPECT_EQ(api::node_at(r.model, "/tree/children"), 0u);
  EXPECT_FALSE(api::node_at(r.model, "/treetop"));
  EXPECT_FALSE(api::node_at(r.model, "/goal/0"));
}

}  // namespace
}  // namespace cbt::test
