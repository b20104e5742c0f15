// The public BehaviorTree.CPP files of ../shared/conformance/real-trees/ (Nav2's navigators and
// palette, BehaviorTree.CPP's examples and tests), read from there unchanged: each with a model
// written here (passed beside the tree, as `cbtreq solve --model` does), solved, its answer
// reasoned in a comment and checked on every state; those the atomic model cannot express are
// refused, and the test says with which element and why. Skipped when the folder is absent
// (-DCBTREQ_REAL_TREES; ./tools/test points it there).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>

#include "api/btcpp_model.hpp"
#include "api/document_writer.hpp"
#include "api/response.hpp"
#include "core/core.hpp"
#include "tests/support.hpp"

namespace cbt {
namespace {

namespace fs = std::filesystem;

std::string text_of(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path real_trees() { return CBTREQ_REAL_TREES; }

#define SKIP_WITHOUT_REAL_TREES()                                                \
  if (std::string(CBTREQ_REAL_TREES).empty() || !fs::is_directory(real_trees())) \
  GTEST_SKIP() << "no real-trees folder (-DCBTREQ_REAL_TREES=../shared/conformance/real-trees)"

// The request for `file` with `model` beside it (Nav2's palette included where the model names
// it), `main_tree` picking one of several trees.
nlohmann::ordered_json body_of(const std::string& file, const std::string& model, const std::string& main_tree = "") {
  nlohmann::ordered_json doc = {{"btcpp_xml", text_of(real_trees() / file)}};
  nlohmann::ordered_json files = {{"model.xml", model}};
  files["nav2_tree_nodes.xml"] = text_of(real_trees() / "nav2" / "nav2_tree_nodes.xml");
  doc["btcpp_includes"] = files;
  doc["btcpp_model"] = "model.xml";
  if (!main_tree.empty()) doc["main_tree"] = main_tree;
  return doc;
}
api::Parsed read(const std::string& file, const std::string& model, const std::string& main_tree = "") {
  return api::parse_request(body_of(file, model, main_tree).dump(), {});
}

using Valuation = std::function<bool(const std::string&)>;

// R solved, against `expected` on every state of the request's conditions.
void expect_requirements(const api::Parsed& p, const std::function<bool(const Valuation&)>& expected) {
  ASSERT_TRUE(p.request) << api::to_body(p.problem);
  Options o = p.request->options;
  o.timeout_ms = test::kTestBudget.count();
  const Result r = solve(p.request->model, o);
  ASSERT_EQ(r.status, Status::solved);
  const Model& m = p.request->model;
  ASSERT_LE(m.conditions.size(), 16u);
  for (std::uint64_t s = 0; s < (std::uint64_t{1} << m.conditions.size()); ++s) {
    if (!test::allowed(m, s)) continue;  // a don't-care (a finite domain's key holds one value)
    const Valuation v = [&](const std::string& name) {
      const auto at = std::find(m.conditions.begin(), m.conditions.end(), name);
      EXPECT_NE(at, m.conditions.end()) << name;
      return at != m.conditions.end() && ((s >> (at - m.conditions.begin())) & 1);
    };
    const bool in_r = std::any_of(r.requirements.dnf.begin(), r.requirements.dnf.end(),
                                  [&](const Cube& c) { return test::in(c, s); });
    ASSERT_EQ(in_r, expected(v)) << "state " << s << ", R = " << api::render_formula(r.requirements.formula, m);
  }
}

// Refused (422), with an error at `line` whose words hold `why`.
void expect_refused(const api::Parsed& p, int line, const std::string& why) {
  ASSERT_FALSE(p.request);
  EXPECT_EQ(p.problem.status, 422) << api::to_body(p.problem);
  bool found = false;
  for (const api::ProblemError& e : p.problem.errors)
    found = found || (e.place && e.place->line == line && e.detail.find(why) != std::string::npos);
  EXPECT_TRUE(found) << line << ": " << why << "\n" << api::to_body(p.problem);
}

TEST(RealTrees, BehaviorTreeCppExamples) {
  SKIP_WITHOUT_REAL_TREES();
  // t01: a sequence of a battery check and three gripper steps, each step's pre made true by the
  // one before: R is the battery check.
  expect_requirements(read("btcpp/ex_t01_first_tree.xml", R"(<root><TreeNodesModel>
      <Condition ID="CheckBattery" literal="BatteryOK"/>
      <Action ID="OpenGripper" pre="" post="GripperOpen"/>
      <Action ID="ApproachObject" pre="" post="AtObject"/>
      <Action ID="CloseGripper" pre="GripperOpen AtObject" post="Holding !GripperOpen"/>
      <SubTree ID="MainTree" goal="Holding"/>
    </TreeNodesModel></root>)"),
                      [](const Valuation& v) { return v("BatteryOK"); });
  // t04: a ReactiveSequence of the battery check and the mission; a parametric SaySomething posts
  // what it said, MoveBase where it went (goal="1;2;3" -> At_1_2_3): the goal holds iff the
  // battery does.
  expect_requirements(read("btcpp/ex_t04_reactive.xml", R"(<root><TreeNodesModel>
      <Condition ID="BatteryOK" literal="BatteryOK"/>
      <Action ID="SaySomething" pre="" post="Said_{message}"/>
      <Action ID="MoveBase" pre="" post="At_{goal}"/>
      <SubTree ID="MainTree" goal="At_1_2_3 Said_mission_completed_"/>
    </TreeNodesModel></root>)"),
                      [](const Valuation& v) { return v("BatteryOK"); });
  // t05: through the door when it is open, or opened (unlocked), or its lock picked (a lockpick;
  // the retries change nothing), or smashed (strength); two trees and no main_tree_to_execute, so
  // the example's createTree("MainTree") is --main-tree MainTree.
  const std::string door = R"(<root><TreeNodesModel>
      <Condition ID="IsDoorClosed" literal="DoorClosed"/>
      <Action ID="OpenDoor" pre="!Locked" post="!DoorClosed"/>
      <Action ID="PickLock" pre="Lockpick" post="!Locked !DoorClosed"/>
      <Action ID="SmashDoor" pre="Strong" post="!DoorClosed"/>
      <Action ID="PassThroughDoor" pre="!DoorClosed" post="Inside"/>
    </TreeNodesModel></root>)";
  expect_requirements(read("btcpp/ex_t05_crossdoor.xml", door, "MainTree"), [](const Valuation& v) {
    return !v("DoorClosed") || !v("Locked") || v("Lockpick") || v("Strong");
  });
  const api::Parsed unnamed = read("btcpp/ex_t05_crossdoor.xml", door);
  ASSERT_FALSE(unnamed.request);
  EXPECT_NE(unnamed.problem.detail.find("several <BehaviorTree>s (MainTree, DoorClosed)"), std::string::npos);
  // The scripting examples write strings and numbers to the blackboard and compare them:
  // refused at the first Script that does (its line), as cbtreq's keys are Booleans.
  const std::string speaker = R"(<root><TreeNodesModel>
      <Action ID="SaySomething" pre="" post="Said_{message}"/><Action ID="MoveBase" pre="" post="At_{goal}"/>
    </TreeNodesModel></root>)";
  expect_refused(read("btcpp/ex_t06_subtree_remapping.xml", speaker, "MainTree"), 5,
                 "code=\" move_goal='1;2;3' \": the string '1;2;3', which cbtreq does not model");
  expect_refused(read("btcpp/ex_t09_scripting.xml", speaker), 4, "the string 'hello world'");
  // t18 loops over blackboard queues (LoopDouble built in, LoopPose a custom one): refused.
  expect_refused(read("btcpp/ex_t18_waypoints.xml", R"(<root><TreeNodesModel>
      <Action ID="PrintNumber" pre="" post=""/><Action ID="GenerateWaypoints" pre="" post=""/>
      <Action ID="UseWaypoint" pre="" post=""/></TreeNodesModel></root>)"),
                 4, "LoopDouble cannot be modelled exactly: it iterates over a blackboard queue");
}

TEST(RealTrees, BehaviorTreeCppTests) {
  SKIP_WITHOUT_REAL_TREES();
  // gtest_parallel: success_count 1, failure_count 3: the first child's success decides it
  // (BadTest's failure and SlowTest do not matter): R = true.
  expect_requirements(read("btcpp/test_parallel.xml", R"(<root><TreeNodesModel>
      <Action ID="GoodTest" pre="" post="Good"/><Action ID="BadTest" pre="Never" post=""/>
      <Action ID="SlowTest" pre="" post="Slow"/></TreeNodesModel></root>)"),
                      [](const Valuation&) { return true; });
  // gtest_while_do_else: AlwaysSuccess as the condition, so the do-branch TestA decides: R is
  // its precondition.
  expect_requirements(read("btcpp/test_while_do_else.xml", R"(<root><TreeNodesModel>
      <Action ID="TestA" pre="Ready" post="DoneA"/><Action ID="TestB" pre="" post="DoneB"/>
    </TreeNodesModel></root>)"),
                      [](const Valuation& v) { return v("Ready"); });
  // gtest_preconditions and gtest_skipping compare integers of the blackboard, finite domains
  // (each key the values the tree names for it). Preconditions: A := 1, B := 1, C := 3; A == B
  // ticks TestA, A == C does not hold and its else is SUCCESS (TestB is not ticked), A != C
  // ticks TestC: the goal DoneA DoneC !DoneB holds iff DoneB did not hold before.
  const auto tests = [](const char* goal) {
    return std::string(R"(<root><TreeNodesModel><Action ID="TestA" pre="" post="DoneA"/>
      <Action ID="TestB" pre="" post="DoneB"/><Action ID="TestC" pre="" post="DoneC"/>
      <SubTree ID="MainTree" goal=")") +
           goal + R"("/></TreeNodesModel></root>)";
  };
  expect_requirements(read("btcpp/test_precondition.xml", tests("DoneA DoneC !DoneB")),
                      [](const Valuation& v) { return !v("DoneB"); });
  // Skipping: A := 1, so TestA's _successIf (A == 2) and _failureIf (A != 1) do not hold and its
  // _skipIf (A == 1) does: the Sequence passes over it to TestB.
  expect_requirements(read("btcpp/test_skipping.xml", tests("DoneB !DoneA")),
                      [](const Valuation& v) { return !v("DoneA"); });
}

// The model of Nav2's nodes these tests use, beside Nav2's own palette (ports, descriptions):
// Nav2's three control nodes by their exact kinds; the selectors only write the blackboard;
// planning needs a reachable goal and a global costmap without an obstacle, following a path
// and a local costmap without one; ClearEntireCostmap clears the costmap its service_name names
// (a parametric literal: the global and the local one are two effects). Nav2's rate, distance,
// speed and goal-update decorators are the test's claim `pass`: each ticks its child at its
// first tick, and these trees, with atomic leaves, go through each at most once per tick but for
// the recovery navigator, whose retries this claim does not cover (their sources are not in
// conformance/; cbtreq proposes no kind for them).
const std::string kNav2Model = R"(<root BTCPP_format="4">
  <include path="nav2_tree_nodes.xml"/>
  <TreeNodesModel>
    <Control ID="PipelineSequence" kind="pipeline_sequence"/>
    <Control ID="RecoveryNode" kind="recovery"/>
    <Control ID="RoundRobin" kind="round_robin"/>
    <Decorator ID="RateController" kind="pass"/>
    <Decorator ID="DistanceController" kind="pass"/>
    <Decorator ID="SpeedController" kind="pass"/>
    <Decorator ID="GoalUpdatedController" kind="pass"/>
    <Action ID="ControllerSelector" pre="" post=""/>
    <Action ID="PlannerSelector" pre="" post=""/>
    <Action ID="ProgressCheckerSelector" pre="" post=""/>
    <Action ID="GoalCheckerSelector" pre="" post=""/>
    <Action ID="PathHandlerSelector" pre="" post=""/>
    <Action ID="ComputePathToPose" pre="GoalReachable !Obstacle_global_costmap_clear_entirely_global_costmap" post="HasPath"/>
    <Action ID="ComputePathThroughPoses" pre="GoalReachable !Obstacle_global_costmap_clear_entirely_global_costmap" post="HasPath"/>
    <Action ID="FollowPath" pre="HasPath !Obstacle_local_costmap_clear_entirely_local_costmap" post="AtGoal"/>
    <Action ID="ValidatePath" pre="PathValid" post=""/>
    <Action ID="TruncatePathLocal" pre="HasPath" post=""/>
    <Action ID="RemovePassedGoals" pre="" post=""/>
    <Condition ID="GlobalUpdatedGoal" literal="GoalChanged"/>
    <Condition ID="GoalUpdated" literal="GoalChanged"/>
    <Condition ID="IsGoalNearby" literal="GoalNearby"/>
    <Condition ID="WouldAPlannerRecoveryHelp" literal="PlannerRecoverable"/>
    <Condition ID="WouldAControllerRecoveryHelp" literal="ControllerRecoverable"/>
    <Action ID="ClearEntireCostmap" pre="" post="!Obstacle_{service_name}"/>
    <Action ID="Spin" pre="" post=""/>
    <Action ID="Wait" pre="" post=""/>
    <Action ID="BackUp" pre="" post=""/>
    <Action ID="DriveOnHeading" pre="!Obstacle_local_costmap_clear_entirely_local_costmap" post=""/>
  </TreeNodesModel>
</root>)";

const std::string kObstacleGlobal = "Obstacle_global_costmap_clear_entirely_global_costmap";
const std::string kObstacleLocal = "Obstacle_local_costmap_clear_entirely_local_costmap";

TEST(RealTrees, Nav2Navigators) {
  SKIP_WITHOUT_REAL_TREES();
  // The replanning navigators: a PipelineSequence of the selectors, the planner under its
  // decorator, and the controller: R = a plan (reachable goal, no global obstacle) and no local
  // obstacle.
  const auto plan_and_follow = [](const Valuation& v) {
    return v("GoalReachable") && !v(kObstacleGlobal) && !v(kObstacleLocal);
  };
  for (const char* file :
       {"nav2/navigate_w_replanning_time.xml", "nav2/navigate_w_replanning_distance.xml",
        "nav2/navigate_w_replanning_speed.xml", "nav2/navigate_w_replanning_only_if_goal_is_updated.xml"}) {
    SCOPED_TRACE(file);
    expect_requirements(read(file, kNav2Model), plan_and_follow);
  }
  // Replanning only if the path became invalid: with the goal unchanged and the path valid the
  // ReactiveSequence succeeds and the planner is skipped, so the path must then be held already
  // (ValidatePath reads PathValid only); otherwise the planner must succeed.
  expect_requirements(read("nav2/navigate_w_replanning_only_if_path_becomes_invalid.xml", kNav2Model),
                      [](const Valuation& v) {
                        const bool skipped = !v("GoalChanged") && v("PathValid");
                        const bool plan = v("GoalReachable") && !v(kObstacleGlobal);
                        return (skipped ? v("HasPath") : plan) && !v(kObstacleLocal);
                      });
  // Odometry calibration: Repeat 3 of a square of DriveOnHeading and Spin: the local costmap
  // must be free (nothing clears it).
  expect_requirements(read("nav2/odometry_calibration.xml", kNav2Model),
                      [](const Valuation& v) { return !v(kObstacleLocal); });
  // Following a point keeps running until FollowPath fails: refused, with its line.
  expect_refused(read("nav2/follow_point.xml", kNav2Model), 18, "KeepRunningUntilFailure cannot be modelled exactly");
}

// `cbtreq export` of a navigator with its model beside it: Nav2's file as it was (its
// RecoveryNodes, PipelineSequence and RoundRobin, names and ports unchanged) with the model
// written in, which alone (the palette still included) reads as the same model and answer;
// and its JSON document, which does too.
TEST(RealTrees, ANav2NavigatorExportsWithItsModelWrittenIn) {
  SKIP_WITHOUT_REAL_TREES();
  for (const char* file :
       {"nav2/navigate_w_replanning_time.xml", "nav2/navigate_through_poses_w_replanning_and_recovery.xml"}) {
    SCOPED_TRACE(file);
    const nlohmann::ordered_json doc = body_of(file, kNav2Model);
    const std::optional<api::Skeleton> s = api::model_written_in(doc.dump(), {});
    ASSERT_TRUE(s);
    ASSERT_FALSE(s->problem) << api::to_body(*s->problem);
    const std::string original = text_of(real_trees() / file);
    const std::size_t end = original.rfind("</root>");
    EXPECT_EQ(s->xml.substr(0, end), original.substr(0, end));  // the file up to its end, unchanged
    nlohmann::ordered_json alone = {{"btcpp_xml", s->xml}};
    alone["btcpp_includes"] = {{"nav2_tree_nodes.xml", doc["btcpp_includes"]["nav2_tree_nodes.xml"]}};
    const api::Parsed before = api::parse_request(doc.dump(), {}), after = api::parse_request(alone.dump(), {});
    ASSERT_TRUE(before.request && after.request) << api::to_body(after.problem);
    Options o = before.request->options;
    o.timeout_ms = test::kTestBudget.count();
    EXPECT_EQ(api::render_formula(solve(after.request->model, o).requirements.formula, after.request->model),
              api::render_formula(solve(before.request->model, o).requirements.formula, before.request->model));
    // and as JSON (cbtreq export --format json): the same conditions, in order, and answer
    const api::Parsed json = api::parse_request(api::to_document(*before.request).dump(2), {});
    ASSERT_TRUE(json.request) << api::to_body(json.problem);
    EXPECT_EQ(json.request->model.conditions, before.request->model.conditions);
    EXPECT_EQ(json.request->model.nodes.size(), before.request->model.nodes.size());
    EXPECT_EQ(api::render_formula(solve(json.request->model, o).requirements.formula, json.request->model),
              api::render_formula(solve(before.request->model, o).requirements.formula, before.request->model));
  }
}

TEST(RealTrees, Nav2NavigatorWithRecovery) {
  SKIP_WITHOUT_REAL_TREES();
  // navigate_through_poses_w_replanning_and_recovery: RecoveryNode(6) of A = the pipeline and
  // R = the recovery branch.
  //  - A's planning succeeds at once iff S (goal unchanged, nearby, path held and valid) or the
  //    goal is reachable and the global costmap free, or a planner recovery helps (it clears
  //    the global costmap, then the planner runs again).
  //  - A's following succeeds iff the local costmap is free or a controller recovery helps (it
  //    clears the local one).
  //  - When A fails, R needs a recovery that helps; with the goal changed R's ReactiveFallback
  //    succeeds on GoalUpdated without clearing anything, and A fails again the same way; else
  //    the RoundRobin's first child clears both costmaps, after which A succeeds iff planning
  //    can (S or a reachable goal). Later turns run Spin, Wait, BackUp: they change nothing.
  expect_requirements(
      read("nav2/navigate_through_poses_w_replanning_and_recovery.xml", kNav2Model), [](const Valuation& v) {
        const bool s = !v("GoalChanged") && v("GoalNearby") && v("HasPath") && v("PathValid");
        const bool plan = s || (v("GoalReachable") && (!v(kObstacleGlobal) || v("PlannerRecoverable")));
        const bool follow = !v(kObstacleLocal) || v("ControllerRecoverable");
        const bool recovered =
            (v("ControllerRecoverable") || v("PlannerRecoverable")) && !v("GoalChanged") && (s || v("GoalReachable"));
        return (plan && follow) || recovered;
      });
}

// A completed model file without what the skeleton inserted: each comment saying where an ID is
// used (with the newline and indentation after it) and the `attributes`.
std::string without_insertions(std::string text, const std::vector<std::string>& attributes) {
  for (std::size_t at = 0; (at = text.find("<!-- ", at)) != std::string::npos;) {
    const std::size_t end = text.find("-->", at);
    if (text.find(": used ", at) > end) {
      at = end;
      continue;
    }
    const std::size_t next = text.find_first_not_of(' ', text.find('\n', end) + 1);
    text.erase(at, next - at);
  }
  for (const std::string& a : attributes)
    for (std::size_t at; (at = text.find(a)) != std::string::npos;) text.erase(at, a.size());
  return text;
}

TEST(RealTrees, ModelSkeletonOfANav2NavigatorFromItsPalette) {
  SKIP_WITHOUT_REAL_TREES();
  // cbtreq model with Nav2's palette as the model file: the palette kept, its entries for the
  // tree's IDs completed in place, Nav2's control nodes given their kinds.
  const std::string palette = text_of(real_trees() / "nav2" / "nav2_tree_nodes.xml");
  nlohmann::ordered_json doc = {{"btcpp_xml", text_of(real_trees() / "nav2" / "navigate_w_replanning_time.xml")},
                                {"btcpp_includes", {{"nav2_tree_nodes.xml", palette}}},
                                {"btcpp_model", "nav2_tree_nodes.xml"}};
  const api::Skeleton s = api::model_skeleton(doc.dump(), {});
  ASSERT_FALSE(s.problem) << api::to_body(*s.problem);
  EXPECT_EQ(s.added, 6u);  // PipelineSequence, the two selectors, RateController, the planner, FollowPath
  EXPECT_NE(s.xml.find(R"(<Control ID="PipelineSequence" kind="pipeline_sequence"/>)"), std::string::npos);
  EXPECT_NE(s.xml.find(R"(<Action ID="ComputePathToPose" pre="" post="">)"), std::string::npos);
  EXPECT_NE(s.xml.find(R"(<Decorator ID="RateController" kind="">)"), std::string::npos);
  // everything else as it was: removing what was inserted gives the palette back
  EXPECT_EQ(without_insertions(s.xml, {R"( pre="" post="")", R"( kind="pipeline_sequence")", R"( kind="")"}), palette);
}

}  // namespace
}  // namespace cbt
