// The wire format: every parse error with its status and JSON Pointer, and every limit.
#include "api/btcpp_xml.hpp"
#include "api/document_writer.hpp"
#include "api/response.hpp"
#include "bench/generators.hpp"
#include "tests/support.hpp"

namespace cbt::test {
namespace {

void expect_error(const std::string& json, int status, const std::string& pointer, const std::string& says,
                  const api::Limits& limits = {}) {
  api::Problem p = parse_fail(json, limits);
  EXPECT_EQ(p.status, status) << api::to_body(p);
  if (pointer == "<none>") {
    EXPECT_TRUE(p.errors.empty());
    EXPECT_NE(p.detail.find(says), std::string::npos) << p.detail;
    return;
  }
  ASSERT_FALSE(p.errors.empty()) << api::to_body(p);
  EXPECT_EQ(p.errors[0].pointer, pointer) << api::to_body(p);
  EXPECT_NE(p.errors[0].detail.find(says), std::string::npos) << p.errors[0].detail;
}

const std::string kTree = R"("tree": {"type": "condition", "condition": "x"})";

TEST(Request, MalformedJson) {
  api::Problem p = parse_fail(R"({"tree": )");
  EXPECT_EQ(p.status, 400);
  EXPECT_EQ(p.id, "malformed-json");
  EXPECT_EQ(p.detail.rfind("line 1, column 9: ", 0), 0u) << p.detail;
  EXPECT_EQ(api::to_json(p)["type"], "urn:cbtreq:problem:malformed-json");
}

// Bytes that are not UTF-8 are a malformed-json 400 at their line and column, and the problem
// document itself stays valid UTF-8 (its detail quotes them as \xNN).
TEST(Request, InvalidUtf8IsMalformedJsonWithItsPosition) {
  const std::string prefix = R"({"tree": {"type": "condition", "condition": ")";
  for (const std::string& bad :
       {std::string("\xff"), std::string("\xc0\xaf"), std::string("\xe2\x82"), std::string("\xed\xa0\x80")}) {
    api::Problem p = parse_fail(prefix + bad + R"("}})");
    EXPECT_EQ(p.id, "malformed-json");
    EXPECT_EQ(p.detail.rfind("line 1, column ", 0), 0u) << p.detail;
    ASSERT_FALSE(p.errors.empty());
    EXPECT_EQ(p.errors[0].pointer, "/tree/condition");
    EXPECT_NO_THROW(nlohmann::json::parse(api::to_body(p)));
  }
  const std::string utf16("\xff\xfe{\0}\0", 6);
  api::Problem p = parse_fail(utf16);
  EXPECT_EQ(p.id, "malformed-json");
  EXPECT_NE(p.detail.find("\\xff"), std::string::npos) << p.detail;
  EXPECT_NO_THROW(nlohmann::json::parse(api::to_body(p)));
}

TEST(Request, ADocumentFollowedByANulAndGarbageIsRefused) {
  std::string body = "{" + kTree + "}";
  const std::size_t at = body.size() + 1;
  body += std::string("\0garbage", 8);
  api::Problem p = parse_fail(body);
  EXPECT_EQ(p.id, "malformed-json");
  EXPECT_EQ(p.detail, "line 1, column " + std::to_string(at) + ": a NUL byte; a JSON text has none");
  body = "{" + kTree + "}\n{}";  // two documents
  EXPECT_EQ(parse_fail(body).id, "malformed-json");
}

TEST(Request, NumberOverflowHasPointerAndPosition) {
  api::Problem p = parse_fail("{" + kTree + ",\n \"options\": {\"timeout_ms\": 1e400}}");
  EXPECT_EQ(p.id, "malformed-json");
  EXPECT_EQ(p.detail, "line 2, column 28: number overflow parsing '1e400'");  // where it begins
  ASSERT_EQ(p.errors.size(), 1u);
  EXPECT_EQ(p.errors[0].pointer, "/options/timeout_ms");
}

// 120,000 keys in one object: linear to read (ordered_json's own insertion was quadratic and
// took 30 s here); every action is kept, in order.
TEST(Request, AnObjectWithManyKeysIsReadWhole) {
  std::string body = R"({"actions": {)";
  const int n = 120'000;
  for (int i = 0; i < n; ++i) body += (i ? "," : "") + std::string("\"a") + std::to_string(i) + "\":{}";
  body += "}, " + kTree + "}";
  api::Limits limits;
  limits.max_body_bytes = body.size();
  api::Parsed parsed = api::parse_request(body, limits);
  ASSERT_TRUE(parsed.request) << api::to_body(parsed.problem).substr(0, 400);
  ASSERT_EQ(parsed.request->model.actions.size(), static_cast<std::size_t>(n));
  EXPECT_EQ(parsed.request->model.actions[n - 1].name, "a" + std::to_string(n - 1));
  std::string twice = body;
  twice.replace(twice.find("\"a7\":{}"), 7, "\"a8\":{}");
  api::Problem p = parse_fail(twice, limits);
  EXPECT_EQ(p.errors[0].pointer, "/actions/a8");
  EXPECT_NE(p.errors[0].detail.find("occurs more than once"), std::string::npos);
}

TEST(Request, SchemaErrors) {
  expect_error("[1]", 400, "", "must be a JSON object");
  expect_error("{}", 400, "/tree", "missing required field 'tree'");
  expect_error("{" + kTree + R"(, "extra": 1})", 400, "/extra", "unknown field 'extra'");
  expect_error(R"({"conditions": "x", )" + kTree + "}", 400, "/conditions", "must be an array");
  expect_error(R"({"conditions": [3], )" + kTree + "}", 400, "/conditions/0", "must be a string");
  expect_error(R"({"conditions": ["x", "x"], )" + kTree + "}", 400, "/conditions/1", "declared twice");
  expect_error(R"({"conditions": ["1x"], )" + kTree + "}", 400, "/conditions/0", "not a valid condition name");
  expect_error(R"({"conditions": ["true"], )" + kTree + "}", 400, "/conditions/0", "reserved");
  expect_error(R"({"actions": [], )" + kTree + "}", 400, "/actions", "must be an object");
  expect_error(R"({"actions": {"a/b": {}}, )" + kTree + "}", 400, "/actions/a~1b", "not a valid action name");
  expect_error(R"({"actions": {"A": 1}, )" + kTree + "}", 400, "/actions/A", "must be an object");
  expect_error(R"({"actions": {"A": {"pre": ["x"], "pots": []}}, )" + kTree + "}", 400, "/actions/A/pots",
               "unknown field 'pots' for an action");
  expect_error(R"({"actions": {"A": {"pre": "x"}}, )" + kTree + "}", 400, "/actions/A/pre", "array of literals");
  expect_error(R"({"actions": {"A": {"post": [true]}}, )" + kTree + "}", 400, "/actions/A/post/0",
               "a literal must be a string");
  expect_error(R"({"actions": {"A": {"post": ["!!x"]}}, )" + kTree + "}", 400, "/actions/A/post/0",
               "'!x' is not a valid condition name");
  expect_error(R"({"actions": {"A": {"post": ["!"]}}, )" + kTree + "}", 400, "/actions/A/post/0", "not a valid");
  expect_error(R"({"goal": ["false"], )" + kTree + "}", 400, "/goal/0", "reserved");
  expect_error(R"({"goal": {}, )" + kTree + "}", 400, "/goal", "array of literals");
}

// JSON keeps one value per key, so a repeated key would drop a value without a word.
TEST(Request, RepeatedKeysAreRefused) {
  expect_error(R"({"actions": {"A": {"pre": ["x"], "pre": []}}, )" + kTree + "}", 400, "/actions/A/pre",
               "'pre' occurs more than once");
  expect_error(R"({"actions": {"A": {}, "A": {"post": ["x"]}}, )" + kTree + "}", 400, "/actions/A",
               "'A' occurs more than once");
  expect_error("{" + kTree + ", " + kTree + "}", 400, "/tree", "'tree' occurs more than once");
  expect_error(
      R"({"tree": {"type": "sequence", "children": [{"type": "condition", "condition": "x", "type": "action"}]}})", 400,
      "/tree/children/0/type", "'type' occurs more than once");
  std::string many;  // past 16 keys the object's keys are kept in a hash set
  for (int i = 0; i < 40; ++i) many += "\"A" + std::to_string(i) + "\": {}, ";
  expect_error(R"({"actions": {)" + many + R"("A7": {}}, )" + kTree + "}", 400, "/actions/A7", "more than once");
  api::Problem p = parse_fail(R"({"actions": {"A": {}, "B": {}, "A": {}, "B": {}}, )" + kTree + "}");
  ASSERT_EQ(p.errors.size(), 2u);  // all of them, at once
  EXPECT_EQ(p.errors[1].pointer, "/actions/B");
  parse_ok(R"({"actions": {)" + many + R"("B": {}}, )" + kTree + "}");  // distinct keys are fine
}

TEST(Request, NodeErrors) {
  expect_error(R"({"tree": 3})", 400, "/tree", "a node must be an object");
  expect_error(R"({"tree": {}})", 400, "/tree/type", "missing required field 'type'");
  expect_error(R"({"tree": {"type": "decorator"}})", 400, "/tree/type", "not 'decorator'");
  expect_error(R"({"tree": {"type": 1}})", 400, "/tree/type", "not number");
  expect_error(R"({"tree": {"type": "action"}})", 400, "/tree/action", "missing required field 'action'");
  expect_error(R"({"tree": {"type": "action", "action": 5}})", 400, "/tree/action", "must be the name of an action");
  expect_error(R"({"tree": {"type": "condition"}})", 400, "/tree/condition", "missing required field 'condition'");
  expect_error(R"({"tree": {"type": "condition", "condition": "x y"}})", 400, "/tree/condition", "not a valid");
  expect_error(R"({"tree": {"type": "sequence"}})", 400, "/tree/children", "missing required field 'children'");
  expect_error(R"({"tree": {"type": "fallback", "children": {}}})", 400, "/tree/children", "must be an array");
  expect_error(R"({"tree": {"type": "condition", "condition": "x", "children": []}})", 400, "/tree/children",
               "unknown field 'children' for a node of type 'condition'");
  expect_error(R"({"tree": {"type": "sequence", "children": [{"type": "condition", "condition": "x", "name": 2}]}})",
               400, "/tree/children/0/name", "must be a string");
}

TEST(Request, DecoratorsAndThresholdsAreRead) {
  api::Request r = parse_ok(R"({"tree": {"type": "retry", "count": 3, "child":
      {"type": "parallel", "success_threshold": 1, "failure_threshold": 2, "children": [
        {"type": "inverter", "child": {"type": "condition", "condition": "x"}},
        {"type": "sequence", "children": [{"type": "condition", "condition": "y"}]}]}},
      "options": {"semantics": "execution"}})");
  ASSERT_EQ(r.model.nodes.size(), 6u);
  EXPECT_EQ(r.model.nodes[0].type, NodeType::retry);
  EXPECT_EQ(r.model.nodes[0].count, 3u);
  EXPECT_EQ(r.model.nodes[0].children, (std::vector<NodeId>{1}));
  EXPECT_EQ(r.model.nodes[1].success_threshold, 1u);
  EXPECT_EQ(r.model.nodes[1].failure_threshold, 0u);  // 2 = k - M + 1 is the default, stored as such
  EXPECT_EQ(r.model.nodes[2].type, NodeType::inverter);
  EXPECT_EQ(api::node_pointers(r.model)[2], "/tree/child/children/0");
  EXPECT_EQ(api::node_pointers(r.model)[3], "/tree/child/children/0/child");
}

TEST(Request, DecoratorAndThresholdErrorsNameTheirPointer) {
  const std::string exec = R"(, "options": {"semantics": "execution"}})";
  const std::string x = R"({"type": "condition", "condition": "x"})";
  expect_error(R"({"tree": {"type": "inverter"})" + exec, 400, "/tree/child", "missing required field 'child'");
  expect_error(R"({"tree": {"type": "force_success", "children": [)" + x + "]}" + exec, 400, "/tree/children",
               "one 'child'");
  expect_error(R"({"tree": {"type": "repeat", "child": )" + x + "}" + exec, 400, "/tree/count",
               "missing required field 'count'");
  for (const char* count : {"0", "-1", "1.5", R"("2")", "4294967296"})
    expect_error(R"({"tree": {"type": "repeat", "count": )" + std::string(count) + R"(, "child": )" + x + "}" + exec,
                 422, "/tree/count", "integer from 1 to");
  const std::string two = "[" + x + ", " + x + "]";
  expect_error(R"({"tree": {"type": "parallel", "success_threshold": 3, "children": )" + two + "}" + exec, 422,
               "/tree/success_threshold", "integer from 1 to 2");
  expect_error(R"({"tree": {"type": "parallel", "failure_threshold": 0, "children": )" + two + "}" + exec, 422,
               "/tree/failure_threshold", "integer from 1 to 2");
}

TEST(Request, IfThenElseAndTheConstantLeavesAreReadAndChecked) {
  const std::string exec = R"(, "options": {"semantics": "execution"}})";
  const std::string x = R"({"type": "condition", "condition": "x"})";
  api::Request r = parse_ok(R"({"tree": {"type": "if_then_else", "children": [)" + x +
                            R"(, {"type": "always_success"}, {"type": "always_failure", "name": "no"}]})" + exec);
  ASSERT_EQ(r.model.nodes.size(), 4u);
  EXPECT_EQ(r.model.nodes[0].type, NodeType::if_then_else);
  EXPECT_EQ(r.model.nodes[0].children, (std::vector<NodeId>{1, 2, 3}));
  EXPECT_EQ(r.model.nodes[2].type, NodeType::always_success);
  EXPECT_EQ(r.model.nodes[3].type, NodeType::always_failure);
  EXPECT_EQ(r.node_names[3], "no");
  expect_error(R"({"tree": {"type": "if_then_else", "children": [)" + x + "]}" + exec, 422, "/tree/children",
               "an if_then_else needs two or three children (if, then, else), not 1");
  expect_error(R"({"tree": {"type": "if_then_else", "children": [)" + x + ", " + x + ", " + x + ", " + x + "]}" + exec,
               422, "/tree/children", "not 4");
  expect_error(R"({"tree": {"type": "if_then_else"})" + exec, 400, "/tree/children",
               "missing required field 'children'");
  expect_error(R"({"tree": {"type": "if_then_else", "child": )" + x + "}" + exec, 400, "/tree/child", "unknown field");
  expect_error(R"({"tree": {"type": "always_success", "children": [)" + x + "]}" + exec, 400, "/tree/children",
               "unknown field 'children' for a node of type 'always_success'");
  expect_error(R"({"tree": {"type": "always_failure", "action": "A"})" + exec, 400, "/tree/action", "unknown field");
  expect_error(R"({"tree": {"type": "sequence", "children": [{"type": "always_success"}]}})", 422, "/tree/children/0",
               "an always_success needs \"semantics\": \"execution\"");
  expect_error(R"({"tree": {"type": "if_then_else", "children": [)" + x + ", " + x + "]}}", 422, "/tree",
               "an if_then_else needs \"semantics\": \"execution\"");
}

TEST(Request, ThePlansSemanticsRefusesWhatOnlyATickHas) {
  const std::string x = R"({"type": "condition", "condition": "x"})";
  expect_error(R"({"tree": {"type": "sequence", "children": [{"type": "inverter", "child": )" + x + "}]}}", 422,
               "/tree/children/0", "needs \"semantics\": \"execution\"");
  expect_error(R"({"tree": {"type": "parallel", "success_threshold": 1, "children": [)" + x + ", " + x + "]}}", 422,
               "/tree/success_threshold", "execution");
  expect_error(
      R"({"tree": {"type": "parallel", "failure_threshold": 2, "children": [)" + x + ", " + x + ", " + x + "]}}", 422,
      "/tree/failure_threshold", "execution");
  // failure_threshold 1 of a parallel that needs all its children is the default, written out
  parse_ok(R"({"tree": {"type": "parallel", "failure_threshold": 1, "children": [)" + x + ", " + x + "]}}");
  // M = k is the plans semantics' own parallel, written out; so is a subtree under a parallel
  // under the execution semantics only.
  parse_ok(R"({"tree": {"type": "parallel", "success_threshold": 2, "children": [)" + x + ", " + x + "]}}");
  expect_error(R"({"tree": {"type": "parallel", "children": [{"type": "sequence", "children": [)" + x + "]}]}}", 422,
               "/tree/children/0", "actions or conditions");
  parse_ok(R"({"tree": {"type": "parallel", "children": [{"type": "sequence", "children": [)" + x +
           R"(]}]}, "options": {"semantics": "execution"}})");
}

// Nav2's nodes: their fields, their defaults, what is wrong with them at its pointer, and the
// plans semantics, which has no recovery or round_robin (pipeline_sequence is a sequence there).
TEST(Request, Nav2NodesTakeTheirPortsAsFields) {
  const std::string x = R"({"type": "condition", "condition": "x"})",
                    exec = R"(, "options": {"semantics": "execution"}})";
  api::Request r = parse_ok(R"({"tree": {"type": "recovery", "children": [)" + x + R"(, {"type": "round_robin",
      "children": [)" + x + "]}]}" +
                            exec);
  EXPECT_EQ(r.model.nodes[0].type, NodeType::recovery);
  EXPECT_EQ(r.model.nodes[0].count, 1u);  // Nav2's default
  EXPECT_FALSE(r.model.nodes[2].wrap_around);
  r = parse_ok(R"({"tree": {"type": "recovery", "number_of_retries": 0, "children": [)" + x +
               R"(, {"type": "round_robin",
      "wrap_around": true, "children": [)" +
               x + "]}]}" + exec);
  EXPECT_EQ(r.model.nodes[0].count, 0u);
  EXPECT_TRUE(r.model.nodes[2].wrap_around);
  expect_error(R"({"tree": {"type": "recovery", "number_of_retries": -1, "children": [)" + x + ", " + x + "]}" + exec,
               422, "/tree/number_of_retries", "must be an integer from 0 to 2147483647, not -1");
  expect_error(R"({"tree": {"type": "round_robin", "wrap_around": "yes", "children": [)" + x + "]}" + exec, 422,
               "/tree/wrap_around", "must be true or false");
  expect_error(R"({"tree": {"type": "recovery", "children": [)" + x + "]}" + exec, 422, "/tree/children",
               "a recovery needs two children");
  expect_error(R"({"tree": {"type": "round_robin", "count": 2, "children": [)" + x + "]}" + exec, 400, "/tree/count",
               "unknown field 'count' for a node of type 'round_robin'");
  expect_error(R"({"tree": {"type": "recovery", "children": [)" + x + ", " + x + "]}}", 422, "/tree",
               "a recovery needs \"semantics\": \"execution\"");
  expect_error(R"({"tree": {"type": "round_robin", "children": [)" + x + "]}}", 422, "/tree",
               "a round_robin needs \"semantics\": \"execution\"");
  EXPECT_EQ(parse_ok(R"({"tree": {"type": "pipeline_sequence", "children": [)" + x + "]}}").model.nodes[0].type,
            NodeType::pipeline_sequence);
}

TEST(Request, NodeNamesAreAccepted) {
  api::Request r = parse_ok(R"({"tree": {"type": "sequence", "name": "root", "children": [
      {"type": "condition", "condition": "x", "name": "check x"}]}})");
  EXPECT_EQ(r.model.nodes.size(), 2u);
  EXPECT_EQ(api::node_pointers(r.model)[1], "/tree/children/0");
}

TEST(Request, Options) {
  expect_error("{" + kTree + R"(, "options": []})", 400, "/options", "must be an object");
  expect_error("{" + kTree + R"(, "options": {"engine": "bdd"}})", 400, "/options/engine", "\"allsat\" or \"qe\"");
  expect_error("{" + kTree + R"(, "options": {"semantics": "ticks"}})", 400, "/options/semantics",
               "\"plans\", \"execution\" or \"compare\"");
  expect_error("{" + kTree + R"(, "options": {"timeout_ms": 0}})", 400, "/options/timeout_ms", "positive integer");
  expect_error("{" + kTree + R"(, "options": {"timeout_ms": -5}})", 400, "/options/timeout_ms", "positive integer");
  expect_error("{" + kTree + R"(, "options": {"timeout_ms": 1.5}})", 400, "/options/timeout_ms", "positive integer");
  expect_error("{" + kTree + R"(, "options": {"max_cubes": "9"}})", 400, "/options/max_cubes", "positive integer");
  expect_error("{" + kTree + R"(, "options": {"timeout": 9}})", 400, "/options/timeout", "unknown field");

  api::Request r = parse_ok("{" + kTree + R"(, "options": {"engine": "qe", "timeout_ms": 99999999, "max_cubes": 7}})");
  EXPECT_EQ(r.options.engine, Engine::qe);
  EXPECT_EQ(r.options.timeout_ms, api::Limits{}.max_timeout_ms);  // lowered to the ceiling
  EXPECT_EQ(r.options.max_cubes, 7u);
  api::Request d = parse_ok("{" + kTree + "}");
  EXPECT_EQ(d.options.engine, Engine::allsat);
  EXPECT_EQ(d.options.timeout_ms, 10'000u);
}

// Actions that may fail and the outcomes options (docs/input-format.md, "Outcomes").
TEST(Request, FailingActionsAndTheOutcomesOptionsAreReadAndChecked) {
  const std::string door = R"("actions": {"Unlock": {"pre": ["HasKey"], "post": ["!Locked"]}},
    "tree": {"type": "fallback", "children": [{"type": "condition", "condition": "!Locked"},
                                              {"type": "action", "action": "Unlock"}]})";
  const std::string exec = R"("semantics": "execution")";
  api::Request r = parse_ok(R"({"actions": {"U": {"pre": ["k"], "post": ["!l"], "may_fail": true, "post_fail": ["j"]}},
    "tree": {"type": "action", "action": "U"}, "options": {"semantics": "execution", "outcomes": "robust",
    "max_failures": 2}})");
  ASSERT_EQ(r.model.actions.size(), 1u);
  EXPECT_TRUE(r.model.actions[0].may_fail);
  ASSERT_EQ(r.model.actions[0].post_fail.size(), 1u);
  EXPECT_EQ(r.model.conditions[r.model.actions[0].post_fail[0].cond], "j");
  EXPECT_EQ(r.options.outcomes, OutcomeMode::robust);
  EXPECT_EQ(r.options.max_failures, std::optional<std::uint32_t>(2));
  const nlohmann::ordered_json drawn = api::drawn_tree(r);  // the page marks the actions that may fail
  EXPECT_EQ(drawn["may_fail"], true) << drawn;
  EXPECT_EQ(drawn["post_fail"], nlohmann::ordered_json::array({"j"})) << drawn;
  EXPECT_FALSE(parse_ok("{" + door + "}").options.max_failures);  // unbounded by default
  EXPECT_FALSE(parse_ok("{" + door + R"(, "options": {"max_failures": "unbounded"}})").options.max_failures);
  EXPECT_EQ(parse_ok("{" + door + R"(, "options": {"max_failures": 0}})").options.max_failures,
            std::optional<std::uint32_t>(0));
  // may_fail_all marks every action of the model under robust and possible
  EXPECT_TRUE(parse_ok("{" + door + R"(, "options": {)" + exec + R"(, "outcomes": "possible", "may_fail_all": true}})")
                  .model.actions[0]
                  .may_fail);
  EXPECT_FALSE(parse_ok("{" + door + R"(, "options": {"may_fail_all": true}})").model.actions[0].may_fail);

  expect_error(R"({"actions": {"U": {"may_fail": "yes"}}, "tree": {"type": "action", "action": "U"}})", 400,
               "/actions/U/may_fail", "must be true or false");
  expect_error(R"({"actions": {"U": {"post_fail": "j"}}, "tree": {"type": "action", "action": "U"}})", 400,
               "/actions/U/post_fail", "array of literals");
  expect_error(R"({"actions": {"U": {"post_fail": ["j", "!j"]}}, "tree": {"type": "action", "action": "U"}})", 422,
               "/actions/U/post_fail/1", "post_fail holds both 'j' and '!j'");
  expect_error(R"({"actions": {"U": {"fails": true}}, "tree": {"type": "action", "action": "U"}})", 400,
               "/actions/U/fails", "unknown field");
  for (const char* bad : {"-1", "1.5", "\"some\"", "4294967296", "true"})
    expect_error("{" + door + R"(, "options": {"max_failures": )" + bad + "}}", 400, "/options/max_failures",
                 "an integer from 0 or \"unbounded\"");
  expect_error("{" + door + R"(, "options": {"outcomes": "always"}})", 400, "/options/outcomes",
               "\"nominal\", \"robust\" or \"possible\"");
  // robust and possible need the execution semantics
  for (const char* semantics : {"plans", "compare"})
    expect_error("{" + door + R"(, "options": {"outcomes": "robust", "semantics": ")" + semantics + "\"}}", 422,
                 "/options/outcomes", "needs \"semantics\": \"execution\"");
  EXPECT_TRUE(parse_ok("{" + door + R"(, "options": {)" + exec + R"(, "outcomes": "robust", "diagnose": true}})")
                  .options.diagnose);
  EXPECT_TRUE(parse_ok("{" + door + R"(, "options": {)" + exec + R"(, "outcomes": "robust", "explain": true}})")
                  .options.explain);
  EXPECT_TRUE(parse_ok("{" + door + R"(, "initial_state": {"Locked": true}, "options": {)" + exec +
                       R"(, "outcomes": "possible"}})")
                  .initial_state);
  // the failure profile: execution only; may_fail_all applies to it under nominal outcomes too
  for (const char* semantics : {"plans", "compare"})
    expect_error("{" + door + R"(, "options": {"failure_profile": true, "semantics": ")" + semantics + R"("}})", 422,
                 "/options/failure_profile", "needs \"semantics\": \"execution\"");
  const api::Request profiled =
      parse_ok("{" + door + R"(, "options": {)" + exec + R"(, "failure_profile": true, "may_fail_all": true}})");
  EXPECT_TRUE(profiled.options.failure_profile);
  EXPECT_TRUE(profiled.model.actions[0].may_fail);
}

TEST(Request, AllSchemaErrorsAtOnce) {
  api::Problem p = parse_fail(R"({"bogus": 1, "actions": {"A": {"pre": [1]}}, "tree": {"type": "sequence",
      "children": [{"type": "nope"}, {"type": "action", "action": "Missing"}]}})");
  EXPECT_EQ(p.status, 400);
  ASSERT_EQ(p.errors.size(), 4u) << api::to_body(p);
  EXPECT_EQ(p.errors[0].pointer, "/bogus");
  EXPECT_EQ(p.errors[1].pointer, "/actions/A/pre/0");
  EXPECT_EQ(p.errors[2].pointer, "/tree/children/0/type");
  EXPECT_EQ(p.errors[3].pointer, "/tree/children/1/action");  // a model error, listed after
}

// A chain of sequences `depth` levels deep with a condition at the bottom.
std::string deep_tree(std::size_t depth) {
  std::string open, close;
  for (std::size_t i = 1; i < depth; ++i) {
    open += R"({"type": "sequence", "children": [)";
    close += "]}";
  }
  return R"({"tree": )" + open + R"({"type": "condition", "condition": "x"})" + close + "}";
}

TEST(Request, DepthLimit) {
  api::Limits limits;
  limits.max_depth = 50;
  EXPECT_TRUE(api::parse_request(deep_tree(50), limits).request);
  api::Problem p = parse_fail(deep_tree(51), limits);
  EXPECT_EQ(p.status, 422);
  EXPECT_EQ(p.id, "limit-exceeded");
  ASSERT_EQ(p.errors.size(), 1u);
  EXPECT_EQ(p.errors[0].pointer.rfind("/tree/children/0/children/0", 0), 0u) << p.errors[0].pointer;
  EXPECT_NE(p.detail.find("at most 50 levels deep"), std::string::npos) << p.detail;
}

TEST(Request, HundredThousandLevelsIsAnErrorNotACrash) {
  api::Limits limits;
  limits.max_body_bytes = 64 << 20;
  api::Problem p = parse_fail(deep_tree(100'000), limits);
  EXPECT_EQ(p.status, 422);
  EXPECT_EQ(p.id, "limit-exceeded");
  // Raw nesting of plain arrays is caught the same way.
  p = parse_fail(std::string(100'000, '[') + std::string(100'000, ']'), limits);
  EXPECT_EQ(p.status, 422);
  EXPECT_EQ(p.errors.at(0).pointer.substr(0, 6), "/0/0/0");
}

std::string wide_tree(std::size_t leaves) {
  std::string json = R"({"tree": {"type": "fallback", "children": [)";
  for (std::size_t i = 0; i < leaves; ++i)
    json += std::string(i ? "," : "") + R"({"type":"condition","condition":"x"})";
  return json + "]}}";
}

TEST(Request, NodeLimit) {
  api::Limits limits;
  limits.max_nodes = 10;
  EXPECT_TRUE(api::parse_request(wide_tree(9), limits).request);
  expect_error(wide_tree(10), 422, "/tree/children/9", "more than 10 nodes", limits);
}

TEST(Request, MillionNodesIsAnErrorNotACrash) {
  api::Limits limits;
  limits.max_body_bytes = 64 << 20;
  expect_error(wide_tree(1'000'000), 422, "/tree/children/99999", "more than 100000 nodes", limits);
}

std::string many_conditions(std::size_t n) {
  std::string json = R"({"conditions": [)";
  for (std::size_t i = 0; i < n; ++i) json += std::string(i ? "," : "") + "\"c" + std::to_string(i) + "\"";
  return json + R"(], "tree": {"type": "condition", "condition": "c0"}})";
}

TEST(Request, ConditionLimit) {
  api::Limits limits;
  limits.max_body_bytes = 64 << 20;
  api::Parsed ok = api::parse_request(many_conditions(10'000), limits);  // the default limit: answered
  ASSERT_TRUE(ok.request);
  Result res = solve(ok.request->model, ok.request->options);
  ASSERT_EQ(res.status, Status::solved);
  EXPECT_EQ(api::render_formula(res.requirements.formula, ok.request->model), "c0");
  expect_error(many_conditions(10'001), 422, "/conditions/10000", "more than 10000 conditions", limits);
}

TEST(Request, HorizonLimit) {
  api::Limits limits;
  limits.max_horizon = 3;
  std::string seq = R"({"tree": {"type": "sequence", "children": [)";
  for (int i = 0; i < 4; ++i) seq += std::string(i ? "," : "") + R"({"type":"condition","condition":"x"})";
  seq += "]}}";
  expect_error(seq, 422, "/tree", "horizon is 4 steps, more than 3", limits);
}

TEST(Request, BodyLimit) {
  api::Limits limits;
  limits.max_body_bytes = 10;
  expect_error(R"({"tree": {"type": "condition", "condition": "x"}})", 413, "<none>", "more than 10", limits);
}

}  // namespace
}  // namespace cbt::test

namespace cbt::test {
namespace {

// The result cache's key: what changes the answer changes it, nothing else does.
TEST(Request, CanonicalFormIgnoresLayoutNamesAndTimeout) {
  const std::string base = R"({"actions": {"Open": {"pre": ["!Door"], "post": ["Door"]}},
    "tree": {"type": "fallback", "children": [{"type": "condition", "condition": "Door"},
                                               {"type": "action", "action": "Open"}]}})";
  const std::string same = R"({"tree":{"children":[{"condition":"Door","type":"condition","name":"open?"},
    {"action":"Open","type":"action"}],"type":"fallback"},"options":{"timeout_ms":5},
    "actions":{"Open":{"post":["Door"],"pre":["!Door"]}}})";
  const std::string key = api::canonical_form(parse_ok(base));
  EXPECT_EQ(api::canonical_form(parse_ok(same)), key);
  for (const char* other : {
           R"({"actions": {"Open": {"pre": ["!Door"], "post": ["Door"]}}, "goal": ["Door"],
    "tree": {"type": "fallback", "children": [{"type": "condition", "condition": "Door"},
                                               {"type": "action", "action": "Open"}]}})",
           R"({"actions": {"Open": {"pre": ["!Door"], "post": ["Door"]}}, "options": {"engine": "qe"},
    "tree": {"type": "fallback", "children": [{"type": "condition", "condition": "Door"},
                                               {"type": "action", "action": "Open"}]}})",
           R"({"actions": {"Open": {"pre": ["!Door"], "post": ["Door"]}}, "options": {"max_cubes": 3},
    "tree": {"type": "fallback", "children": [{"type": "condition", "condition": "Door"},
                                               {"type": "action", "action": "Open"}]}})",
           R"({"actions": {"Open": {"pre": ["!Door"], "post": ["Door"]}},
    "tree": {"type": "sequence", "children": [{"type": "condition", "condition": "Door"},
                                               {"type": "action", "action": "Open"}]}})",
           R"({"actions": {"Open": {"pre": ["!Door"], "post": ["Door"]}},
    "tree": {"type": "fallback", "children": [{"type": "condition", "condition": "!Door"},
                                               {"type": "action", "action": "Open"}]}})",
           R"({"conditions": ["Light"], "actions": {"Open": {"pre": ["!Door"], "post": ["Door"]}},
    "tree": {"type": "fallback", "children": [{"type": "condition", "condition": "Door"},
                                               {"type": "action", "action": "Open"}]}})",
           R"({"actions": {"Open": {"pre": ["!Door"], "post": ["Door"], "may_fail": true}},
    "tree": {"type": "fallback", "children": [{"type": "condition", "condition": "Door"},
                                               {"type": "action", "action": "Open"}]}})",
           R"({"actions": {"Open": {"pre": ["!Door"], "post": ["Door"], "post_fail": ["Jammed"]}},
    "tree": {"type": "fallback", "children": [{"type": "condition", "condition": "Door"},
                                               {"type": "action", "action": "Open"}]}})",
           R"({"actions": {"Open": {"pre": ["!Door"], "post": ["Door"]}},
    "options": {"semantics": "execution", "outcomes": "possible"},
    "tree": {"type": "fallback", "children": [{"type": "condition", "condition": "Door"},
                                               {"type": "action", "action": "Open"}]}})",
           R"({"actions": {"Open": {"pre": ["!Door"], "post": ["Door"]}}, "options": {"max_failures": 0},
    "tree": {"type": "fallback", "children": [{"type": "condition", "condition": "Door"},
                                               {"type": "action", "action": "Open"}]}})",
           R"({"actions": {"Open": {"pre": ["!Door"], "post": ["Door"]}}, "options": {"may_fail_all": true},
    "tree": {"type": "fallback", "children": [{"type": "condition", "condition": "Door"},
                                               {"type": "action", "action": "Open"}]}})"})
    EXPECT_NE(api::canonical_form(parse_ok(other)), key) << other;
  // the outcomes split entries too (the cache must not answer robust with nominal)
  const std::string exec = R"({"actions": {"Open": {"pre": ["!Door"], "post": ["Door"], "may_fail": true}},
    "tree": {"type": "action", "action": "Open"}, "options": {"semantics": "execution")";
  EXPECT_NE(api::canonical_form(parse_ok(exec + "}}")),
            api::canonical_form(parse_ok(exec + R"(, "outcomes": "robust"}})")));
  EXPECT_NE(api::canonical_form(parse_ok(exec + R"(, "outcomes": "robust"}})")),
            api::canonical_form(parse_ok(exec + R"(, "outcomes": "robust", "max_failures": 1}})")));
}

}  // namespace
}  // namespace cbt::test

namespace cbt::test {
namespace {

// The tree below `id` as text, node ids and fields its type ignores left out: two models that
// describe the same tree give the same text.
std::string tree_text(const Model& m, NodeId id) {
  const Node& n = m.nodes[id];
  std::string out = "(" + std::to_string(static_cast<int>(n.type));
  if (n.type == NodeType::action) out += " " + m.actions[n.action].name;
  if (n.type == NodeType::condition) out += (n.lit.positive ? " " : " !") + m.conditions[n.lit.cond];
  if (n.type == NodeType::repeat || n.type == NodeType::retry) out += " x" + std::to_string(n.count);
  if (n.type == NodeType::parallel) {  // the thresholds in effect (0 stands for the default)
    const std::size_t k = n.children.size(), m_of = n.success_threshold ? n.success_threshold : k;
    out +=
        " M" + std::to_string(m_of) + " F" + std::to_string(n.failure_threshold ? n.failure_threshold : k - m_of + 1);
  }
  for (NodeId c : n.children) out += " " + tree_text(m, c);
  return out + ")";
}

// The reader meets the fields in the order the document gives them; what it builds must
// not depend on that order (conditions and actions are numbered as if read section by section).
TEST(Request, KeyOrderDoesNotChangeTheModel) {
  const std::string ordered = R"({"conditions": ["Light"],
    "actions": {"Open": {"pre": ["!Door", "Key"], "post": ["Door"]}, "Lock": {"pre": ["Door"], "post": ["Bolt"]}},
    "tree": {"type": "sequence", "children": [
      {"type": "fallback", "children": [{"type": "condition", "condition": "Door"}, {"type": "action", "action": "Open"}]},
      {"type": "retry", "count": 2, "child": {"type": "action", "action": "Lock"}}]},
    "goal": ["Bolt", "Light"], "options": {"semantics": "execution"}})";
  const std::string reversed = R"({"options": {"semantics": "execution"}, "goal": ["Bolt", "Light"],
    "tree": {"children": [
      {"children": [{"condition": "Door", "type": "condition"}, {"action": "Open", "type": "action"}], "type": "fallback"},
      {"child": {"action": "Lock", "type": "action"}, "count": 2, "type": "retry"}], "type": "sequence"},
    "actions": {"Open": {"post": ["Door"], "pre": ["!Door", "Key"]}, "Lock": {"post": ["Bolt"], "pre": ["Door"]}},
    "conditions": ["Light"]})";
  const api::Request a = parse_ok(ordered), b = parse_ok(reversed);
  EXPECT_EQ(a.model.conditions, (std::vector<std::string>{"Light", "Door", "Key", "Bolt"}));
  EXPECT_EQ(b.model.conditions, a.model.conditions);
  ASSERT_EQ(b.model.actions.size(), 2u);
  EXPECT_EQ(b.model.actions[0].name, "Open");
  EXPECT_EQ(tree_text(b.model, 0), tree_text(a.model, 0));
  EXPECT_EQ(api::canonical_form(b), api::canonical_form(a));
  EXPECT_EQ(api::node_pointers(b.model)[4], "/tree/children/1");
  EXPECT_EQ(api::node_pointers(b.model)[5], "/tree/children/1/child");
}

// Generated trees of every node type, written as documents and read back, are the same trees.
TEST(Request, GeneratedDocumentsReadBackAsTheirModel) {
  for (std::uint32_t seed = 1; seed <= 200; ++seed) {
    bench::RandomParams p;
    p.nodes = 4 + seed % 60;
    p.conditions = 3 + seed % 9;
    p.decorator_share = seed % 2 ? 0.3 : 0;
    const Model m = bench::random_tree(seed, p);
    std::string doc = api::to_document(m).dump();
    doc.insert(doc.size() - 1, R"(,"options":{"semantics":"execution"})");
    const api::Request r = parse_ok(doc);
    EXPECT_EQ(r.model.conditions, m.conditions) << seed;
    ASSERT_EQ(r.model.actions.size(), m.actions.size()) << seed;
    for (std::size_t a = 0; a < m.actions.size(); ++a) {
      EXPECT_EQ(r.model.actions[a].pre, m.actions[a].pre) << seed;
      EXPECT_EQ(r.model.actions[a].post, m.actions[a].post) << seed;
    }
    EXPECT_EQ(r.model.goal, m.goal) << seed;
    EXPECT_EQ(tree_text(r.model, 0), tree_text(m, 0)) << seed;
  }
}

// A node's type may come after its children; its errors still come before theirs, and a node
// of an unknown type does not hide the errors inside it.
TEST(Request, ErrorsAreInDocumentOrderWithANodeBeforeItsChildren) {
  api::Problem p = parse_fail(R"({"tree": {"children": [{"type": "action", "action": 5},
      {"type": "condition", "condition": "1x"}], "type": "sequnce"}})");
  ASSERT_EQ(p.errors.size(), 3u) << api::to_body(p);
  EXPECT_EQ(p.errors[0].pointer, "/tree/type");
  EXPECT_EQ(p.errors[1].pointer, "/tree/children/0/action");
  EXPECT_EQ(p.errors[2].pointer, "/tree/children/1/condition");
  p = parse_fail(R"({"tree": {"children": [{"type": "action", "action": "A", "bogus": 1}],
      "name": [], "type": "fallback", "extra": {}}, "actions": {"A": {}}})");
  ASSERT_EQ(p.errors.size(), 3u) << api::to_body(p);
  EXPECT_EQ(p.errors[0].pointer, "/tree/name");
  EXPECT_EQ(p.errors[1].pointer, "/tree/extra");
  EXPECT_EQ(p.errors[2].pointer, "/tree/children/0/bogus");
  EXPECT_EQ(p.errors[2].detail, "unknown field 'bogus' for a node of type 'action'");
}

// Actions may be defined after the tree names them; an action that is never defined is named
// at its first node, once.
TEST(Request, ActionsMayComeAfterTheTree) {
  api::Request r = parse_ok(R"({"tree": {"type": "sequence", "children": [{"type": "action", "action": "B"},
      {"type": "action", "action": "A"}]}, "actions": {"A": {"post": ["x"]}, "B": {"pre": ["x"]}}})");
  ASSERT_EQ(r.model.actions.size(), 2u);
  EXPECT_EQ(r.model.actions[0].name, "A");
  EXPECT_EQ(r.model.actions[r.model.nodes[1].action].name, "B");
  api::Problem p = parse_fail(R"({"tree": {"type": "sequence", "children": [{"type": "action", "action": "C"},
      {"type": "action", "action": "C"}]}, "actions": {"A": {}}})");
  EXPECT_EQ(p.status, 422);
  ASSERT_EQ(p.errors.size(), 1u) << api::to_body(p);
  EXPECT_EQ(p.errors[0].pointer, "/tree/children/0/action");
  EXPECT_EQ(p.errors[0].detail, "unknown action 'C'");
}

}  // namespace
}  // namespace cbt::test

namespace cbt::test {
namespace {

TEST(Request, InitialStateIsReadAsACubeOverTheDocumentsConditions) {
  const std::string exec = R"(, "options": {"semantics": "execution"}})";
  api::Request r = parse_ok(R"({"conditions": ["a", "b"], "tree": {"type": "condition", "condition": "c"},
      "initial_state": {"c": false, "a": true})" +
                            exec);
  ASSERT_TRUE(r.initial_state);
  EXPECT_EQ(*r.initial_state, (Cube{lit_named(r.model, "a"), lit_named(r.model, "c", false)}));
  EXPECT_FALSE(parse_ok("{" + kTree + exec).initial_state);
  auto doc = [&](const std::string& state) { return R"({"initial_state": )" + state + ", " + kTree + exec; };
  expect_error(doc(R"({"y": true})"), 400, "/initial_state/y", "unknown condition 'y'");
  expect_error(doc(R"({"x": 1})"), 400, "/initial_state/x", "must be true or false, not number");
  expect_error(doc(R"(["x"])"), 400, "/initial_state", "must be an object mapping condition names to true or false");
  expect_error(doc(R"({"x": true, "x": false})"), 400, "/initial_state/x", "occurs more than once");
  EXPECT_TRUE(parse_ok(R"({"initial_state": {"x": true}, )" + kTree + "}").initial_state);  // plans
  api::Problem compare =
      parse_fail(R"({"initial_state": {"x": true}, )" + kTree + R"(, "options": {"semantics": "compare"}})");
  EXPECT_EQ(compare.status, 501);
  EXPECT_NE(compare.detail.find("not under \"compare\""), std::string::npos) << compare.detail;
}

TEST(Request, ExplainIsABooleanOfPlansOrExecution) {
  EXPECT_TRUE(parse_ok("{" + kTree + R"(, "options": {"semantics": "execution", "explain": true}})").options.explain);
  EXPECT_TRUE(parse_ok("{" + kTree + R"(, "options": {"explain": true}})").options.explain);
  expect_error("{" + kTree + R"(, "options": {"semantics": "execution", "explain": "yes"}})", 400, "/options/explain",
               "explain must be true or false");
  api::Problem compare = parse_fail("{" + kTree + R"(, "options": {"semantics": "compare", "explain": true}})");
  EXPECT_EQ(compare.status, 501);
  EXPECT_NE(compare.detail.find("\"explain\""), std::string::npos) << compare.detail;
}

// The check's answer depends on the state, max_witnesses and the node names it shows.
TEST(Request, CanonicalFormHoldsTheStateToCheck) {
  const std::string base = R"({"tree": {"type": "condition", "condition": "x", "name": "x?"},
      "options": {"semantics": "execution"}})";
  const std::string key = api::canonical_form(parse_ok(base));
  const std::string with = R"({"tree": {"type": "condition", "condition": "x", "name": "x?"},
      "initial_state": {"x": true}, "options": {"semantics": "execution"}})";
  EXPECT_NE(api::canonical_form(parse_ok(with)), key);
  std::string other = with;
  other.replace(other.find("\"x?\""), 4, "\"y?\"");
  EXPECT_NE(api::canonical_form(parse_ok(other)), api::canonical_form(parse_ok(with)));
  std::string fewer = with;
  fewer.replace(fewer.find("\"execution\"}"), 12, "\"execution\", \"max_witnesses\": 3}");
  EXPECT_NE(api::canonical_form(parse_ok(fewer)), api::canonical_form(parse_ok(with)));
  other = base;
  other.replace(other.find("\"x?\""), 4, "\"y?\"");
  EXPECT_EQ(api::canonical_form(parse_ok(other)), key);  // without a check, names do not matter
}

// The issue's two trees: BehaviorTree.CPP 4's answer by default, 3's under "btcpp_version": 3
// (a string or an integer), in JSON and in XML (BTCPP_format, the option over it); the
// version is part of the cache key.
std::string formula_of(const api::Request& req) {
  Options o = req.options;
  o.timeout_ms = kTestBudget.count();
  const Result r = solve(req.model, o);
  EXPECT_EQ(r.status, Status::solved);
  return api::render_formula(r.requirements.formula, req.model);
}

TEST(Request, BtcppVersionPicksTheRuntimeAndIsPartOfTheKey) {
  const std::string parallel = R"({"actions": {"Dock": {}, "OpenDoor": {"post": ["!B"]}}, "conditions": ["B"],
    "tree": {"type": "parallel", "success_threshold": 1, "children": [
      {"type": "repeat", "count": 2, "child": {"type": "action", "action": "Dock"}},
      {"type": "action", "action": "OpenDoor"}]}, "goal": ["!B"], "options": {"semantics": "execution")";
  const std::string reactive = R"({"actions": {"SetX": {"post": ["x"]}},
    "tree": {"type": "reactive_sequence", "children": [{"type": "condition", "condition": "!x"},
      {"type": "repeat", "count": 2, "child": {"type": "action", "action": "SetX"}}]},
    "options": {"semantics": "execution")";
  EXPECT_EQ(formula_of(parse_ok(parallel + "}}")), "true");
  EXPECT_EQ(formula_of(parse_ok(parallel + R"(, "btcpp_version": 3}})")), "!B");
  EXPECT_EQ(formula_of(parse_ok(reactive + R"(, "btcpp_version": "4"}})")), "false");
  EXPECT_EQ(formula_of(parse_ok(reactive + R"(, "btcpp_version": "3"}})")), "!x");
  EXPECT_NE(api::canonical_form(parse_ok(reactive + "}}")),
            api::canonical_form(parse_ok(reactive + R"(, "btcpp_version": 3}})")));
  EXPECT_EQ(parse_fail(reactive + R"(, "btcpp_version": 5}})").errors.at(0).pointer, "/options/btcpp_version");

  const std::string xml = R"(<root BTCPP_format="F" main_tree_to_execute="Main"><BehaviorTree ID="Main">
    <ReactiveSequence><NotX/><Repeat num_cycles="2"><SetX/></Repeat></ReactiveSequence></BehaviorTree>
    <TreeNodesModel><Action ID="SetX" pre="" post="x"/><Condition ID="NotX" literal="!x"/></TreeNodesModel></root>)";
  auto from_xml = [&](const char* format, const nlohmann::ordered_json& options) {
    std::string text = xml;
    text.replace(text.find('F'), 1, format);
    nlohmann::ordered_json extra = nlohmann::ordered_json::object();
    if (!options.empty()) extra["options"] = options;
    api::Parsed p = api::parse_btcpp(text, extra, api::Limits{}, {});
    EXPECT_TRUE(p.request) << api::to_body(p.problem);
    return p.request ? formula_of(*p.request) : std::string();
  };
  EXPECT_EQ(from_xml("4", {}), "false");
  EXPECT_EQ(from_xml("3", {}), "!x");
  EXPECT_EQ(from_xml("3", {{"btcpp_version", 4}}), "false");
  EXPECT_EQ(from_xml("4", {{"btcpp_version", "3"}}), "!x");
}

}  // namespace
}  // namespace cbt::test
