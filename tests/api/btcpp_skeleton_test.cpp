// The model skeleton (api/btcpp_model.hpp): an entry for every node ID without a model, a model
// file extended in place, and the skeleton read back by the XML reader.
#include <gtest/gtest.h>

#include <string>

#include <pugixml.hpp>

#include "api/btcpp_model.hpp"
#include "api/btcpp_xml.hpp"
#include "tests/support.hpp"

namespace cbt {
namespace {

const std::string kTree = R"(<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <RecoveryNode number_of_retries="2">
      <Sequence>
        <Condition ID="IsReady"/>
        <Navigate goal="{goal}" speed="1"/>
        <Throttle hz="2"><Dock/></Throttle>
        <Either><Dock/><Navigate goal="home"/></Either>
      </Sequence>
      <SubTree ID="Recover"/>
    </RecoveryNode>
  </BehaviorTree>
  <BehaviorTree ID="Recover"><Known/></BehaviorTree>
  <TreeNodesModel><Action ID="Known" pre="" post="Cleared"/></TreeNodesModel>
</root>)";

// The entries both skeletons below end with: those no model file lists.
const std::string kLastEntries =
    R"(    <!-- Throttle: used once, at line 7; kind: one of sequence, fallback, pass, inverter, force_success, force_failure, if_then_else, reactive_sequence, reactive_fallback, sequence_with_memory, while_do_else, recovery, pipeline_sequence, round_robin (a node whose result depends on time or the blackboard has none) -->
    <Decorator ID="Throttle" kind="">
      <input_port name="hz" />
    </Decorator>
    <!-- Dock: used 2 times, at lines 7 and 8; pre: the literals it needs, post: those it makes true; a condition instead: <Condition ID="Dock" literal="..."/> -->
    <Action ID="Dock" pre="" post="" />
    <!-- Either: used once, at line 8; kind: one of sequence, fallback, pass, inverter, force_success, force_failure, if_then_else, reactive_sequence, reactive_fallback, sequence_with_memory, while_do_else, recovery, pipeline_sequence, round_robin (a node whose result depends on time or the blackboard has none) -->
    <Control ID="Either" kind="" />
  </TreeNodesModel>
</root>
)";

api::Skeleton skeleton(const std::string& xml, const nlohmann::ordered_json& more = nlohmann::ordered_json::object()) {
  nlohmann::ordered_json doc = {{"btcpp_xml", xml}};
  for (const auto& [k, v] : more.items()) doc[k] = v;
  return api::model_skeleton(doc.dump(), {});
}

TEST(BtcppSkeleton, EveryIdWithoutAModelGetsAnEntryWithItsPortsAndLines) {
  const api::Skeleton s = skeleton(kTree);
  ASSERT_FALSE(s.problem) << api::to_body(*s.problem);
  EXPECT_EQ(s.added, 6u);
  EXPECT_EQ(s.xml, R"(<root BTCPP_format="4">
  <TreeNodesModel>
    <!-- RecoveryNode: used once, at line 3; Nav2's node: exact as this kind -->
    <Control ID="RecoveryNode" kind="recovery">
      <input_port name="number_of_retries" />
    </Control>
    <!-- IsReady: used once, at line 5; literal: what it tests -->
    <Condition ID="IsReady" literal="IsReady" />
    <!-- Navigate: used 2 times, at lines 6 and 8; pre: the literals it needs, post: those it makes true; a condition instead: <Condition ID="Navigate" literal="..."/> -->
    <Action ID="Navigate" pre="" post="">
      <input_port name="goal" />
      <input_port name="speed" />
    </Action>
)" + kLastEntries);
  // the tree's own file as its model file: it gains a <TreeNodesModel>, and its trees are no
  // second set of uses
  const api::Skeleton self = skeleton(kTree, {{"btcpp_includes", {{"tree.xml", kTree}}}, {"btcpp_model", "tree.xml"}});
  ASSERT_FALSE(self.problem) << api::to_body(*self.problem);
  EXPECT_EQ(self.added, 6u);
  EXPECT_NE(self.xml.find("<!-- Navigate: used 2 times, at lines 6 and 8;"), std::string::npos) << self.xml;
  // read back beside the tree: the empty kinds are the only errors left, and once filled in the
  // tree is read
  const nlohmann::ordered_json beside = {
      {"btcpp_xml", kTree}, {"btcpp_includes", {{"model.xml", s.xml}}}, {"btcpp_model", "model.xml"}};
  const api::Parsed unfilled = api::parse_request(beside.dump(), {});
  ASSERT_FALSE(unfilled.request);
  ASSERT_EQ(unfilled.problem.errors.size(), 2u) << api::to_body(unfilled.problem);
  EXPECT_EQ(unfilled.problem.errors[0].place->file, "model.xml");
  EXPECT_NE(unfilled.problem.errors[0].detail.find("unknown kind '' for 'Throttle'"), std::string::npos);
  std::string filled = s.xml;
  for (std::size_t at; (at = filled.find("kind=\"\"")) != std::string::npos;)
    filled.replace(at, 7, "kind=\"sequence\"");
  nlohmann::ordered_json done = beside;
  done["btcpp_includes"]["model.xml"] = filled;
  const api::Parsed read = api::parse_request(done.dump(), {});
  ASSERT_TRUE(read.request) << api::to_body(read.problem);
  EXPECT_EQ(read.request->model.actions.size(), 3u);  // Known, Navigate, Dock
}

TEST(BtcppSkeleton, AModelFileIsKeptAndOnlyCompleted) {
  // a palette entry (ports, description) is completed where it stands; what has a model is
  // left alone; the rest is added at the end of the last <TreeNodesModel>
  const std::string palette = R"(<?xml version="1.0"?>
<!-- my palette -->
<root BTCPP_format="4">
  <TreeNodesModel>
    <Action ID="Navigate">
      <input_port name="goal" type="Pose">where to &amp; how</input_port>
    </Action>
    <Condition ID="IsReady"/>
    <Control ID="RecoveryNode"/>
  </TreeNodesModel>
</root>
)";
  const api::Skeleton s =
      skeleton(kTree, {{"btcpp_includes", {{"palette.xml", palette}}}, {"btcpp_model", "palette.xml"}});
  ASSERT_FALSE(s.problem) << api::to_body(*s.problem);
  EXPECT_EQ(s.added, 5u);  // IsReady is modelled by the palette: a condition tests its ID
  EXPECT_EQ(s.xml, R"(<?xml version="1.0"?>
<!-- my palette -->
<root BTCPP_format="4">
  <TreeNodesModel>
    <!-- Navigate: used 2 times, at lines 6 and 8; pre: the literals it needs, post: those it makes true -->
    <Action ID="Navigate" pre="" post="">
      <input_port name="speed"/>
      <input_port name="goal" type="Pose">where to &amp; how</input_port>
    </Action>
    <Condition ID="IsReady"/>
    <!-- RecoveryNode: used once, at line 3; Nav2's node: exact as this kind -->
    <Control ID="RecoveryNode" kind="recovery">
      <input_port name="number_of_retries"/>
    </Control>
)" + kLastEntries);
}

TEST(BtcppSkeleton, WhatAnIdHoldsStaysXml) {
  // an ID with "--" (no comment may hold it) and characters to escape, and a model file whose
  // last "</TreeNodesModel>" is inside a comment
  const std::string model =
      "<root><TreeNodesModel>\n  <Action ID=\"Other\"/>\n</TreeNodesModel>\n"
      "<!-- </TreeNodesModel> --></root>";
  const api::Skeleton s = skeleton(R"(<root><BehaviorTree><Sequence><Action ID="a--b&amp;&quot;c-"/>
    <Condition ID="x&lt;y"/></Sequence></BehaviorTree></root>)",
                                   {{"btcpp_includes", {{"m.xml", model}}}, {"btcpp_model", "m.xml"}});
  ASSERT_FALSE(s.problem) << api::to_body(*s.problem);
  pugi::xml_document written;
  ASSERT_TRUE(written.load_buffer(s.xml.data(), s.xml.size(), pugi::parse_default | pugi::parse_comments)) << s.xml;
  const pugi::xml_node models = written.child("root").child("TreeNodesModel");
  EXPECT_TRUE(models.find_child_by_attribute("Action", "ID", "a--b&\"c-")) << s.xml;
  EXPECT_STREQ(models.find_child_by_attribute("Condition", "ID", "x<y").attribute("literal").value(), "x<y");
  EXPECT_NE(s.xml.find("<!-- a- -b&\"c-: used once"), std::string::npos) << s.xml;
  EXPECT_NE(s.xml.find("<!-- </TreeNodesModel> --></root>"), std::string::npos) << s.xml;  // the comment as it was
}

TEST(BtcppSkeleton, NothingMissingAndBadInput) {
  const api::Skeleton none = skeleton(R"(<root><BehaviorTree><Go/></BehaviorTree></root>)",
                                      {{"actions", {{"Go", {{"pre", nlohmann::json::array()}, {"post", {"At"}}}}}}});
  ASSERT_FALSE(none.problem);
  EXPECT_EQ(none.added, 0u);
  EXPECT_EQ(none.xml, "<root BTCPP_format=\"4\">\n  <TreeNodesModel>\n  </TreeNodesModel>\n</root>\n");
  const api::Skeleton malformed = skeleton("<root>\n<BehaviorTree></Sequence></root>");
  ASSERT_TRUE(malformed.problem);
  EXPECT_EQ(malformed.problem->status, 400);
  EXPECT_EQ(malformed.problem->errors.at(0).place->line, 2);
  const api::Skeleton no_file = skeleton(R"(<root><include path="m.xml"/><BehaviorTree><Go/></BehaviorTree></root>)");
  ASSERT_TRUE(no_file.problem);
  EXPECT_EQ(no_file.problem->status, 422);
  const api::Skeleton other_file = skeleton(R"(<root><include path="m.xml"/><BehaviorTree><Go/></BehaviorTree></root>)",
                                            {{"btcpp_includes", {{"n.xml", "<root/>"}}}});
  ASSERT_TRUE(other_file.problem);
  EXPECT_EQ(other_file.problem->status, 422);
  const api::Skeleton json = api::model_skeleton(R"({"tree": {"type": "always_success"}})", {});
  ASSERT_TRUE(json.problem);
  EXPECT_EQ(json.problem->errors.at(0).pointer, "/btcpp_xml");
}

}  // namespace
}  // namespace cbt
