// `cbtreq export` of XML (api/btcpp_model.hpp, model_written_in()): the file comes back as the
// user wrote it (IDs, names, ports, custom nodes, subtrees, includes), with the model that lived
// beside it written into its <TreeNodesModel>, so that the file alone reads as the same model.
#include <gtest/gtest.h>

#include <string>

#include "api/btcpp_model.hpp"
#include "api/btcpp_xml.hpp"
#include "api/response.hpp"
#include "core/core.hpp"
#include "tests/support.hpp"

namespace cbt {
namespace {

const std::string kNavigator = R"(<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <RecoveryNode number_of_retries="2" name="Recover">
      <Sequence><Plan goal="{goal}"/><Follow/></Sequence>
      <Clear name="ClearAll" service_name="global"/>
    </RecoveryNode>
  </BehaviorTree>
</root>)";

const std::string kModelFile = R"(<root BTCPP_format="4">
  <TreeNodesModel>
    <Control ID="RecoveryNode" kind="recovery"/>
    <Action ID="Plan" pre="" post="planned"><input_port name="goal"/></Action>
    <Action ID="Follow" pre="planned clear" post="there"/>
    <SubTree ID="Main" goal="there"/>
  </TreeNodesModel>
</root>)";

std::string formula(const std::string& body) {
  const api::Parsed p = api::parse_request(body, {});
  EXPECT_TRUE(p.request) << api::to_body(p.problem);
  if (!p.request) return "";
  Options o = p.request->options;
  o.timeout_ms = test::kTestBudget.count();
  return api::render_formula(solve(p.request->model, o).requirements.formula, p.request->model);
}

TEST(BtcppExport, TheFileComesBackWithItsModelWrittenIn) {
  const nlohmann::ordered_json doc = {{"btcpp_xml", kNavigator},
                                      {"btcpp_includes", {{"model.xml", kModelFile}}},
                                      {"btcpp_model", "model.xml"},
                                      {"actions", {{"Clear", {{"pre", nlohmann::json::array()}, {"post", {"clear"}}}}}},
                                      {"assume", {{"!there"}}}};
  const std::optional<api::Skeleton> s = api::model_written_in(doc.dump(), {});
  ASSERT_TRUE(s);
  ASSERT_FALSE(s->problem) << api::to_body(*s->problem);
  // The user's file, byte for byte, up to its end, then the model.
  EXPECT_EQ(s->xml.substr(0, kNavigator.size() - 7), kNavigator.substr(0, kNavigator.size() - 7));
  EXPECT_NE(s->xml.find(R"(<Action ID="Clear" pre="" post="clear" />)"), std::string::npos) << s->xml;
  EXPECT_NE(s->xml.find(R"(<Control ID="RecoveryNode" kind="recovery" />)"), std::string::npos) << s->xml;
  EXPECT_NE(s->xml.find(R"(<SubTree ID="Main" assume="!there" goal="there" />)"), std::string::npos) << s->xml;
  EXPECT_EQ(s->added, 5u);
  const std::string alone = nlohmann::ordered_json{{"btcpp_xml", s->xml}}.dump();
  EXPECT_EQ(formula(alone), formula(doc.dump()));
  EXPECT_EQ(formula(alone), "true");
  // Exported again, nothing more is added.
  const std::optional<api::Skeleton> again = api::model_written_in(alone, {});
  ASSERT_TRUE(again && !again->problem);
  EXPECT_EQ(again->xml, s->xml);
  EXPECT_EQ(again->added, 0u);
}

TEST(BtcppExport, AnEntryOfTheFileThatLosesIsAProblemAndJsonIsNotXml) {
  // The file models Follow one way, "actions" (which wins) another: the file alone would read
  // otherwise, so the export says so instead of writing it.
  const std::string tree = kNavigator.substr(0, kNavigator.size() - 7) +
                           R"(<TreeNodesModel><Action ID="Follow" pre="" post="there"/></TreeNodesModel></root>)";
  const nlohmann::ordered_json doc = {{"btcpp_xml", tree},
                                      {"actions",
                                       {{"Follow", {{"pre", {"clear"}}, {"post", {"there"}}}},
                                        {"Plan", {{"pre", nlohmann::json::array()}, {"post", nlohmann::json::array()}}},
                                        {"Clear", {{"pre", nlohmann::json::array()}, {"post", {"clear"}}}}}},
                                      {"node_kinds", {{"RecoveryNode", "recovery"}}}};
  const std::optional<api::Skeleton> s = api::model_written_in(doc.dump(), {});
  ASSERT_TRUE(s && s->problem);
  EXPECT_NE(s->problem->errors.at(0).detail.find("reads otherwise"), std::string::npos) << api::to_body(*s->problem);
  // A JSON document is no file: nothing here (the export writes its tree, unrolled).
  EXPECT_FALSE(api::model_written_in(R"({"tree": {"type": "condition", "condition": "A"}})", {}));
  // A document that is wrong is its problem.
  const std::optional<api::Skeleton> wrong = api::model_written_in(R"({"btcpp_xml": "<root>"})", {});
  ASSERT_TRUE(wrong && wrong->problem);
  EXPECT_EQ(wrong->problem->status, 400);
}

}  // namespace
}  // namespace cbt
