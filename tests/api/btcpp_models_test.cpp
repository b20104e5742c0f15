// The XML reader's models (api/btcpp_xml.hpp): entries merged across <TreeNodesModel>s and
// includes, palettes that say nothing, contradictions and invalid entries at their lines, every
// error of a file in one answer, and lines in included files named by file.
#include <gtest/gtest.h>

#include <string>

#include "api/btcpp_xml.hpp"
#include "api/response.hpp"
#include "core/core.hpp"
#include "tests/support.hpp"

namespace cbt {
namespace {

api::Parsed parse(const std::string& xml, const nlohmann::ordered_json& includes = nullptr) {
  nlohmann::ordered_json doc = {{"btcpp_xml", xml}};
  if (!includes.is_null()) doc["btcpp_includes"] = includes;
  return api::parse_request(doc.dump(), {});
}

// The problem's errors as "line:column detail", file-prefixed where one is named.
std::vector<std::string> errors_of(const api::Problem& p) {
  std::vector<std::string> out;
  for (const api::ProblemError& e : p.errors)
    out.push_back((e.place && !e.place->file.empty() ? e.place->file + ":" : "") +
                  (e.place ? std::to_string(e.place->line) + ":" + std::to_string(e.place->column) + " " : "") +
                  e.detail);
  return out;
}

std::string formula_of(const api::Request& req) {
  Options o = req.options;
  o.timeout_ms = test::kTestBudget.count();
  const Result r = solve(req.model, o);
  EXPECT_EQ(r.status, Status::solved);
  return api::render_formula(r.requirements.formula, req.model);
}

bool has(const std::vector<std::string>& errors, const std::string& part) {
  for (const std::string& e : errors)
    if (e.find(part) != std::string::npos) return true;
  return false;
}

TEST(BtcppModels, SeveralModelsAreMergedAndAPaletteSaysNothing) {
  // a palette (ports, descriptions, no pre/post/literal/kind) beside the model: it neither
  // resets the model's entries nor makes its actions conditions
  const std::string xml = R"(<root BTCPP_format="4">
  <BehaviorTree ID="Main"><Fallback><IsOpen/><Recover><Open/></Recover></Fallback></BehaviorTree>
  <TreeNodesModel>
    <Condition ID="IsOpen" literal="Open"/>
    <Action ID="Open"><input_port name="force"/><description>opens it</description></Action>
    <Decorator ID="Recover"/>
  </TreeNodesModel>
  <TreeNodesModel>
    <Action ID="Open" pre="Unlocked" post="Open"/>
    <Decorator ID="Recover" kind="pass"/>
    <Condition ID="IsOpen"/>
  </TreeNodesModel>
</root>)";
  const api::Parsed p = parse(xml);
  ASSERT_TRUE(p.request) << api::to_body(p.problem);
  EXPECT_EQ(p.request->model.actions.size(), 1u);
  EXPECT_EQ(p.request->model.actions[0].name, "Open");
  EXPECT_EQ(p.request->model.conditions, (std::vector<std::string>{"Unlocked", "Open"}));
}

TEST(BtcppModels, TwoDifferentModelsOfOneIdNameBothPlaces) {
  const std::string xml = R"(<root BTCPP_format="4">
  <include path="models.xml"/>
  <BehaviorTree ID="Main"><Sequence><Go/><Here/><Loop><Go/></Loop></Sequence></BehaviorTree>
  <TreeNodesModel>
    <Action ID="Go" pre="a" post="b"/>
    <Condition ID="Here" literal="b"/>
    <Control ID="Loop" kind="sequence"/>
  </TreeNodesModel>
</root>)";
  const nlohmann::ordered_json includes = {{"models.xml", R"(<root>
<TreeNodesModel>
  <Action ID="Go" pre="a" post="b"/>
  <Action ID="Go" pre="a" post="c"/>
  <Condition ID="Here" literal="!b"/>
  <Control ID="Loop" kind="fallback"/>
</TreeNodesModel>
</root>)"}};
  const api::Parsed p = parse(xml, includes);
  ASSERT_FALSE(p.request);
  EXPECT_EQ(p.problem.status, 422);
  const auto errors = errors_of(p.problem);
  // the include is read where it stands, before the body's own model: its entries come first,
  // the same model again agrees, and every contradiction names the first place
  EXPECT_TRUE(has(errors,
                  "models.xml:4:3 a second model of 'Go' that says otherwise: pre=\"a\" post=\"c\" here, "
                  "pre=\"a\" post=\"b\" at models.xml, line 3, column 3"))
      << testing::PrintToString(errors);
  EXPECT_TRUE(has(errors,
                  "6:5 a second model of 'Here' that says otherwise: literal=\"b\" here, literal=\"!b\" at "
                  "models.xml, line 5, column 3"))
      << testing::PrintToString(errors);
  EXPECT_TRUE(has(errors, "7:5 a second model of 'Loop' that says otherwise"));
  EXPECT_EQ(errors.size(), 3u) << testing::PrintToString(errors);
  const nlohmann::ordered_json body = api::to_json(p.problem);
  EXPECT_EQ(body["errors"][0]["file"], "models.xml");
  EXPECT_FALSE(body["errors"][1].contains("file"));
  EXPECT_NE(p.problem.detail.find("first at models.xml, line 4"), std::string::npos) << p.problem.detail;
}

TEST(BtcppModels, AnInvalidEntryIsAnErrorAtItsLineEvenWhenUnused) {
  const std::string xml = R"(<root BTCPP_format="4">
  <BehaviorTree ID="Main"><Go/></BehaviorTree>
  <TreeNodesModel>
    <Action ID="Go" pre="" post="At"/>
    <Action ID="Unused" pre="Has-Goal" post=""/>
    <Condition ID="AlsoUnused" literal="Has-Goal"/>
  </TreeNodesModel>
</root>)";
  const api::Parsed p = parse(xml);
  ASSERT_FALSE(p.request);
  const auto errors = errors_of(p.problem);
  EXPECT_TRUE(has(errors, "5:5 'Has-Goal' is not a valid condition name")) << testing::PrintToString(errors);
  EXPECT_TRUE(has(errors, "6:5 the literal of 'AlsoUnused': 'Has-Goal' is not a valid condition name"))
      << testing::PrintToString(errors);
}

TEST(BtcppModels, EveryErrorOfAFileComesInOneAnswer) {
  // an undeclared control, a refused decorator and a node with the wrong children no longer
  // hide what is below them: every unmodelled leaf and refused node, each at its line
  const std::string xml = R"(<root BTCPP_format="4">
  <BehaviorTree ID="Main">
    <PipelineSequence>
      <Timeout msec="10">
        <Compute/>
      </Timeout>
      <Inverter><Follow/><Spin/></Inverter>
      <Goal/>
    </PipelineSequence>
  </BehaviorTree>
</root>)";
  const api::Parsed p = parse(xml);
  ASSERT_FALSE(p.request);
  const auto errors = errors_of(p.problem);
  EXPECT_TRUE(has(errors, "3:5 'PipelineSequence' has children but is no built-in node"));
  EXPECT_TRUE(has(errors, "4:7 Timeout cannot be modelled exactly"));
  EXPECT_TRUE(has(errors, "7:7 Inverter takes exactly one child, not 2"));
  for (const char* leaf : {"5:9 no model for the leaf 'Compute'", "7:17 no model for the leaf 'Follow'",
                           "7:26 no model for the leaf 'Spin'", "8:7 no model for the leaf 'Goal'"})
    EXPECT_TRUE(has(errors, leaf)) << leaf << "\n" << testing::PrintToString(errors);
  EXPECT_EQ(errors.size(), 7u) << testing::PrintToString(errors);
}

TEST(BtcppModels, NodesOfAnIncludedFileNameItInAnswers) {
  const std::string xml = R"(<root BTCPP_format="4" main_tree_to_execute="Main">
  <include path="sub.xml"/>
  <BehaviorTree ID="Main"><Sequence><SubTree ID="Sub"/><A/></Sequence></BehaviorTree>
  <TreeNodesModel><Action ID="A" pre="x" post="y"/></TreeNodesModel>
</root>)";
  const nlohmann::ordered_json includes = {
      {"sub.xml", "<root>\n<BehaviorTree ID=\"Sub\">\n  <A/>\n</BehaviorTree>\n</root>"}};
  const api::Parsed p = parse(xml, includes);
  ASSERT_TRUE(p.request) << api::to_body(p.problem);
  // nodes: the sequence (body, line 3), Sub's A (sub.xml, line 3), the body's A (line 3)
  EXPECT_EQ(p.request->node_lines, (std::vector<int>{3, 3, 3}));
  EXPECT_EQ(p.request->node_files, (std::vector<std::string>{"", "sub.xml", ""}));
  const api::Parsed unmodelled =
      parse(xml, {{"sub.xml", "<root>\n<BehaviorTree ID=\"Sub\">\n  <B/>\n</BehaviorTree>\n</root>"}});
  ASSERT_FALSE(unmodelled.request);
  EXPECT_EQ(errors_of(unmodelled.problem),
            (std::vector<std::string>{"sub.xml:3:3 no model for the leaf 'B': give it <Action ID=\"B\" "
                                      "pre=\"...\" post=\"...\"/> or <Condition ID=\"B\" literal=\"...\"/> "
                                      "in <TreeNodesModel> (or \"actions\" in JSON)"}));
}

TEST(BtcppModels, MainTreePicksOneOfSeveralTrees) {
  const std::string xml = R"(<root BTCPP_format="4">
  <BehaviorTree ID="Dock"><Go/></BehaviorTree>
  <BehaviorTree ID="Patrol"><Sequence><Go/><Scan/></Sequence></BehaviorTree>
  <TreeNodesModel><Action ID="Go" pre="" post="Moved"/><Action ID="Scan" pre="Moved" post="Seen"/></TreeNodesModel>
</root>)";
  const api::Parsed none = parse(xml);
  ASSERT_FALSE(none.request);
  EXPECT_EQ(none.problem.status, 400);
  EXPECT_EQ(errors_of(none.problem),
            (std::vector<std::string>{"1:1 several <BehaviorTree>s (Dock, Patrol) and no main_tree_to_execute on "
                                      "<root>: pick one with --main-tree ID (\"main_tree\" in JSON, ?main_tree=ID over "
                                      "HTTP), as createTree(ID) does"}));
  auto with_main = [&](const nlohmann::ordered_json& main, const std::string& text = "") {
    nlohmann::ordered_json doc = {{"btcpp_xml", text.empty() ? xml : text}, {"main_tree", main}};
    return api::parse_request(doc.dump(), {});
  };
  const api::Parsed patrol = with_main("Patrol");
  ASSERT_TRUE(patrol.request) << api::to_body(patrol.problem);
  EXPECT_EQ(patrol.request->model.nodes.size(), 3u);
  // main_tree wins over main_tree_to_execute, as createTree(ID) does in code
  std::string named = xml;
  named.replace(named.find("BTCPP_format"), 0, "main_tree_to_execute=\"Patrol\" ");
  const api::Parsed dock = with_main("Dock", named);
  ASSERT_TRUE(dock.request) << api::to_body(dock.problem);
  EXPECT_EQ(dock.request->model.nodes.size(), 1u);
  const api::Parsed missing = with_main("Home");
  ASSERT_FALSE(missing.request);
  EXPECT_EQ(errors_of(missing.problem),
            (std::vector<std::string>{"1:1 main_tree names \"Home\", but no "
                                      "<BehaviorTree> has that ID (the trees: Dock, Patrol)"}));
  const api::Parsed wrong = with_main(7);
  ASSERT_FALSE(wrong.request);
  EXPECT_EQ(wrong.problem.errors.at(0).pointer, "/main_tree");
}

TEST(BtcppModels, AParametricModelGivesEachInstanceItsOwnLiterals) {
  const std::string xml = R"(<root BTCPP_format="4">
  <BehaviorTree ID="Main">
    <Sequence>
      <Navigate target="pantry"/>
      <Navigate target="{goal}"/>
      <Navigate/>
      <Navigate target="pantry" name="again"/>
      <IsAt target="pantry"/>
      <ClearEntireCostmap service_name="global_costmap/clear_entirely_global_costmap"/>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="Navigate" pre="!Stuck" post="At_{target} !Stuck"><input_port name="target" default="dock"/></Action>
    <Condition ID="IsAt" literal="At_{target}"/>
    <Action ID="ClearEntireCostmap" pre="" post="Cleared_{service_name}"/>
  </TreeNodesModel>
</root>)";
  const api::Parsed p = parse(xml);
  ASSERT_TRUE(p.request) << api::to_body(p.problem);
  const Model& m = p.request->model;
  std::vector<std::string> actions;
  for (const Action& a : m.actions) actions.push_back(a.name);
  // one action per distinct filling, in the order the tree first uses them
  EXPECT_EQ(actions, (std::vector<std::string>{"Navigate__pantry", "Navigate__goal", "Navigate__dock",
                                               "ClearEntireCostmap__global_costmap_clear_entirely_global_costmap"}));
  auto post_of = [&](std::size_t a) {
    std::vector<std::string> out;
    for (const Lit& l : m.actions[a].post) out.push_back((l.positive ? "" : "!") + m.conditions[l.cond]);
    return out;
  };
  EXPECT_EQ(post_of(0), (std::vector<std::string>{"At_pantry", "!Stuck"}));
  EXPECT_EQ(post_of(1), (std::vector<std::string>{"At_goal", "!Stuck"}));
  EXPECT_EQ(post_of(2), (std::vector<std::string>{"At_dock", "!Stuck"}));
  EXPECT_EQ(post_of(3), (std::vector<std::string>{"Cleared_global_costmap_clear_entirely_global_costmap"}));
}

TEST(BtcppModels, ParametricInstancesAreSolvedAsDifferentEffects) {
  // going to the kitchen does not put the robot in the pantry: R keeps At_pantry
  auto requirements = [](const std::string& first) {
    const std::string xml = R"(<root BTCPP_format="4"><BehaviorTree ID="Main"><Sequence>
      <Navigate target=")" + first +
                            R"("/><IsAt target="pantry"/></Sequence></BehaviorTree>
      <TreeNodesModel><Action ID="Navigate" pre="" post="At_{target}"/><Condition ID="IsAt" literal="At_{target}"/>
      </TreeNodesModel></root>)";
    const api::Parsed p = parse(xml);
    EXPECT_TRUE(p.request) << api::to_body(p.problem);
    return p.request ? formula_of(*p.request) : std::string();
  };
  EXPECT_EQ(requirements("pantry"), "true");
  EXPECT_EQ(requirements("kitchen"), "At_pantry");
}

TEST(BtcppModels, APortWithoutAValueOrABadTemplateIsAnErrorAtItsLine) {
  const std::string xml = R"(<root BTCPP_format="4">
  <BehaviorTree ID="Main">
    <Sequence>
      <Navigate/>
      <IsAt/>
      <Navigate__pantry/>
      <Navigate target="pantry"/>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="Navigate" pre="" post="At_{target}"/>
    <Condition ID="IsAt" literal="At_{place}"/>
    <Action ID="Navigate__pantry" pre="" post=""/>
    <Action ID="Empty" pre="" post="At_{}"/>
    <Action ID="Open" pre="" post="At_{x"/>
    <Action ID="Digit" pre="" post="9{x}"/>
    <Condition ID="Shut" literal="Is}"/>
  </TreeNodesModel>
</root>)";
  const api::Parsed p = parse(xml);
  ASSERT_FALSE(p.request);
  const auto errors = errors_of(p.problem);
  for (const char* e :
       {"4:7 the model of 'Navigate' names the port {target}, which this instance does not set and the model gives no "
        "default for (<input_port name=\"target\" default=\"...\"/>)",
        "5:7 the model of 'IsAt' names the port {place}",
        "7:7 this instance of 'Navigate' would be the action 'Navigate__pantry', which is another action's ID",
        "14:5 the model of 'Empty': 'At_{}' names a port as {name}", "15:5 the model of 'Open': 'At_{x' names a port",
        "16:5 the model of 'Digit': '9{x}' with its ports filled is no literal",
        "17:5 the literal of 'Shut': 'Is}' has a '}'"})
    EXPECT_TRUE(has(errors, e)) << e << "\n" << testing::PrintToString(errors);
  EXPECT_EQ(errors.size(), 7u) << testing::PrintToString(errors);
}

}  // namespace
}  // namespace cbt
