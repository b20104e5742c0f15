// BehaviorTree.CPP XML in (api/btcpp_xml.hpp): each built-in node and declared kind maps to
// the JSON document it stands for (same canonical form), every refusal names its line, hostile
// XML gets a bounded 4xx, and answers name XML nodes by line.
#include <gtest/gtest.h>

#include <pthread.h>

#include <chrono>
#include <random>

#include "api/btcpp_xml.hpp"
#include "api/document_writer.hpp"
#include "api/response.hpp"
#include "bench/generators.hpp"
#include "server/handlers.hpp"
#include "tests/support.hpp"

namespace cbt {
namespace {

// The largest time budget a request may ask for: reading is bounded by it (its own test is
// ReadingTheXmlSpendsTheTimeBudget), and the default's 10 s is short for the largest documents
// here under ThreadSanitizer on a loaded machine.
const api::Overrides& unhurried() {
  static const api::Overrides o = [] {
    api::Overrides v;
    v.set("timeout_ms", std::to_string(api::Limits{}.max_timeout_ms));
    return v;
  }();
  return o;
}

api::Parsed parse_xml(const std::string& xml, const api::Limits& limits = {}) {
  return api::parse_btcpp(xml, nlohmann::ordered_json(), limits, unhurried());
}

// The canonical form of what `xml` stands for, next to that of the JSON document `json`.
void expect_maps_to(const std::string& xml, const std::string& json) {
  const api::Parsed got = parse_xml(xml);
  ASSERT_TRUE(got.request) << xml << "\n" << api::to_body(got.problem);
  EXPECT_EQ(api::canonical_form(*got.request), api::canonical_form(test::parse_ok(json))) << xml;
}

// A file whose main tree is `body`, with a model for the leaves A, B (actions) and C (a condition).
std::string file(const std::string& body) {
  return R"(<root BTCPP_format="4">
  <BehaviorTree ID="Main">
    )" + body +
         R"(
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="A" pre="a" post="b !c"/>
    <Action ID="B" pre="" post="c"/>
    <Condition ID="C" literal="!b"/>
  </TreeNodesModel>
</root>)";
}

// The JSON of the same model around the tree `tree`, under the execution semantics.
std::string json(const std::string& tree) {
  return R"({"actions": {"A": {"pre": ["a"], "post": ["b", "!c"]}, "B": {"pre": [], "post": ["c"]}},
             "tree": )" +
         tree + R"(, "options": {"semantics": "execution"}})";
}

const std::string kA = R"({"type": "action", "action": "A"})";
const std::string kB = R"({"type": "action", "action": "B"})";
const std::string kC = R"({"type": "condition", "condition": "!b"})";

TEST(BtcppXml, EveryBuiltInNodeMapsToItsJsonNode) {
  for (auto [id, type] : {std::pair{"Sequence", "sequence"},
                          {"SequenceWithMemory", "sequence_with_memory"},
                          {"SequenceStar", "sequence_with_memory"},
                          {"ReactiveSequence", "reactive_sequence"},
                          {"Fallback", "fallback"},
                          {"FallbackStar", "fallback"},
                          {"ReactiveFallback", "reactive_fallback"}})
    expect_maps_to(file("<" + std::string(id) + "><A/><C/></" + id + ">"),
                   json(R"({"type": ")" + std::string(type) + R"(", "children": [)" + kA + "," + kC + "]}"));
  expect_maps_to(file("<Inverter><A/></Inverter>"), json(R"({"type": "inverter", "child": )" + kA + "}"));
  expect_maps_to(file("<ForceSuccess><A/></ForceSuccess>"), json(R"({"type": "force_success", "child": )" + kA + "}"));
  expect_maps_to(file("<ForceFailure><A/></ForceFailure>"), json(R"({"type": "force_failure", "child": )" + kA + "}"));
  expect_maps_to(file(R"(<Repeat num_cycles="3"><A/></Repeat>)"),
                 json(R"({"type": "repeat", "count": 3, "child": )" + kA + "}"));
  for (const char* retry : {"RetryUntilSuccessful", "RetryUntilSuccesful"})
    expect_maps_to(file("<" + std::string(retry) + R"( num_attempts="2"><A/></)" + retry + ">"),
                   json(R"({"type": "retry", "count": 2, "child": )" + kA + "}"));
  expect_maps_to(file("<Sequence><AlwaysSuccess/><AlwaysFailure/></Sequence>"),
                 json(R"({"type": "sequence", "children": [{"type": "always_success"}, {"type": "always_failure"}]})"));
  for (auto [id, type] : {std::pair{"IfThenElse", "if_then_else"}, {"WhileDoElse", "while_do_else"}})
    expect_maps_to(file("<" + std::string(id) + "><C/><A/><B/></" + id + ">"),
                   json(R"({"type": ")" + std::string(type) + R"(", "children": [)" + kC + "," + kA + "," + kB + "]}"));
  expect_maps_to(file("<ParallelAll><A/><C/></ParallelAll>"),
                 json(R"({"type": "parallel_all", "children": [)" + kA + "," + kC + "]}"));
  expect_maps_to(file(R"(<ParallelAll max_failures="2"><A/><C/></ParallelAll>)"),
                 json(R"({"type": "parallel_all", "max_failures": 2, "children": [)" + kA + "," + kC + "]}"));
  // explicit forms, names
  expect_maps_to(file(R"(<Control ID="Sequence" name="go"><Action ID="A" name="first"/><Condition ID="C"/></Control>)"),
                 json(R"({"type": "sequence", "children": [)" + kA + "," + kC + "]}"));
}

TEST(BtcppXml, ParallelThresholdsAreCountedAsBehaviorTreeCppCountsThem) {
  const std::string kids = "<A/><B/><C/>";
  auto parallel = [&](int m, int f) {
    return json(R"({"type": "parallel", "success_threshold": )" + std::to_string(m) + R"(, "failure_threshold": )" +
                std::to_string(f) + R"(, "children": [)" + kA + "," + kB + "," + kC + "]}");
  };
  expect_maps_to(file("<Parallel>" + kids + "</Parallel>"), parallel(3, 1));  // v4 defaults: all, 1
  expect_maps_to(file(R"(<Parallel success_count="2" failure_count="2">)" + kids + "</Parallel>"), parallel(2, 2));
  expect_maps_to(file(R"(<Parallel success_count="-1" failure_count="-2">)" + kids + "</Parallel>"), parallel(3, 2));
  expect_maps_to(file(R"(<Parallel threshold="2">)" + kids + "</Parallel>"), parallel(2, 2));  // v3: fail past k - M
}

TEST(BtcppXml, DeclaredKindsMapToTheirNodes) {
  const std::string models = R"(<root main_tree_to_execute="T">
  <BehaviorTree ID="T">
    <PipelineSequence><RateController hz="1.0"><A/></RateController><RecoveryNode><B/><A/></RecoveryNode></PipelineSequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Control ID="PipelineSequence" kind="sequence"/>
    <Decorator ID="RateController" kind="pass"/>
    <Control ID="RecoveryNode" kind="fallback"/>
    <Action ID="A" pre="a" post="b !c"/>
    <Action ID="B" pre="" post="c"/>
  </TreeNodesModel>
</root>)";
  expect_maps_to(models, json(R"({"type": "sequence", "children": [{"type": "repeat", "count": 1, "child": )" + kA +
                              R"(}, {"type": "fallback", "children": [)" + kB + "," + kA + "]}]}"));
}

// Every other declarable kind, from <TreeNodesModel> and from "node_kinds" (which wins), and
// Nav2's RecoveryNode, PipelineSequence and RoundRobin, declared by kind, map to the node types
// of those names with their ports; a port cbtreq cannot read is refused at its line.
TEST(BtcppXml, EveryDeclarableKindMapsToItsNodes) {
  const std::pair<const char*, std::string> kinds[] = {
      {"inverter", R"({"type": "inverter", "child": )" + kA + "}"},
      {"force_success", R"({"type": "force_success", "child": )" + kA + "}"},
      {"force_failure", R"({"type": "force_failure", "child": )" + kA + "}"}};
  for (const auto& [kind, tree] : kinds)
    expect_maps_to(
        R"(<root><BehaviorTree><Custom><A/></Custom></BehaviorTree><TreeNodesModel>
      <Decorator ID="Custom" kind=")" +
            std::string(kind) +
            R"("/><Action ID="A" pre="a" post="b !c"/><Action ID="B" pre="" post="c"/></TreeNodesModel></root>)",
        json(tree));
  expect_maps_to(R"(<root><BehaviorTree><Choose><C/><A/><B/></Choose></BehaviorTree><TreeNodesModel>
    <Control ID="Choose" kind="if_then_else"/><Action ID="A" pre="a" post="b !c"/><Action ID="B" pre="" post="c"/>
    <Condition ID="C" literal="!b"/></TreeNodesModel></root>)",
                 json(R"({"type": "if_then_else", "children": [)" + kC + "," + kA + "," + kB + "]}"));
  const std::string nav2 =
      R"(<root><BehaviorTree><RecoveryNode number_of_retries="2"><PipelineSequence><A/></PipelineSequence>
    <RoundRobin wrap_around="true"><B/><A/></RoundRobin></RecoveryNode></BehaviorTree>
    <TreeNodesModel><Control ID="RecoveryNode" kind="recovery"/><Control ID="PipelineSequence" kind="pipeline_sequence"/>
    <Control ID="RoundRobin" kind="round_robin"/><Action ID="A" pre="a" post="b !c"/>
    <Action ID="B" pre="" post="c"/></TreeNodesModel></root>)";
  expect_maps_to(nav2, json(R"({"type": "recovery", "number_of_retries": 2, "children": [
      {"type": "pipeline_sequence", "children": [)" +
                            kA + R"(]},
      {"type": "round_robin", "wrap_around": true, "children": [)" +
                            kB + "," + kA + "]}]}"));
  struct Bad {
    const char *from, *to;
    int line;
  };
  for (const auto& [from, to, line] : {Bad{"number_of_retries=\"2\"", "number_of_retries=\"-1\"", 1},
                                       Bad{"wrap_around=\"true\"", "wrap_around=\"yes\"", 2},
                                       Bad{"number_of_retries=\"2\"", "number_of_retries=\"{n}\"", 1}}) {
    std::string bad = nav2;
    bad.replace(bad.find(from), std::string_view(from).size(), to);
    const api::Parsed refused = parse_xml(bad);
    ASSERT_FALSE(refused.request) << bad;
    ASSERT_TRUE(refused.problem.errors.at(0).place) << to;
    EXPECT_EQ(refused.problem.errors.at(0).place->line, line) << to;
  }
  nlohmann::ordered_json doc = {
      {"btcpp_xml", nav2}, {"node_kinds", {{"RecoveryNode", "fallback"}}}, {"options", {{"semantics", "execution"}}}};
  const api::Parsed declared = api::parse_request(doc.dump(), {});
  ASSERT_TRUE(declared.request) << api::to_body(declared.problem);
  EXPECT_EQ(declared.request->model.nodes[0].type, NodeType::fallback);
  doc["node_kinds"]["RecoveryNode"] = "loop";
  EXPECT_EQ(api::parse_request(doc.dump(), {}).problem.errors.at(0).pointer, "/node_kinds/RecoveryNode");
}

TEST(BtcppXml, TheMainTreeIsNamedOrTheOnlyOneAndSubtreesExpandInPlace) {
  const std::string xml = R"(<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Twice"><Sequence><A/><SubTree ID="Leaf" remap="{x}"/></Sequence></BehaviorTree>
  <BehaviorTree ID="Main"><Fallback><SubTree ID="Twice"/><SubTree ID="Twice"/></Fallback></BehaviorTree>
  <BehaviorTree ID="Leaf"><B/></BehaviorTree>
  <TreeNodesModel><Action ID="A" pre="a" post="b !c"/><Action ID="B" pre="" post="c"/></TreeNodesModel>
</root>)";
  const std::string twice = R"({"type": "sequence", "children": [)" + kA + "," + kB + "]}";
  expect_maps_to(xml, json(R"({"type": "fallback", "children": [)" + twice + "," + twice + "]}"));
}

// Export, then read back: the same model (the canonical form, options aside, which XML does
// not carry), on random trees of both semantics with every node type, goals and assumptions.
TEST(BtcppXml, ExportReadsBackToTheSameModelOn200RandomTrees) {
  std::mt19937 rng(5);
  for (std::uint32_t i = 0; i < 200; ++i) {
    bench::RandomParams p;
    p.conditions = 1 + i % 9;
    p.nodes = 1 + (7 * i) % 40;
    p.decorator_share = i % 2 ? 0.3 : 0;
    p.btcpp_share = i % 4 == 1 ? 0.3 : 0;
    p.may_fail_share = i % 5 == 2 ? 0.5 : 0;
    Model m = bench::random_tree(70000 + i, p);
    if (i % 3 == 0 && !m.conditions.empty())
      m.assume = {{Lit{static_cast<CondId>(rng() % m.conditions.size()), rng() % 2 == 0}}};
    nlohmann::ordered_json doc = api::to_document(m);
    if (!m.assume.empty()) doc["assume"] = {{(m.assume[0][0].positive ? "" : "!") + m.conditions[m.assume[0][0].cond]}};
    doc["options"] = {{"semantics", i % 2 ? "execution" : "plans"}};
    const api::Request original = test::parse_ok(doc.dump());
    const std::string xml = api::to_btcpp(original);
    api::Overrides same;
    same.set("semantics", i % 2 ? "execution" : "plans");
    const api::Parsed back = api::parse_btcpp(xml, nlohmann::ordered_json(), {}, same);
    ASSERT_TRUE(back.request) << "tree " << i << "\n" << xml << "\n" << api::to_body(back.problem);
    EXPECT_EQ(api::canonical_form(*back.request), api::canonical_form(original)) << "tree " << i << "\n" << xml;
  }
}

// The first error's line, column and element, and its text contains `says`.
void expect_refused(const std::string& xml, int status, int line, const std::string& element, const std::string& says) {
  const api::Parsed p = parse_xml(xml);
  ASSERT_FALSE(p.request) << xml;
  EXPECT_EQ(p.problem.status, status) << api::to_body(p.problem);
  ASSERT_FALSE(p.problem.errors.empty()) << api::to_body(p.problem);
  const api::ProblemError& e = p.problem.errors[0];
  ASSERT_TRUE(e.place) << api::to_body(p.problem);
  EXPECT_EQ(e.pointer, "/btcpp_xml");
  EXPECT_EQ(e.place->line, line) << api::to_body(p.problem);
  EXPECT_EQ(e.place->element, element) << api::to_body(p.problem);
  EXPECT_NE(e.detail.find(says), std::string::npos) << e.detail;
  EXPECT_NE(p.problem.detail.find("line " + std::to_string(line)), std::string::npos) << p.problem.detail;
}

TEST(BtcppXml, EveryRefusalNamesItsLineAndElement) {
  // file(): the tree's root element is on line 3
  expect_refused(file(R"(<Timeout msec="10"><A/></Timeout>)"), 422, 3, "Timeout", "depends on a deadline");
  for (const char* timed : {"Delay", "RunOnce", "KeepRunningUntilFailure"})
    expect_refused(file("<" + std::string(timed) + "><A/></" + timed + ">"), 422, 3, timed,
                   "cannot be modelled exactly");
  for (const char* scripted : {"SetBlackboard", "ManualSelector"})
    expect_refused(file("<" + std::string(scripted) + "/>"), 422, 3, scripted, "cannot be modelled exactly");
  expect_refused(file("<Sequence>\n<A _skipIf=\"x > 1\"/><B/></Sequence>"), 422, 4, "A",
                 "_skipIf=\"x > 1\": `>` compares");
  expect_refused(file(R"(<Repeat num_cycles="{n}"><A/></Repeat>)"), 422, 3, "Repeat", "from the blackboard");
  expect_refused(file(R"(<Repeat num_cycles="-1"><A/></Repeat>)"), 422, 3, "Repeat", "forever");
  expect_refused(file(R"(<Repeat><A/></Repeat>)"), 422, 3, "Repeat", "needs num_cycles");
  expect_refused(file(R"(<Repeat num_cycles="2" speed="3"><A/></Repeat>)"), 422, 3, "Repeat", "no port 'speed'");
  expect_refused(file(R"(<Parallel success_count="4"><A/><B/></Parallel>)"), 422, 3, "Parallel", "from 1 to the 2");
  expect_refused(file(R"(<Parallel threshold="1" success_count="1"><A/><B/></Parallel>)"), 422, 3, "Parallel", "v3");
  expect_refused(file("<IfThenElse><C/><A/><B/><A/></IfThenElse>"), 422, 3, "IfThenElse",
                 "two or three children, not 4");
  expect_refused(file("<Inverter><A/><B/></Inverter>"), 422, 3, "Inverter", "exactly one child, not 2");
  expect_refused(file(R"(<ParallelAll max_failures="3"><A/><B/></ParallelAll>)"), 422, 3, "ParallelAll",
                 "from 1 to the 2");
  expect_refused(file("<Custom><A/></Custom>"), 422, 3, "Custom", "kind=");
  expect_refused(file(R"(<SubTree ID="Nowhere"/>)"), 422, 3, "SubTree", "no <BehaviorTree ID=\"Nowhere\">");
  expect_refused(file("<Sequence><A/>\n<Unknown1/><Unknown2/><Unknown1/></Sequence>"), 422, 4, "Unknown1",
                 "no model for the leaf 'Unknown1'");
  const api::Parsed both = parse_xml(file("<Sequence><A/>\n<Unknown1/><Unknown2/><Unknown1/></Sequence>"));
  EXPECT_EQ(both.problem.errors.size(), 2u) << api::to_body(both.problem);  // every ID once, all at once
  const api::Parsed typo = parse_xml(R"(<root BTCPP_format="4"><BehaviorTree ID="Main">
    <Sequence><OpenDoor/><OpneDoor/></Sequence></BehaviorTree>
    <TreeNodesModel><Action ID="OpenDoor" post="Open"/></TreeNodesModel></root>)");
  ASSERT_EQ(typo.problem.errors.size(), 1u) << api::to_body(typo.problem);  // a typo: the modelled ID meant
  EXPECT_EQ(typo.problem.errors[0].detail.rfind("no model for the leaf 'OpneDoor' (did you mean 'OpenDoor'?): ", 0), 0u)
      << typo.problem.errors[0].detail;
  const api::Parsed bad_literal = parse_xml(R"(<root><BehaviorTree>
    <Open/></BehaviorTree><TreeNodesModel>
    <Action ID="Open" pre="1bad"/></TreeNodesModel></root>)");
  ASSERT_FALSE(bad_literal.request);
  EXPECT_EQ(bad_literal.problem.errors.at(0).place->line, 3);  // the model entry's
  EXPECT_EQ(bad_literal.problem.errors.at(0).place->element, "Action");
}

TEST(BtcppXml, TheDocumentsShapeIsChecked) {
  expect_refused("<tree/>", 400, 1, "tree", "must be <root>");
  expect_refused(
      "<root>\n<BehaviorTree ID=\"A\"><A/></BehaviorTree>\n<BehaviorTree ID=\"B\"><A/></BehaviorTree></root>", 400, 1,
      "root", "several <BehaviorTree>s");
  expect_refused("<root main_tree_to_execute=\"X\"><BehaviorTree ID=\"A\"><A/></BehaviorTree></root>", 400, 1, "root",
                 "names \"X\"");
  expect_refused("<root>\n<BehaviorTree ID=\"A\"><A/><A/></BehaviorTree></root>", 400, 2, "BehaviorTree",
                 "exactly one node");
  expect_refused("<root>\n<Extra/></root>", 400, 2, "Extra", "unknown element <Extra>");
  expect_refused("<root>\n <include path=\"other.xml\"/><BehaviorTree><A/></BehaviorTree></root>", 422, 2, "include",
                 "reads no files");
  // an end tag that closes no open element: placed at the element left open, the end tag named
  expect_refused("<root>\n<BehaviorTree ID=\"A\">\n <Sequence><A/>\n</BehaviorTree></root>", 400, 3, "",
                 "the end tag </BehaviorTree> at line 4, column 1 does not close <Sequence>, left open here");
  expect_refused("<root>\n<BehaviorTree ID=\"A\"><Sequence a=\">\"><A/><!-- <B> -->", 400, 2, "",
                 "the text ends before the end tag of <Sequence>");
  expect_refused("<root>\n<BehaviorTree ID=\"A\"><Sequence><A/></Sequence></BehaviorTree></root>\n</extra>", 400, 3, "",
                 "the end tag </extra> closes no open element");
  expect_refused("<root/>\n<root/>", 400, 2, "root", "a second top-level element");
  expect_refused("<root>\n<BehaviorTree ID=\"A\" ID=\"B\"><A/></BehaviorTree></root>", 400, 2, "BehaviorTree",
                 "the attribute ID occurs twice in one element");
}

TEST(BtcppXml, ACycleOfSubtreesIsNamed) {
  expect_refused(R"(<root main_tree_to_execute="A">
  <BehaviorTree ID="A"><Sequence><SubTree ID="B"/></Sequence></BehaviorTree>
  <BehaviorTree ID="B"><SubTree ID="A"/></BehaviorTree>
</root>)",
                 422, 3, "SubTree", "a cycle of subtrees: A -> B -> A");
}

TEST(BtcppXml, HostileXmlGetsABoundedClientError) {
  auto quick = [](const std::string& xml, int status, const std::string& says, const api::Limits& limits = {}) {
    const auto start = std::chrono::steady_clock::now();
    const api::Parsed p = parse_xml(xml, limits);
    EXPECT_LT(std::chrono::steady_clock::now() - start, test::kSlowdown * std::chrono::seconds(20)) << says;
    ASSERT_FALSE(p.request);
    EXPECT_EQ(p.problem.status, status) << api::to_body(p.problem);
    EXPECT_NE(api::to_body(p.problem).find(says), std::string::npos) << api::to_body(p.problem);
  };
  // 100,000 levels of elements, unclosed: parsed without recursion to the end of the text,
  // where the end tags are missing; 40,000 closed: parsed, then the depth limit
  std::string deep = "<root><BehaviorTree>";
  for (int i = 0; i < 100'000; ++i) deep += "<Inverter>";
  quick(deep, 400,
        "first at line 1, column " + std::to_string(deep.size() - 9) +
            ": the text ends before the end tag of <Inverter>");
  std::string closed = "<root><BehaviorTree>";
  for (int i = 0; i < 40'000; ++i) closed += "<Inverter>";
  closed += "<AlwaysSuccess/>";
  for (int i = 0; i < 40'000; ++i) closed += "</Inverter>";
  quick(closed + "</BehaviorTree></root>", 422, "the tree is deeper than 1000 levels");
  // an entity attack: pugixml expands no DTD entity, so &lol3; stays text
  quick(R"(<?xml version="1.0"?><!DOCTYPE lolz [<!ENTITY lol "lol"><!ENTITY lol2 "&lol;&lol;&lol;&lol;&lol;">
<!ENTITY lol3 "&lol2;&lol2;&lol2;&lol2;&lol2;">]><root><BehaviorTree><A name="&lol3;"/></BehaviorTree></root>)",
        422, "no model for the leaf 'A'");
  quick("<root><BehaviorTree><A name=\"" + std::string(900'000, 'x') + "\"/></BehaviorTree></root>", 422,
        "no model for the leaf 'A'");
  // 30 levels of subtrees, each twice the one below: 2^30 leaves
  std::string doubling = R"(<root main_tree_to_execute="T0">)";
  for (int i = 0; i < 30; ++i)
    doubling += "<BehaviorTree ID=\"T" + std::to_string(i) + "\"><Sequence><SubTree ID=\"T" + std::to_string(i + 1) +
                "\"/><SubTree ID=\"T" + std::to_string(i + 1) + "\"/></Sequence></BehaviorTree>";
  doubling += R"(<BehaviorTree ID="T30"><AlwaysSuccess/></BehaviorTree></root>)";
  // its node pointers pass the reply limit first (100,000 nodes 30 levels down); past a larger
  // one, the node limit
  quick(doubling, 422, "the tree's node pointers take");
  api::Limits roomy;
  roomy.max_reply_bytes = 1u << 30;
  quick(doubling, 422, "more than 100000 nodes (the limit), counting every copy of a subtree", roomy);
  // a chain of 15,000 subtrees (930 KB), each only the SubTree of the next: no level of its own
  std::string chain = R"(<root main_tree_to_execute="T0">)";
  for (int i = 0; i < 15'000; ++i)
    chain += "<BehaviorTree ID=\"T" + std::to_string(i) + "\"><SubTree ID=\"T" + std::to_string(i + 1) +
             "\"/></BehaviorTree>";
  chain += R"(<BehaviorTree ID="T15000"><AlwaysSuccess/></BehaviorTree></root>)";
  quick(chain, 422, "subtrees nested more than 1000 deep");
  // one line of 50,000 elements (800 KB, within the body limit): the columns are found in one pass
  std::string line = "<root><BehaviorTree><Sequence>";
  for (int i = 0; i < 50'000; ++i) line += "<AlwaysSuccess/>";
  quick(line + "<Nope/></Sequence></BehaviorTree></root>", 422, "\"column\": " + std::to_string(31 + 16 * 50'000));
  api::Limits small;
  small.max_depth = 5;
  const api::Parsed deep_subtrees = parse_xml(doubling, small);
  EXPECT_EQ(deep_subtrees.problem.status, 422);
  EXPECT_NE(deep_subtrees.problem.detail.find("deeper than 5 levels"), std::string::npos)
      << deep_subtrees.problem.detail;
}

// <include>s over HTTP: the files come in "btcpp_includes"; a path named many times is parsed
// once (its trees registered once, as BehaviorTree.CPP registers them again over the first), a
// path that includes itself is a cycle, and the texts parsed for one request are held to the
// body limit together.
TEST(BtcppXml, IncludesAreParsedOnceAndHeldToTheBodyLimit) {
  const std::string models = R"(<root><BehaviorTree ID="Sub"><A/></BehaviorTree><TreeNodesModel>
    <Action ID="A" pre="a" post="b"/></TreeNodesModel></root>)";
  auto with_includes = [](int times, const std::string& path) {
    std::string xml = R"(<root main_tree_to_execute="Main">)";
    for (int i = 0; i < times; ++i) xml += "<include path=\"" + path + "\"/>";
    return xml + R"(<BehaviorTree ID="Main"><SubTree ID="Sub"/></BehaviorTree></root>)";
  };
  auto parse = [](const std::string& xml, const nlohmann::ordered_json& files, const api::Limits& limits = {}) {
    nlohmann::ordered_json doc = {{"btcpp_xml", xml}, {"btcpp_includes", files}};
    return api::parse_request(doc.dump(), limits);
  };
  const api::Parsed once = parse(with_includes(1, "m.xml"), {{"m.xml", models}});
  ASSERT_TRUE(once.request) << api::to_body(once.problem);
  for (int times : {2, 64, 500}) {
    const api::Parsed many = parse(with_includes(times, "m.xml"), {{"m.xml", models}});
    ASSERT_TRUE(many.request) << times << api::to_body(many.problem);
    EXPECT_EQ(api::canonical_form(*many.request), api::canonical_form(*once.request)) << times;
  }
  // a file that includes itself, and two that include each other
  const std::string self = R"(<root><include path="m.xml"/></root>)";
  for (const nlohmann::ordered_json& files :
       {nlohmann::ordered_json{{"m.xml", self}},
        nlohmann::ordered_json{{"m.xml", R"(<root><include path="n.xml"/></root>)"}, {"n.xml", self}}}) {
    const api::Parsed cycle = parse(with_includes(1, "m.xml"), files);
    ASSERT_FALSE(cycle.request);
    EXPECT_EQ(cycle.problem.status, 422);
    EXPECT_NE(api::to_body(cycle.problem).find("includes itself (a cycle of includes)"), std::string::npos)
        << api::to_body(cycle.problem);
  }
  // three different files of 400 bytes each under a body limit of 1,000 (the body holds them
  // escaped, so the limit here is the texts', not the JSON's)
  nlohmann::ordered_json files = nlohmann::ordered_json::object();
  std::string xml = R"(<root main_tree_to_execute="Main">)";
  for (int i = 0; i < 3; ++i) {
    const std::string path = "f" + std::to_string(i) + ".xml";
    files[path] = "<root><!--" + std::string(380, 'x') + "--></root>";
    xml += "<include path=\"" + path + "\"/>";
  }
  xml += R"(<BehaviorTree ID="Main"><AlwaysSuccess/></BehaviorTree></root>)";
  api::Limits small;
  small.max_body_bytes = 1'000;
  const api::Parsed big = parse_btcpp(xml, {{"btcpp_includes", files}}, small, {});
  ASSERT_FALSE(big.request);
  EXPECT_EQ(big.problem.status, 413);
  EXPECT_NE(big.problem.detail.find("the XML and the files it includes have"), std::string::npos) << big.problem.detail;
}

// The body limit is the XML's: a 3 KB file under a 4,000-byte limit whose subtrees expand to
// 1,623 nodes (about 60 KB of JSON) is read, not refused for the size of the document it
// stands for.
TEST(BtcppXml, TheBodyLimitIsTheXmlsNotTheExpandedDocuments) {
  std::string xml = R"(<root BTCPP_format="4" main_tree_to_execute="Main"><BehaviorTree ID="Block"><Sequence>)";
  for (int i = 0; i < 100; ++i) xml += "<AlwaysSuccess/>";
  xml += R"(</Sequence></BehaviorTree><BehaviorTree ID="Main"><Inverter><Inverter><Fallback>)";
  for (int i = 0; i < 4; ++i)
    xml +=
        R"(<Sequence><SubTree ID="Block"/><SubTree ID="Block"/><SubTree ID="Block"/><SubTree ID="Block"/></Sequence>)";
  xml += "</Fallback></Inverter></Inverter></BehaviorTree></root>";
  ASSERT_LT(xml.size(), 3'000u);
  api::Limits limits;
  limits.max_body_bytes = 4'000;
  const api::Parsed p = parse_xml(xml, limits);
  ASSERT_TRUE(p.request) << api::to_body(p.problem);
  EXPECT_EQ(p.request->model.nodes.size(), 3u + 4u * (1u + 4u * 101u));
}

// Subtrees nested nearly as deep as the largest --max-depth allows are read on a stack of
// 512 KB: the expansion does not recurse (a recursive one overflowed a worker's 8 MB at about
// 7,900 levels and the process died). Under the sanitizers, 3,000 levels (the chain's
// pointers, which grow with the square of its depth, stay within their memory).
TEST(BtcppXml, SubtreesNestedTenThousandDeepAreRead) {
  constexpr int kLevels = test::kSlowdown == 1 ? 9'500 : 3'000;
  std::string xml = R"(<root BTCPP_format="4" main_tree_to_execute="D0">)";
  for (int i = 0; i < kLevels; ++i)
    xml += "<BehaviorTree ID=\"D" + std::to_string(i) + "\"><Inverter><SubTree ID=\"D" + std::to_string(i + 1) +
           "\"/></Inverter></BehaviorTree>";
  xml += "<BehaviorTree ID=\"D" + std::to_string(kLevels) + "\"><AlwaysSuccess/></BehaviorTree></root>";
  api::Limits limits;
  limits.max_depth = 10'000;
  limits.max_reply_bytes = std::size_t{1} << 30;  // the chain's pointers take 270 MB at 9,500 levels
  api::Parsed p;
  pthread_attr_t attr;
  pthread_attr_init(&attr);
  pthread_attr_setstacksize(&attr, 512u << 10);
  struct Job {
    const std::string* xml;
    const api::Limits* limits;
    api::Parsed* out;
  } job{&xml, &limits, &p};
  pthread_t thread;
  ASSERT_EQ(pthread_create(
                &thread, &attr,
                [](void* arg) -> void* {
                  Job* j = static_cast<Job*>(arg);
                  *j->out = parse_xml(*j->xml, *j->limits);
                  return nullptr;
                },
                &job),
            0);
  pthread_join(thread, nullptr);
  pthread_attr_destroy(&attr);
  ASSERT_TRUE(p.request) << api::to_body(p.problem);
  EXPECT_EQ(p.request->model.nodes.size(), static_cast<std::size_t>(kLevels) + 1);
}

// A key twice in one object of a document that carries XML is the 400 the document reader
// gives any document, at the key's pointer: never the last value silently (here `"pre": []`
// would turn R from ObjectFunctioning into true).
TEST(BtcppXml, ARepeatedKeyBesideTheXmlIsRefused) {
  const std::string xml = file("<Sequence><A/><B/></Sequence>");
  for (const auto& [fields, pointer] : std::vector<std::pair<std::string, std::string>>{
           {R"("actions": {"A": {"pre": ["a"], "post": [], "pre": []}})", "/actions/A/pre"},
           {R"("actions": {"A": {"pre": []}, "A": {"pre": ["a"]}})", "/actions/A"},
           {R"("goal": ["b"], "goal": [])", "/goal"},
           {R"("assume": [["a"], ["b"]], "options": {"semantics": "plans", "semantics": "execution"})",
            "/options/semantics"},
           {R"("node_kinds": {"C": {"condition": "b", "condition": "!b"}})", "/node_kinds/C/condition"}}) {
    nlohmann::ordered_json x = xml;
    const std::string doc = "{\"btcpp_xml\": " + x.dump() + ", " + fields + "}";
    const api::Parsed p = api::parse_request(doc, {});
    ASSERT_FALSE(p.request) << fields;
    EXPECT_EQ(p.problem.status, 400) << fields;
    ASSERT_FALSE(p.problem.errors.empty()) << fields;
    EXPECT_EQ(p.problem.errors[0].pointer, pointer) << fields;
    EXPECT_NE(p.problem.errors[0].detail.find("occurs more than once in this object"), std::string::npos);
  }
  // "btcpp_xml" itself twice
  const nlohmann::ordered_json x = xml;
  const api::Parsed twice =
      api::parse_request("{\"btcpp_xml\": " + x.dump() + ", \"btcpp_xml\": " + x.dump() + "}", {});
  ASSERT_FALSE(twice.request);
  EXPECT_EQ(twice.problem.errors.at(0).pointer, "/btcpp_xml");
}

// The document beside the XML is read by the request's own JSON reader: a key is a key however
// it is escaped, nesting is the depth limit's (nlohmann's DOM read stopped at 64 levels and
// called "btcpp\u005fxml" an unknown field), a syntax error has its line and column, and
// reading is linear (nlohmann's ordered_map finds each key by a scan: 80,000 actions took 7.5 s).
TEST(BtcppXml, TheFieldsBesideTheXmlAreReadByTheRequestsReader) {
  const nlohmann::ordered_json xml = file("<Sequence><A/><B/></Sequence>");
  const std::string models = R"("actions": {"A": {"pre": ["a"], "post": ["b"]}, "B": {"pre": ["b"], "post": []}})";
  const api::Parsed plain = api::parse_request("{\"btcpp_xml\": " + xml.dump() + ", " + models + "}", {}, unhurried());
  ASSERT_TRUE(plain.request) << api::to_body(plain.problem);
  const api::Parsed escaped =
      api::parse_request("{" + models + ", \"btcpp\\u005fxml\": " + xml.dump() + "}", {}, unhurried());
  ASSERT_TRUE(escaped.request) << api::to_body(escaped.problem);
  EXPECT_EQ(api::canonical_form(*escaped.request), api::canonical_form(*plain.request));

  const std::string deep = std::string(300, '[') + std::string(300, ']');
  const api::Parsed nested =
      api::parse_request("{\"btcpp_xml\": " + xml.dump() + ", \"x\": " + deep + "}", {}, unhurried());
  ASSERT_FALSE(nested.request);
  EXPECT_EQ(nested.problem.status, 400);
  EXPECT_EQ(nested.problem.errors.at(0).pointer, "/x");
  api::Limits shallow;
  shallow.max_depth = 100;
  const api::Parsed too_deep =
      api::parse_request("{\"btcpp_xml\": " + xml.dump() + ", \"x\": " + deep + "}", shallow, unhurried());
  ASSERT_FALSE(too_deep.request);
  EXPECT_EQ(too_deep.problem.status, 422);
  EXPECT_NE(api::to_body(too_deep.problem).find("nests deeper than 201 levels"), std::string::npos);

  const api::Parsed broken =
      api::parse_request("{\"btcpp_xml\": " + xml.dump() + ",\n \"goal\": [tru]}", {}, unhurried());
  ASSERT_FALSE(broken.request);
  EXPECT_EQ(broken.problem.status, 400);
  EXPECT_NE(api::to_body(broken.problem).find("line 2, column"), std::string::npos) << api::to_body(broken.problem);

  std::string many = "{\"btcpp_xml\": " + xml.dump() + ", " + models.substr(0, models.size() - 1);
  for (int i = 0; i < 300'000; ++i) many += ", \"K" + std::to_string(i) + "\": {\"pre\": [], \"post\": []}";
  api::Limits large;
  large.max_body_bytes = many.size() + 1;
  const auto start = std::chrono::steady_clock::now();
  const api::Parsed wide = api::parse_request(many + "}}", large);
  EXPECT_LT(std::chrono::steady_clock::now() - start, test::kSlowdown * std::chrono::seconds(20));
  ASSERT_TRUE(wide.request) << api::to_body(wide.problem);
  EXPECT_EQ(wide.request->model.actions.size(), 300'002u);
}

// Reading the XML and expanding its subtrees spend the request's time budget, as the options
// beside the XML or the overrides set it: 99,000 nodes are read in tens of milliseconds, not
// within 1 ms, and a 504 says so instead of going on to the end (a 60 KB file of subtrees took
// 1.4-1.6 s under a 200 ms budget).
TEST(BtcppXml, ReadingTheXmlSpendsTheTimeBudget) {
  const std::string leaf =
      "<Inverter><Inverter><Inverter><Inverter><AlwaysSuccess/></Inverter></Inverter></Inverter></Inverter>";
  std::string xml = R"(<root BTCPP_format="4" main_tree_to_execute="Main"><BehaviorTree ID="Leaf">)" + leaf +
                    R"(</BehaviorTree><BehaviorTree ID="Block"><Sequence>)";
  for (int i = 0; i < 90; ++i) xml += R"(<SubTree ID="Leaf"/>)";
  xml += R"(</Sequence></BehaviorTree><BehaviorTree ID="Main"><Sequence>)";
  for (int i = 0; i < 219; ++i) xml += R"(<SubTree ID="Block"/>)";
  xml += "</Sequence></BehaviorTree></root>";
  api::Limits limits;
  limits.max_horizon = 1'000'000;
  auto parse = [&](std::uint64_t in_document, const std::string& override_ms) {
    nlohmann::ordered_json extra = {{"options", {{"timeout_ms", in_document}}}};
    api::Overrides o;
    if (!override_ms.empty()) o.set("timeout_ms", override_ms);
    return api::parse_btcpp(xml, extra, limits, o);
  };
  const api::Parsed generous = parse(test::kTestBudget.count(), "");
  ASSERT_TRUE(generous.request) << api::to_body(generous.problem);
  EXPECT_EQ(generous.request->model.nodes.size(), 1u + 219u * (1u + 90u * 5u));
  for (const auto& [in_document, override_ms] :
       std::vector<std::pair<std::uint64_t, std::string>>{{1, ""}, {test::kTestBudget.count(), "1"}}) {
    const api::Parsed p = parse(in_document, override_ms);
    ASSERT_FALSE(p.request);
    EXPECT_EQ(p.problem.status, 504);
    EXPECT_NE(api::to_body(p.problem).find("the XML was not read within the time budget of 1 ms"), std::string::npos)
        << api::to_body(p.problem);
  }
  const nlohmann::ordered_json none;
  EXPECT_EQ(api::time_budget(none, limits, {}), Options{}.timeout_ms);
  EXPECT_EQ(api::time_budget({{"options", {{"timeout_ms", 5000}}}}, limits, {}), 5000u);
  EXPECT_EQ(api::time_budget({{"options", {{"timeout_ms", 1u << 30}}}}, limits, {}), limits.max_timeout_ms);
  EXPECT_EQ(api::time_budget({{"options", {{"timeout_ms", "soon"}}}}, limits, {}), Options{}.timeout_ms);
  api::Overrides o;
  o.set("timeout_ms", "700");
  EXPECT_EQ(api::time_budget({{"options", {{"timeout_ms", 5000}}}}, limits, o), 700u);
}

// Character references to what XML 1.0 holds no character for (surrogates, past U+10FFFF,
// C0 controls but tab, newline and return), and bytes that are not UTF-8, are a 400 at their
// line and column: the parser would decode them into names no answer can hold (a 500 when the
// answer was written). A reference in a comment is no reference; &#xE9; is é.
TEST(BtcppXml, CharacterReferencesMustNameCharacters) {
  auto xml = [](const std::string& name) {
    return "<root BTCPP_format=\"4\"><BehaviorTree ID=\"Main\">\n  <Sequence name=\"a" + name +
           "b\"><AlwaysSuccess/></Sequence></BehaviorTree><!-- &#xD800; --></root>";
  };
  for (const char* bad : {"&#xD800;", "&#xdfff;", "&#55296;", "&#x110000;", "&#1114112;", "&#x1;", "&#0;", "&#x0B;",
                          "&#99999999999999999999;", "\xff", "\xed\xa0\x80", "\xc0\xaf"}) {
    const api::Parsed p = parse_xml(xml(bad));
    ASSERT_FALSE(p.request) << bad;
    EXPECT_EQ(p.problem.status, 400) << bad;
    ASSERT_FALSE(p.problem.errors.empty());
    ASSERT_TRUE(p.problem.errors[0].place) << bad;
    EXPECT_EQ(p.problem.errors[0].place->line, 2) << bad;
    EXPECT_EQ(p.problem.errors[0].place->column, 20) << bad;
    EXPECT_TRUE(nlohmann::json::accept(api::to_body(p.problem))) << bad;
  }
  for (const auto& [ref, name] : std::vector<std::pair<std::string, std::string>>{{"&#xE9;",
                                                                                   "a\xc3\xa9"
                                                                                   "b"},
                                                                                  {"&#9;", "a\tb"},
                                                                                  {"&#x10FFFF;",
                                                                                   "a\xf4\x8f\xbf\xbf"
                                                                                   "b"},
                                                                                  {"&#65;", "aAb"}}) {
    const api::Parsed p = parse_xml(xml(ref));
    ASSERT_TRUE(p.request) << ref << api::to_body(p.problem);
    EXPECT_EQ(p.request->node_names.at(0), name) << ref;
    EXPECT_NO_THROW((void)api::validation_document(*p.request).dump(2)) << ref;
  }
}

// An attribute twice in one element is a 400 at the element's line and column, found in one
// pass (tinyxml2 checked each attribute against the earlier ones: 143,000 in 1 MB took 41-70 s;
// pugixml keeps both); 90,000 attributes in 1 MB and 500,000 unclosed tags are answered, not
// hung on (the guard is a hang's, not a speed claim).
TEST(BtcppXml, AttributesAreReadInOnePass) {
  auto with = [](std::size_t n, const std::string& last) {
    std::string e = "<AlwaysSuccess";
    for (std::size_t i = 0; i < n; ++i) e += " a" + std::to_string(i) + "=\"v\"";
    return R"(<root BTCPP_format="4"><BehaviorTree ID="Main">)"
           "\n  <Sequence>" +
           e + last + "/></Sequence></BehaviorTree></root>";
  };
  const api::Parsed many = parse_xml(with(300, ""));
  ASSERT_FALSE(many.request);
  EXPECT_EQ(many.problem.status, 422);  // read: AlwaysSuccess has no such ports
  EXPECT_NE(api::to_body(many.problem).find("AlwaysSuccess has no port 'a299'"), std::string::npos);
  for (const std::string& last : {std::string(" a0=\"w\""), std::string(" a7='>'")}) {
    const api::Parsed p = parse_xml(with(300, last));
    ASSERT_FALSE(p.request);
    EXPECT_EQ(p.problem.status, 400) << last;
    ASSERT_FALSE(p.problem.errors.empty());
    EXPECT_NE(p.problem.errors[0].detail.find("occurs twice in one element"), std::string::npos)
        << p.problem.errors[0].detail;
    ASSERT_TRUE(p.problem.errors[0].place);
    EXPECT_EQ(p.problem.errors[0].place->line, 2);
    EXPECT_EQ(p.problem.errors[0].place->column, 13);
  }
  for (const std::string& hostile : {with(90'000, " a1=\"\""), std::string("<root>") + std::string(500'000, '<')}) {
    const auto start = std::chrono::steady_clock::now();
    const api::Parsed p = parse_xml(hostile);
    EXPECT_FALSE(p.request);
    EXPECT_EQ(p.problem.status, 400);
    EXPECT_LT(std::chrono::steady_clock::now() - start, test::kSlowdown * std::chrono::seconds(20));
  }
}

TEST(BtcppXml, AJsonDocumentCarriesTheXmlAndTheRestAndWins) {
  nlohmann::ordered_json doc = {
      {"btcpp_xml", file("<Sequence><A/><Other/><Check/></Sequence>")},
      {"actions", {{"A", {{"pre", nlohmann::ordered_json::array()}, {"post", {"a"}}}}, {"Other", {{"pre", {"a"}}}}}},
      {"node_kinds", {{"Check", {{"condition", "b"}}}}},
      {"goal", {"a"}},
      {"options", {{"semantics", "plans"}}}};
  const api::Parsed p = api::parse_request(doc.dump(), {});
  ASSERT_TRUE(p.request) << api::to_body(p.problem);
  EXPECT_EQ(p.request->options.semantics, Semantics::plans);  // the document's options name one
  const Model& m = p.request->model;
  EXPECT_TRUE(m.actions[0].pre.empty());  // the JSON's A, not the XML's
  ASSERT_EQ(m.nodes.size(), 4u);
  EXPECT_EQ(m.nodes[3].type, NodeType::condition);
  EXPECT_EQ(m.conditions[m.nodes[3].lit.cond], "b");
  EXPECT_EQ(p.request->node_lines, (std::vector<int>{3, 3, 3, 3}));
  doc["actions"]["Other"]["pre"] = {"!!a"};
  const api::Parsed bad = api::parse_request(doc.dump(), {});
  ASSERT_FALSE(bad.request);
  EXPECT_EQ(bad.problem.errors.at(0).pointer, "/actions/Other/pre/0");  // the JSON's own field
  EXPECT_FALSE(bad.problem.errors[0].place);
  // the limit is the XML's, not that of the JSON around it (quotes and newlines escaped)
  api::Limits small;
  small.max_body_bytes = 2000;
  std::string quoted = file("<Sequence><A/></Sequence>") + "<!--";
  while (quoted.size() < 1900) quoted += "\"\n";
  quoted += "-->";
  nlohmann::ordered_json escaped = {{"btcpp_xml", quoted}};
  ASSERT_GT(escaped.dump().size(), small.max_body_bytes);
  EXPECT_TRUE(api::parse_request(escaped.dump(), small).request)
      << api::to_body(api::parse_request(escaped.dump(), small).problem);
  escaped["btcpp_xml"] = quoted + std::string(200, ' ');
  EXPECT_EQ(api::parse_request(escaped.dump(), small).problem.status, 413);
  doc["btcpp_xml"] = 3;
  EXPECT_EQ(api::parse_request(doc.dump(), {}).problem.errors.at(0).pointer, "/btcpp_xml");
  doc["btcpp_xml"] = file("<A/>");
  doc["tree"] = nlohmann::ordered_json::parse(kA);
  EXPECT_EQ(api::parse_request(doc.dump(), {}).problem.errors.at(0).pointer, "/tree");
}

TEST(BtcppXml, AnswersNameXmlNodesByLine) {
  const std::string xml = R"(<root>
  <BehaviorTree>
    <Fallback name="get in">
      <IsOpen/>
      <Sequence>
        <OpenDoor/>
        <IsOpen/>
      </Sequence>
    </Fallback>
  </BehaviorTree>
  <TreeNodesModel>
    <Condition ID="IsOpen" literal="Open"/>
    <Action ID="OpenDoor" pre="!Locked" post="Open"/>
  </TreeNodesModel>
</root>)";
  nlohmann::ordered_json doc = {{"btcpp_xml", xml}, {"options", {{"explain", true}, {"diagnose", true}}}};
  const server::Reply r = server::handle_requirements(doc.dump(), {});
  ASSERT_EQ(r.status, 200) << r.body;
  const nlohmann::json answer = nlohmann::json::parse(r.body);
  EXPECT_EQ(answer["semantics"], "execution");  // XML's default
  EXPECT_EQ(answer["requirements"]["formula"], "!Locked | Open");
  std::set<int> lines;
  for (const auto& cube : answer["witnesses"])
    for (const auto& w : cube)
      for (const auto& step : w["trace"]) lines.insert(step["line"].get<int>());
  EXPECT_EQ(lines, (std::set<int>{3, 4, 5, 6, 7})) << answer["witnesses"].dump(2);
  ASSERT_FALSE(answer["diagnostics"].empty()) << answer.dump(2);
  EXPECT_EQ(answer["diagnostics"][0]["line"], 7);  // the second IsOpen always holds after OpenDoor
  EXPECT_EQ(answer["diagnostics"][0]["code"], "always-succeeds");
}

// may_fail and post_fail on an <Action> entry, parametric too; a wrong value or a second entry
// that says otherwise is refused at its line.
TEST(BtcppXml, ActionsThatMayFailAreModelAttributes) {
  const std::string tree = R"(<root BTCPP_format="4">
  <BehaviorTree ID="Main">
    <Fallback><Go target="dock"/><Go target="home"/></Fallback>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="Go" pre="Free_{target}" post="At_{target}" may_fail="true" post_fail="!Free_{target}"/>
  </TreeNodesModel>
</root>)";
  expect_maps_to(tree, R"({"actions": {
      "Go__dock": {"pre": ["Free_dock"], "post": ["At_dock"], "may_fail": true, "post_fail": ["!Free_dock"]},
      "Go__home": {"pre": ["Free_home"], "post": ["At_home"], "may_fail": true, "post_fail": ["!Free_home"]}},
    "tree": {"type": "fallback", "children": [{"type": "action", "action": "Go__dock"},
                                              {"type": "action", "action": "Go__home"}]},
    "options": {"semantics": "execution"}})");
  // an entry with may_fail alone models its action (pre and post empty)
  expect_maps_to(R"(<root BTCPP_format="4"><BehaviorTree ID="Main"><Spin/></BehaviorTree>
<TreeNodesModel><Action ID="Spin" may_fail="true"/></TreeNodesModel></root>)",
                 R"({"actions": {"Spin": {"may_fail": true}}, "tree": {"type": "action", "action": "Spin"},
                     "options": {"semantics": "execution"}})");
  expect_refused(R"(<root BTCPP_format="4"><BehaviorTree ID="Main"><Spin/></BehaviorTree>
<TreeNodesModel>
<Action ID="Spin" pre="" post="" may_fail="yes"/></TreeNodesModel></root>)",
                 422, 3, "Action", "may_fail of 'Spin' must be \"true\" or \"false\"");
  expect_refused(R"(<root BTCPP_format="4"><BehaviorTree ID="Main"><Spin/></BehaviorTree>
<TreeNodesModel><Action ID="Spin" pre="" post=""/>
<Action ID="Spin" pre="" post="" may_fail="true"/></TreeNodesModel></root>)",
                 422, 3, "Action", "a second model of 'Spin' that says otherwise");
  // robust over the XML: Go to the dock may fail and leave it blocked; home is the fallback
  api::Overrides robust = unhurried();
  robust.set("outcomes", "robust");
  const api::Parsed parsed = api::parse_btcpp(tree, nlohmann::ordered_json(), {}, robust);
  ASSERT_TRUE(parsed.request) << api::to_body(parsed.problem);
  const Result res = solve(parsed.request->model, parsed.request->options);
  ASSERT_EQ(res.status, Status::solved) << res.message;
  EXPECT_EQ(api::render_formula(res.requirements.formula, parsed.request->model), "false");  // both may fail
  robust.set("outcomes", "possible");
  const api::Parsed possible = api::parse_btcpp(tree, nlohmann::ordered_json(), {}, robust);
  ASSERT_TRUE(possible.request);
  EXPECT_EQ(api::render_formula(solve(possible.request->model, possible.request->options).requirements.formula,
                                possible.request->model),
            "Free_dock | Free_home");
}

TEST(BtcppXml, RunsSayWhichRetryAndWhichCopyOfASubtreeAStepIs) {
  const std::string xml = R"xml(<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <Sequence>
      <SubTree ID="Go"/>
      <ScriptCondition code="AtGoal &amp;&amp; !Blocked"/>
      <SubTree ID="Go"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Go">
    <RecoveryNode number_of_retries="3">
      <FollowPath/>
      <RoundRobin wrap_around="true">
        <ClearCostmap/>
        <Spin/>
        <BackUp/>
      </RoundRobin>
    </RecoveryNode>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="FollowPath" pre="MapClear !Blocked" post="AtGoal"/>
    <Action ID="ClearCostmap" pre="" post="MapClear"/>
    <Action ID="Spin" pre="" post=""/>
    <Action ID="BackUp" pre="" post="!Blocked"/>
    <Control ID="RecoveryNode" kind="recovery"/>
    <Control ID="RoundRobin" kind="round_robin"/>
  </TreeNodesModel>
</root>)xml";
  const nlohmann::ordered_json doc = {{"btcpp_xml", xml},
                                      {"initial_state", {{"MapClear", true}, {"Blocked", true}, {"AtGoal", false}}}};
  const server::Reply r = server::handle_requirements(doc.dump(), {});
  ASSERT_EQ(r.status, 200) << r.body;
  const nlohmann::json check = nlohmann::json::parse(r.body)["check"];
  ASSERT_TRUE(check["holds"]) << check.dump(2);
  // each step as line:copy:retry (0: the field is absent), the script's nodes no copies of one another
  std::vector<std::string> steps;
  for (const auto& step : check["runs"].at(0)["trace"]) {
    EXPECT_EQ(step.contains("copy"), step.contains("copies")) << step;
    if (step.contains("copies")) {
      EXPECT_EQ(step["copies"], 2) << step;
    }
    steps.push_back(std::to_string(step["line"].get<int>()) + ":" + std::to_string(step.value("copy", 0)) + ":" +
                    std::to_string(step.value("retry", 0)));
  }
  const std::vector<std::string> expected = {
      "3:0:0",                       // Sequence
      "10:1:0", "11:1:0",            // the first Go: FollowPath fails (Blocked)
      "12:1:1", "13:1:1", "11:1:1",  // retry 1: ClearCostmap, FollowPath fails
      "12:1:2", "14:1:2", "11:1:2",  // retry 2: Spin, FollowPath fails
      "12:1:3", "15:1:3", "11:1:3",  // retry 3: BackUp, FollowPath succeeds
      "5:0:0",  "5:0:0",  "5:0:0",   // AtGoal && !Blocked: a sequence of two conditions
      "10:2:0", "11:2:0"};           // the second Go: FollowPath at once
  EXPECT_EQ(steps, expected) << check.dump(2);
}

}  // namespace
}  // namespace cbt

namespace cbt {
namespace {

// The drawn tree (POST /validate) names the <SubTree> whose tree each subtree root is, so the
// playground folds subtrees as units; a SubTree whose tree is a SubTree is named by the outer.
TEST(BtcppXml, TheDrawnTreeNamesEachSubtreeRoot) {
  const api::Parsed p = parse_xml(R"xml(<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <Sequence>
      <SubTree ID="Go"/>
      <Action ID="Stop"/>
      <SubTree ID="Outer"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Outer"><SubTree ID="Go"/></BehaviorTree>
  <BehaviorTree ID="Go"><Fallback><Action ID="Move"/><Action ID="Stop"/></Fallback></BehaviorTree>
  <TreeNodesModel>
    <Action ID="Move" pre="" post="AtGoal"/>
    <Action ID="Stop" pre="" post=""/>
  </TreeNodesModel>
</root>)xml");
  ASSERT_TRUE(p.request) << api::to_body(p.problem);
  const nlohmann::ordered_json tree = api::validation_document(*p.request)["tree"];
  EXPECT_FALSE(tree.contains("subtree"));
  EXPECT_EQ(tree["children"][0]["subtree"], "Go");
  EXPECT_EQ(tree["children"][0]["type"], "fallback");
  EXPECT_FALSE(tree["children"][0]["children"][0].contains("subtree"));
  EXPECT_FALSE(tree["children"][1].contains("subtree"));
  EXPECT_EQ(tree["children"][2]["subtree"], "Outer");
  // a JSON document has none
  EXPECT_TRUE(
      test::parse_ok(R"({"actions": {"A": {}}, "tree": {"type": "action", "action": "A"}})").node_subtrees.empty());
}

}  // namespace
}  // namespace cbt
