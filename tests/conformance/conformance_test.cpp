// The conformance suite: cbtreq's execution semantics against BehaviorTree.CPP 4.10.0 itself.
//
// Each tree is written as the BehaviorTree.CPP XML cbtreq reads (to_btcpp(), then rewritten the
// ways real files differ: thresholds counted from the end, parts of the tree moved into
// <SubTree>s), read back by cbtreq (parse_btcpp()) and by BehaviorTree.CPP's factory, whose
// leaves are synchronous and follow the <TreeNodesModel> entries cbtreq read: an action
// succeeds and applies `post` when every literal of `pre` holds, else fails; a condition
// succeeds iff its literal holds. From every initial state a fresh tree is ticked as an
// application does (tickExactlyOnce() while the root returns RUNNING: tickWhileRunning()
// without its sleep, so that a tree that never returns can be cut off), and the status, the
// final state and whether the state is in R are compared with cbtreq's run (tick_from()) and
// with the answer of every way to R (summaries, enumeration, elimination). Actions with
// may_fail take their outcomes from a schedule in the runtime, and every schedule is ticked: the
// robust and possible answers are compared with what every combination, and some, does.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <random>
#include <sstream>

#include <gtest/gtest.h>
#include <pugixml.hpp>

#include "api/btcpp_model.hpp"
#include "api/btcpp_xml.hpp"
#include "bench/generators.hpp"
#include "core/core.hpp"
#include "tests/conformance/runtime.hpp"
#include "tests/support.hpp"

namespace cbt::test {
namespace {

// The XML rewritten as real files differ: each Parallel threshold and ParallelAll max_failures
// counted from the end at random (-1 is the last child), and inner nodes moved at random into
// a <BehaviorTree> of their own that a <SubTree> names, with a port remapped or _autoremap.
std::string rewritten(const std::string& xml, std::mt19937& rng) {
  pugi::xml_document doc;
  doc.load_string(xml.c_str());
  pugi::xml_node root = doc.child("root");
  std::vector<pugi::xml_node> inner;
  std::vector<pugi::xml_node> stack{root.child("BehaviorTree").first_child()};
  while (!stack.empty()) {
    pugi::xml_node n = stack.back();
    stack.pop_back();
    const auto k = static_cast<int>(std::distance(n.children().begin(), n.children().end()));
    for (const char* count : {"success_count", "failure_count", "max_failures"})
      if (pugi::xml_attribute a = n.attribute(count); a && rng() % 2) a = a.as_int() - k - 1;
    if (k > 0 && n != root.child("BehaviorTree").first_child()) inner.push_back(n);
    for (pugi::xml_node c : n.children()) stack.push_back(c);
  }
  int made = 0;
  for (pugi::xml_node n : inner) {
    if (rng() % 4) continue;
    const std::string id = "Part" + std::to_string(made++);
    pugi::xml_node tree = root.insert_child_after("BehaviorTree", root.child("BehaviorTree"));
    tree.append_attribute("ID") = id.c_str();
    pugi::xml_node call = n.parent().insert_child_before("SubTree", n);
    call.append_attribute("ID") = id.c_str();
    if (rng() % 2) call.append_attribute("target") = "{goal}";  // a port remapped: the leaves read none
    if (rng() % 3 == 0) call.append_attribute("_autoremap") = "true";
    tree.append_move(n);
  }
  std::ostringstream out;
  doc.save(out, "  ");
  return out.str();
}

void expect_runs_alike(const Model& m, const std::string& xml, const std::string& what);

// `xml` ticked in BehaviorTree.CPP from every state, against cbtreq's reading of it.
void expect_conforms(const std::string& xml, const std::string& what) {
  const api::Parsed parsed = api::parse_btcpp(xml, {{"options", {{"semantics", "execution"}}}}, api::Limits{}, {});
  ASSERT_TRUE(parsed.request) << what << ": " << api::to_body(parsed.problem) << "\n" << xml;
  expect_runs_alike(parsed.request->model, xml, what);
}

void expect_runs_alike(const Model& m, const std::string& xml, const std::string& what) {
  ASSERT_LE(m.conditions.size(), 10u) << what;
  std::optional<Runtime> made;
  try {
    made.emplace(m, xml);
  } catch (const std::exception& e) {
    FAIL() << what << ": BehaviorTree.CPP refused it: " << e.what() << "\n" << xml;
  }
  Runtime& runtime = *made;
  std::vector<Result> answers;
  Options o;
  o.timeout_ms = kTestBudget.count();
  o.semantics = Semantics::execution;
  for (const Method& method : every_method(o)) {
    answers.push_back(solve(m, method.options));
    ASSERT_EQ(answers.back().status, Status::solved) << what << " " << method.name;
  }
  for (std::uint64_t s = 0; s < (std::uint64_t(1) << m.conditions.size()); ++s) {
    const std::vector<bool> initial = state_of(s, m.conditions.size());
    const Runtime::Run real = runtime.run(initial);
    if (!real.representable) continue;  // outside the domains' assumption
    const TickRun ours = tick_from(m, initial);
    const std::string at = what + " state " + std::to_string(s);
    ASSERT_EQ(static_cast<int>(ours.ending), static_cast<int>(real.ending)) << at << "\n" << xml;
    if (real.ending != Ending::never) {
      ASSERT_EQ(ours.final_state, real.final_state) << at << "\n" << xml;
    }
    bool in_r = real.ending == Ending::success;
    for (Lit l : m.goal) in_r = in_r && real.final_state[l.cond] == l.positive;
    if (!allowed(m, s)) continue;  // a don't-care of the answers
    for (std::size_t i = 0; i < answers.size(); ++i)
      ASSERT_EQ(evaluate(answers[i].requirements.dnf, initial), in_r)
          << at << " " << to_string(answers[i].stats.path) << "\n"
          << xml;
  }
}

// The i-th random tree of the suite: every node type cbtreq maps, 1 to 6 conditions; with
// `nav2`, Nav2's three control nodes too.
Model suite_tree(std::uint32_t i, bool nav2 = false) {
  bench::RandomParams p;
  p.conditions = 1 + i % 6;
  p.actions = 1 + i % 5;
  p.nodes = 2 + (7 * i) % 24;
  p.max_children = 3;
  p.parallel_share = 0.3;
  p.decorator_share = 0.3;
  p.btcpp_share = 0.25;
  p.memory_share = 0.4;
  p.nav2_share = nav2 ? 0.3 : 0;
  return bench::random_tree((nav2 ? 44000 : 33000) + i, p);
}

#ifdef CBTREQ_NAV2
constexpr bool kNav2 = true;
#else
constexpr bool kNav2 = false;
#endif
#define SKIP_WITHOUT_NAV2() \
  if (!kNav2) GTEST_SKIP() << "Nav2's control nodes are not compiled in: configure with -DCBTREQ_NAV2_SOURCE"

std::uint32_t suite_trees() {
  const char* n = std::getenv("CBTREQ_CONFORMANCE_TREES");
  return n ? static_cast<std::uint32_t>(std::stoul(n)) : 600;
}

// The random trees of the suite as XML, rewritten, each ticked in BehaviorTree.CPP.
void expect_random_trees_conform(bool nav2) {
  std::mt19937 rng(nav2 ? 44 : 33);
  const std::uint32_t trees = suite_trees();
  for (std::uint32_t i = 0; i < trees; ++i) {
    api::Request req;
    req.model = suite_tree(i, nav2);
    req.node_names.resize(req.model.nodes.size());
    expect_conforms(rewritten(api::to_btcpp(req), rng), "tree " + std::to_string(i));
    if (::testing::Test::HasFatalFailure()) return;
  }
}

TEST(Conformance, RandomTreesRunAsInBehaviorTreeCpp) { expect_random_trees_conform(false); }

// The same with Nav2's RecoveryNode, PipelineSequence and RoundRobin compiled in.
TEST(Conformance, RandomTreesWithNav2NodesRunAsInNav2) {
  SKIP_WITHOUT_NAV2();
  expect_random_trees_conform(true);
}

// What the random trees meet only by chance: a RoundRobin keeps its index across a
// RecoveryNode's retries and after its parent halts it (it had succeeded, so only its status is
// reset); without wrap_around it fails when its last child succeeds; a SequenceWithMemory that
// failed under a RecoveryNode resumes at the failed child on the retry; a PipelineSequence
// ticks its earlier children again while a later one is RUNNING.
// Whether BehaviorTree.CPP, ticking `xml` from `initial` under every combination of the
// may_fail actions' outcomes with at most `most` failures (depth first over the schedules, as
// the actions take them), succeeds and ends in the goal under some combination and under
// every one; nullopt past kMostSchedules schedules.
struct RealOutcomes {
  bool any = false, every = true;
};
constexpr std::size_t kMostSchedules = 4'096;
std::optional<RealOutcomes> real_outcomes(Runtime& runtime, const Model& m, const std::vector<bool>& initial,
                                          std::uint32_t most) {
  RealOutcomes out;
  std::vector<std::vector<bool>> todo = {{}};
  for (std::size_t runs = 0; !todo.empty(); ++runs) {
    if (runs == kMostSchedules) return std::nullopt;
    const std::vector<bool> schedule = std::move(todo.back());
    todo.pop_back();
    const Runtime::Run real = runtime.run(initial, schedule, most);
    if (real.ran_out) {
      for (const bool fail : {false, true}) {
        todo.push_back(schedule);
        todo.back().push_back(fail);
      }
      continue;
    }
    bool ok = real.ending == Ending::success;
    for (Lit l : m.goal) ok = ok && real.final_state[l.cond] == l.positive;
    out.any = out.any || ok;
    out.every = out.every && ok;
  }
  return out;
}

// Random trees whose actions may fail, ticked in BehaviorTree.CPP (and Nav2's nodes where they
// are compiled in) under every combination of outcomes: robust and possible R, by every
// method, are the states where every combination, and some, succeeds.
TEST(Conformance, RobustAndPossibleAreWhatBehaviorTreeCppDoesUnderEveryCombination) {
  const std::uint32_t trees = suite_trees() / 4;
  int compared = 0, differ = 0;
  for (std::uint32_t i = 0; i < trees; ++i) {
    api::Request req;
    req.model = suite_tree(i, kNav2 && i % 2 == 1);
    for (std::size_t a = 0; a < req.model.actions.size(); ++a)
      if ((i + a) % 2 == 0) {
        req.model.actions[a].may_fail = true;
        req.model.actions[a].post_fail = {{static_cast<CondId>(a % req.model.conditions.size()), a % 3 == 0}};
      }
    req.node_names.resize(req.model.nodes.size());
    const std::string xml = api::to_btcpp(req);
    const api::Parsed parsed = api::parse_btcpp(xml, {{"options", {{"semantics", "execution"}}}}, api::Limits{}, {});
    ASSERT_TRUE(parsed.request) << api::to_body(parsed.problem) << "\n" << xml;
    const Model& m = parsed.request->model;
    Runtime runtime(m, xml);
    for (const std::optional<std::uint32_t> k : {std::optional<std::uint32_t>(1), std::optional<std::uint32_t>()}) {
      const std::uint32_t most = k.value_or(~std::uint32_t(0));
      std::vector<std::optional<RealOutcomes>> real;
      bool reachable = true;
      for (std::uint64_t s = 0; s < (std::uint64_t(1) << m.conditions.size()) && reachable; ++s) {
        real.push_back(real_outcomes(runtime, m, state_of(s, m.conditions.size()), most));
        reachable = real.back().has_value();
      }
      if (!reachable) continue;  // too many combinations to tick them all
      for (const OutcomeMode mode : {OutcomeMode::robust, OutcomeMode::possible}) {
        Options o;
        o.timeout_ms = kTestBudget.count();
        o.semantics = Semantics::execution;
        o.outcomes = mode;
        o.max_failures = k;
        for (const Method& method : every_method(o)) {
          const Result res = solve(m, method.options);
          if (res.status == Status::too_large) continue;  // the runs path's limit
          ASSERT_EQ(res.status, Status::solved) << "tree " << i << " " << method.name << ": " << res.message;
          for (std::uint64_t s = 0; s < real.size(); ++s) {
            if (!allowed(m, s)) continue;
            const bool truth = mode == OutcomeMode::robust ? real[s]->every : real[s]->any;
            ASSERT_EQ(evaluate(res.requirements.dnf, state_of(s, m.conditions.size())), truth)
                << "tree " << i << " " << to_string(mode) << " k " << (k ? std::to_string(*k) : "unbounded") << " "
                << method.name << " state " << s << "\n"
                << xml;
            differ += real[s]->any != real[s]->every ? 1 : 0;
          }
          ++compared;
        }
      }
    }
  }
  std::cout << compared << " answers compared, " << differ << " states where outcomes differ\n";
  EXPECT_GT(compared, static_cast<int>(trees));
  EXPECT_GT(differ, 100);  // failures must matter, or the test tests little
}

TEST(Conformance, Nav2NodesKeepTheirMemoryAsTheirSourcesSay) {
  SKIP_WITHOUT_NAV2();
  const std::string model = R"(<TreeNodesModel><Control ID="RecoveryNode" kind="recovery"/>
    <Control ID="RoundRobin" kind="round_robin"/><Control ID="PipelineSequence" kind="pipeline_sequence"/>
    <Action ID="FollowPath" pre="MapClear !Blocked" post="AtGoal"/><Action ID="ClearCostmap" pre="" post="MapClear"/>
    <Action ID="Spin" pre="" post=""/><Action ID="BackUp" pre="" post="!Blocked"/><Action ID="Flip" pre="" post="!x"/>
    <Condition ID="IsX" literal="x"/><Condition ID="IsB" literal="Blocked"/>
    <SubTree ID="Main" conditions="MapClear Blocked AtGoal x"/></TreeNodesModel>)";
  const std::string trees[] = {
      R"(<RecoveryNode number_of_retries="3"><FollowPath/>
         <RoundRobin><ClearCostmap/><Spin/><BackUp/></RoundRobin></RecoveryNode>)",
      R"(<RecoveryNode number_of_retries="3"><FollowPath/>
         <RoundRobin wrap_around="true"><Spin/><BackUp/></RoundRobin></RecoveryNode>)",
      R"(<Repeat num_cycles="2"><Sequence><RoundRobin><IsX/><BackUp/></RoundRobin><Flip/></Sequence></Repeat>)",
      R"(<RecoveryNode number_of_retries="2"><SequenceWithMemory><BackUp/><IsX/><FollowPath/></SequenceWithMemory>
         <Flip/></RecoveryNode>)",
      R"(<RecoveryNode number_of_retries="1"><SequenceWithMemory><IsX/><Spin/></SequenceWithMemory>
         <ClearCostmap/></RecoveryNode>)",
      R"(<PipelineSequence><IsX/><Repeat num_cycles="3"><Flip/></Repeat><FollowPath/></PipelineSequence>)",
      R"(<PipelineSequence><Inverter><IsB/></Inverter><Repeat num_cycles="2"><BackUp/></Repeat></PipelineSequence>)",
  };
  int k = 0;
  for (const std::string& tree : trees)
    expect_conforms(R"(<root BTCPP_format="4" main_tree_to_execute="Main"><BehaviorTree ID="Main">)" + tree +
                        "</BehaviorTree>" + model + "</root>",
                    "nav2 tree " + std::to_string(k++));
}

// The issue's two trees, with BehaviorTree.CPP's answers.
TEST(Conformance, APausedRepeatLetsTheParallelAndTheReactiveSequenceGoOn) {
  const std::string model =
      R"(<TreeNodesModel><Action ID="Dock" pre="" post=""/><Action ID="OpenDoor" pre="" post="!B"/>
    <Action ID="SetX" pre="" post="x"/><Condition ID="NotX" literal="!x"/><Condition ID="IsB" literal="B"/>
    <SubTree ID="Main" conditions="B x"/></TreeNodesModel>)";
  expect_conforms(R"(<root BTCPP_format="4" main_tree_to_execute="Main"><BehaviorTree ID="Main">
    <Parallel success_count="1" failure_count="1"><Repeat num_cycles="2"><Dock/></Repeat><OpenDoor/></Parallel>
    </BehaviorTree>)" +
                      model + "</root>",
                  "parallel");
  expect_conforms(R"(<root BTCPP_format="4" main_tree_to_execute="Main"><BehaviorTree ID="Main">
    <ReactiveSequence><NotX/><Repeat num_cycles="2"><SetX/></Repeat></ReactiveSequence>
    </BehaviorTree>)" +
                      model + "</root>",
                  "reactive");
}

// Every example of examples/ that the execution semantics takes, as XML (examples/NAME.xml is
// that XML: tests/server/cli_test.cpp keeps them so). nav2_navigate.xml, XML only, is not
// ticked: its RateController is no node of the suite's runtime.
TEST(Conformance, EveryExampleRunsAsInBehaviorTreeCpp) {
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(CBTREQ_SOURCE_DIR "/examples")) {
    const std::string path = entry.path().string();
    if (entry.path().extension() != ".json" || path.find(".expected.") != std::string::npos) continue;
    std::ifstream in(path);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    api::Parsed p = api::parse_request(text, api::Limits{});
    if (!p.request || p.request->model.conditions.size() > 10 ||
        !validate(p.request->model, Semantics::execution).empty())
      continue;
    const std::vector<Node>& nodes = p.request->model.nodes;
    if (!kNav2 && std::any_of(nodes.begin(), nodes.end(), [](const Node& n) {
          return n.type == NodeType::recovery || n.type == NodeType::pipeline_sequence ||
                 n.type == NodeType::round_robin;
        }))
      continue;  // Nav2's nodes are not compiled in
    expect_conforms(api::to_btcpp(*p.request), path);
    if (HasFatalFailure()) return;
    ++checked;
  }
  EXPECT_GT(checked, 10);
}

// The integer keys of the scripted trees (n of 0, 1, 2; k of 0, 1) and the enums they meet.
constexpr const char* kEnums = "RED=0 GREEN=1 BLUE=2";
std::string number_of(const std::string& key, std::mt19937& rng) {
  static const char* const kValues[] = {"0", "1", "2", "RED", "GREEN", "BLUE", "0x1"};
  return key == "k" ? (rng() % 2 ? "0" : "1") : kValues[rng() % 7];
}

// A random expression of BehaviorTree.CPP's scripts over `names` and the integer keys `numbers`:
// keys (at times through `@`, the root blackboard), true and false, !, &&, ||, == and !=, an
// integer key compared with an integer, an enum or the other integer key, with parentheses or
// without (both parsers then decide the precedence).
std::string expression(const std::vector<std::string>& names, const std::vector<std::string>& numbers,
                       std::mt19937& rng, int depth = 0) {
  auto key = [&] { return (rng() % 6 == 0 ? "@" : "") + names[rng() % names.size()]; };
  auto sub = [&] { return expression(names, numbers, rng, depth + 1); };
  auto compared = [&] {
    const std::string& n = numbers[rng() % numbers.size()];
    const std::string other = rng() % 4 == 0 ? numbers[rng() % numbers.size()] : number_of(n, rng);
    return "(" + n + (rng() % 2 ? " == " : " != ") + other + ")";  // a chain would compare a number with a truth value
  };
  switch (rng() % (depth >= 2 ? 3 : 9)) {
    case 0: return numbers.empty() || rng() % 2 ? key() : compared();
    case 1: return key();
    case 2: return rng() % 2 ? "true" : "false";
    case 3: return "!" + (rng() % 2 ? key() : "(" + sub() + ")");
    case 4: return sub() + " && " + sub();
    case 5: return sub() + " || " + sub();
    case 6: return sub() + " == " + sub();
    case 7: return sub() + " != " + sub();
    default: return "(" + sub() + ")";
  }
}

// Assignments of true, false or an expression (an integer to an integer key) to one to three
// keys, separated by ';' or by nothing.
std::string assignments(const std::vector<std::string>& names, const std::vector<std::string>& numbers,
                        std::mt19937& rng) {
  std::string code;
  bool after_expression = false;  // then a ';' (the next statement could continue it)
  for (std::uint64_t k = 0, n = 1 + rng() % 3; k < n; ++k) {
    const bool number = !numbers.empty() && rng() % 3 == 0;
    const bool expression_value = !number && rng() % 4 == 0;  // read where the statement stands
    const std::string key = number ? numbers[rng() % numbers.size()] : names[rng() % names.size()];
    const std::string value = number             ? number_of(key, rng)
                              : expression_value ? expression(names, numbers, rng, 2)
                              : rng() % 2        ? "true"
                                                 : "false";
    code += (k == 0 ? "" : after_expression || rng() % 3 ? "; " : " ") + key + (rng() % 2 ? " := " : " = ") + value;
    after_expression = expression_value;
  }
  return code;
}

// The XML with scripts at random: conditions as ScriptConditions, actions as Scripts, nodes
// with scripting attributes (skips where a skipped child is modelled) or under a Precondition,
// then parts moved into subtrees (rewritten()), each <SubTree> passing the keys on by
// _autoremap, by `key="{key}"` or by `key="{=}"`.
std::string scripted(const std::string& xml, const std::vector<std::string>& names, std::mt19937& rng) {
  pugi::xml_document doc;
  doc.load_string(xml.c_str());
  std::vector<std::string> numbers;
  if (names.size() <= 4) numbers = rng() % 2 ? std::vector<std::string>{"n", "k"} : std::vector<std::string>{"n"};
  if (!numbers.empty()) {
    pugi::xml_node models = doc.child("root").child("TreeNodesModel");
    pugi::xml_node main = models.find_child_by_attribute("SubTree", "ID", "Main");
    if (!main) (main = models.prepend_child("SubTree")).append_attribute("ID") = "Main";
    main.append_attribute("enums") = kEnums;
  }
  pugi::xml_node main = doc.child("root").child("BehaviorTree");
  std::vector<pugi::xml_node> nodes;
  for (std::vector<pugi::xml_node> todo{main.first_child()}; !todo.empty();) {
    pugi::xml_node n = todo.back();
    todo.pop_back();
    nodes.push_back(n);
    for (pugi::xml_node c : n.children()) todo.push_back(c);
  }
  auto chance = [&](int percent) { return static_cast<int>(rng() % 100) < percent; };
  for (pugi::xml_node n : nodes) {
    const std::string parent = n.parent().name();
    const bool siblings = n.previous_sibling() || n.next_sibling();
    const bool skips = parent == "BehaviorTree" || (siblings && (parent == "Sequence" || parent == "ReactiveSequence" ||
                                                                 parent == "Fallback" || parent == "ReactiveFallback"));
    if (std::string_view(n.name()) == "Condition" && chance(25)) {
      n.set_name("ScriptCondition");
      n.remove_attribute("ID");
      n.append_attribute("code") = expression(names, numbers, rng).c_str();
    } else if (std::string_view(n.name()) == "Action" && chance(20)) {
      n.set_name("Script");
      n.remove_attribute("ID");
      n.append_attribute("code") = assignments(names, numbers, rng).c_str();
    }
    for (const char* attr : {"_failureIf", "_successIf"})
      if (chance(10)) n.append_attribute(attr) = expression(names, numbers, rng).c_str();
    for (const char* attr : {"_onSuccess", "_onFailure", "_post"})
      if (chance(10)) n.append_attribute(attr) = assignments(names, numbers, rng).c_str();
    if (skips && chance(12)) n.append_attribute("_skipIf") = expression(names, numbers, rng).c_str();
    if (skips && chance(6)) n.append_attribute("_while") = expression(names, numbers, rng).c_str();
    if (chance(10)) {
      pugi::xml_node guard = n.parent().insert_child_before("Precondition", n);
      guard.append_attribute("if") = expression(names, numbers, rng).c_str();
      const int pick = static_cast<int>(rng() % (skips ? 4 : 3));
      if (pick > 0) guard.append_attribute("else") = pick == 1 ? "FAILURE" : pick == 2 ? "SUCCESS" : "SKIPPED";
      guard.append_move(n);
    }
  }
  std::ostringstream out;
  doc.save(out, "  ");
  pugi::xml_document moved;
  moved.load_string(rewritten(out.str(), rng).c_str());
  for (pugi::xml_node tree : moved.child("root").children("BehaviorTree"))
    for (std::vector<pugi::xml_node> todo{tree.first_child()}; !todo.empty();) {
      pugi::xml_node n = todo.back();
      todo.pop_back();
      for (pugi::xml_node c : n.children()) todo.push_back(c);
      if (std::string_view(n.name()) != "SubTree") continue;
      n.remove_attribute("_autoremap");
      const std::uint64_t how = rng() % 3;
      if (how == 0) n.append_attribute("_autoremap") = "true";
      for (const std::vector<std::string>* keys : {&names, static_cast<const std::vector<std::string>*>(&numbers)})
        for (const std::string& name : *keys)
          if (how > 0) n.append_attribute(name.c_str()) = how == 1 ? ("{" + name + "}").c_str() : "{=}";
    }
  std::ostringstream final_text;
  moved.save(final_text, "  ");
  return final_text.str();
}

// Random trees with BehaviorTree.CPP's scripts in them, ticked in BehaviorTree.CPP: most are
// read (cbtreq refuses what it does not model: a parent of skipped children only, a _while
// over a node that may return RUNNING, a pre-condition that BehaviorTree.CPP would not check
// again, a number met as a truth value), and each read one runs alike from every state.
constexpr const char* kRefusals[] = {"may be skipped",        "_while on ",
                                     "without resetting it",  "compared with a truth value",
                                     "used as a truth value", "assigns a truth value to the key",
                                     "a key holds either"};

TEST(Conformance, ScriptsRunAsInBehaviorTreeCpp) {
  std::mt19937 rng(55);
  const std::uint32_t trees = suite_trees();
  std::uint32_t read = 0;
  for (std::uint32_t i = 0; i < trees; ++i) {
    api::Request req;
    req.model = suite_tree(i);
    req.node_names.resize(req.model.nodes.size());
    const std::string xml = scripted(api::to_btcpp(req), req.model.conditions, rng);
    const api::Parsed parsed = api::parse_btcpp(xml, {{"options", {{"semantics", "execution"}}}}, api::Limits{}, {});
    if (!parsed.request) {
      for (const api::ProblemError& e : parsed.problem.errors)
        ASSERT_TRUE(std::any_of(std::begin(kRefusals), std::end(kRefusals),
                                [&](const char* why) { return e.detail.find(why) != std::string::npos; }))
            << "tree " << i << ": " << api::to_body(parsed.problem) << "\n"
            << xml;
      continue;
    }
    ++read;
    expect_runs_alike(parsed.request->model, xml, "scripted tree " + std::to_string(i));
    if (HasFatalFailure()) return;
  }
  EXPECT_GE(read, trees * 3 / 4);
}

// BehaviorTree.CPP's own scripted test trees (../shared/conformance/real-trees/btcpp), with the
// model of tests/api/real_trees_test.cpp written in (`cbtreq export --model`), ticked in
// BehaviorTree.CPP from every state: its Script's integers, Preconditions and scripting
// attributes run as cbtreq reads them.
TEST(Conformance, BehaviorTreeCppsScriptedTestTreesRunAsCbtreqReadsThem) {
  const std::string folder = CBTREQ_REAL_TREES;
  if (folder.empty() || !std::filesystem::is_directory(folder))
    GTEST_SKIP() << "no real-trees folder (-DCBTREQ_REAL_TREES=../shared/conformance/real-trees)";
  const std::string model = R"(<root BTCPP_format="4"><TreeNodesModel><Action ID="TestA" pre="" post="DoneA"/>
    <Action ID="TestB" pre="" post="DoneB"/><Action ID="TestC" pre="" post="DoneC"/>
    <SubTree ID="MainTree" goal="DoneC"/></TreeNodesModel></root>)";
  for (const char* file : {"test_precondition.xml", "test_skipping.xml"}) {
    std::ifstream in(folder + "/btcpp/" + file);
    const std::string tree((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const nlohmann::ordered_json doc = {
        {"btcpp_xml", tree}, {"btcpp_includes", {{"model.xml", model}}}, {"btcpp_model", "model.xml"}};
    const std::optional<api::Skeleton> with_model = api::model_written_in(doc.dump(), api::Limits{});
    ASSERT_TRUE(with_model && !with_model->problem) << file;
    expect_conforms(with_model->xml, file);
  }
}

// The model skeleton (`cbtreq model`) is a file BehaviorTree.CPP's own check accepts: alone,
// and written into the tree's file itself (the file as its own model file, which gains a
// <TreeNodesModel>: BehaviorTree.CPP takes one per file), with every custom ID registered.
TEST(Conformance, TheModelSkeletonPassesBehaviorTreeCppsCheck) {
  const std::string tree = R"(<root BTCPP_format="4">
  <BehaviorTree ID="Patrol">
    <PipelineSequence>
      <Condition ID="IsReady"/>
      <RoundRobin>
        <Navigate goal="{goal}" speed="1"/>
        <Throttle hz="2"><Dock/></Throttle>
      </RoundRobin>
      <Either><Dock/><Spin name="a--b"/><Navigate goal="home"/></Either>
    </PipelineSequence>
  </BehaviorTree>
</root>)";

  for (const nlohmann::ordered_json& doc :
       {nlohmann::ordered_json{{"btcpp_xml", tree}},
        nlohmann::ordered_json{
            {"btcpp_xml", tree}, {"btcpp_includes", {{"tree.xml", tree}}}, {"btcpp_model", "tree.xml"}}}) {
    const api::Skeleton s = api::model_skeleton(doc.dump(), api::Limits{});
    ASSERT_FALSE(s.problem) << api::to_body(*s.problem);
    EXPECT_EQ(s.added, 8u);
    EXPECT_EQ(btcpp_verdict(s.xml, {"IsReady", "Navigate", "Dock", "Spin"},
                            {"PipelineSequence", "RoundRobin", "Throttle", "Either"}),
              "")
        << s.xml;
  }
}

}  // namespace
}  // namespace cbt::test
