// Why a run fails (core/explain/failure_reasons.hpp) on the failing runs of random trees: the
// reasons form a tree down the failing nodes (each a step of a child of its parent's node), a
// fallback's or a parallel's reasons are its failed children, a sequence's is a child that
// failed, and every deepest reason is a leaf's false literal, a failure by outcome or a node
// that fails by itself; and the sentences of a documented example (api/why.hpp).
#include <gtest/gtest.h>

#include <random>

#include "api/btcpp_xml.hpp"
#include "api/response.hpp"
#include "bench/generators.hpp"
#include "core/explain/failure_reasons.hpp"
#include "tests/support.hpp"

namespace cbt {
namespace {

using Why = FailureReason::Why;

bench::RandomParams reason_trees(std::uint32_t i) {
  bench::RandomParams p;
  p.conditions = 3 + i % 5;
  p.nodes = 4 + i % 40;
  p.decorator_share = 0.3;
  p.parallel_share = i % 3 == 0 ? 0.2 : 0;
  p.btcpp_share = i % 3 == 1 ? 0.25 : 0;
  p.nav2_share = i % 4 == 1 ? 0.2 : 0;
  return p;
}

// Whether reason r's node fails by itself: the deepest reasons.
bool ends_there(const FailureReason& r) {
  return r.why == Why::false_literal || r.why == Why::by_outcome || r.why == Why::always_fails ||
         r.why == Why::child_succeeded || r.why == Why::false_goal || r.why == Why::never_returns;
}

void expect_reasons_of(const Model& m, const TracedRun& run, const std::string& where) {
  const std::vector<FailureReason> reasons = failure_reasons(m, run);
  ASSERT_FALSE(reasons.empty()) << where;
  EXPECT_EQ(reasons[0].depth, 0u) << where;
  EXPECT_EQ(run.trace[reasons[0].step].node, 0u) << where;
  for (std::size_t k = 0; k < reasons.size(); ++k) {
    const FailureReason& r = reasons[k];
    const NodeId id = run.trace[r.step].node;
    const Node& n = m.nodes[id];
    if (r.why != Why::false_goal && r.why != Why::never_returns) {
      EXPECT_EQ(run.trace[r.step].status, TickStatus::failure) << where << " reason " << k;
    }
    // its causes: the reasons one deeper until the next one no deeper
    std::vector<NodeId> causes;
    for (std::size_t c = k + 1; c < reasons.size() && reasons[c].depth > r.depth; ++c)
      if (reasons[c].depth == r.depth + 1) causes.push_back(run.trace[reasons[c].step].node);
    for (NodeId c : causes)
      EXPECT_NE(std::find(n.children.begin(), n.children.end(), c), n.children.end()) << where << " reason " << k;
    if (ends_there(r)) {
      EXPECT_TRUE(causes.empty()) << where;
      if (r.why == Why::false_literal) {
        EXPECT_EQ(r.lit, run.trace[r.step].false_literal) << where;
      }
      if (r.why == Why::by_outcome) {
        EXPECT_TRUE(run.trace[r.step].chosen_failure) << where;
      }
      if (r.why == Why::always_fails) {
        EXPECT_TRUE(n.type == NodeType::always_failure || n.type == NodeType::force_failure) << where;
      }
      continue;
    }
    if (r.why == Why::past_last) {
      EXPECT_EQ(n.type, NodeType::round_robin) << where;
      EXPECT_FALSE(n.wrap_around) << where;
      EXPECT_EQ(causes.size(), r.count) << where;
      continue;
    }
    ASSERT_FALSE(causes.empty()) << where << " reason " << k << " (" << to_string(n.type) << ")";
    if (r.why == Why::every_child) {
      EXPECT_EQ(causes.size(), n.children.size()) << where << " reason " << k;
    }
    if (r.why == Why::child_failed) {
      EXPECT_EQ(causes.size(), 1u) << where;
      EXPECT_EQ(causes[0], n.children[r.child]) << where;
    }
    if (r.why == Why::children_failed) {
      EXPECT_EQ(causes.size(), r.count) << where;
    }
  }
}

TEST(FailureReasons, GoDownTheFailingNodesOfRandomRuns) {
  const Deadline deadline{test::kTestBudget};
  std::size_t runs = 0, every = 0, deep = 0;
  for (std::uint32_t i = 0; i < 400; ++i) {
    const Model m = bench::random_tree(20261226 + i, reason_trees(i));
    const OutcomeChoice outcomes = i % 2 == 0 ? OutcomeChoice{} : OutcomeChoice{true, 2};
    for_each_run(
        m, {}, deadline,
        [&](TracedRun&& run) {
          if (run.success) return true;
          const std::string where = "tree " + std::to_string(i) + " run " + std::to_string(runs);
          expect_reasons_of(m, run, where);
          ++runs;
          for (const FailureReason& r : failure_reasons(m, run)) {
            every += r.why == Why::every_child ? 1 : 0;
            deep += r.depth >= 3 ? 1 : 0;
          }
          return runs % 50 != 0;  // some runs of each tree
        },
        true, outcomes);
  }
  EXPECT_GT(runs, 1000u);
  EXPECT_GT(every, 200u);
  EXPECT_GT(deep, 200u);
}

api::Overrides locked_without_key() {
  api::Overrides o;
  o.initial_state = std::vector<std::string>{"Locked", "!HasKey"};
  return o;
}

// The door tree of examples/exec_outcomes_door.xml from a state without the key: the
// fallback resumed at its retry (BehaviorTree.CPP 4 pauses between a retry's attempts) failed
// with both children, the condition in the root's earlier tick.
TEST(FailureReasons, NameTheNodesStepsAndLines) {
  const api::Parsed parsed = api::parse_btcpp(R"(<root BTCPP_format="4" main_tree_to_execute="Door">
  <BehaviorTree ID="Door">
    <Sequence name="enter">
      <Fallback name="unlock it">
        <Inverter><Condition ID="Locked"/></Inverter>
        <RetryUntilSuccessful num_attempts="2"><Action ID="Unlock"/></RetryUntilSuccessful>
      </Fallback>
      <Action ID="Open"/>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Condition ID="Locked"/>
    <Action ID="Unlock" pre="HasKey" post="!Locked"/>
    <Action ID="Open" pre="!Locked"/>
  </TreeNodesModel>
</root>)",
                                              {}, {}, locked_without_key());
  ASSERT_TRUE(parsed.request) << api::to_body(parsed.problem);
  const api::Request& req = *parsed.request;
  Options o = req.options;
  Workspace workspace;
  const StandaloneCheck c = check_state_alone(req.model, *req.initial_state, o, workspace);
  ASSERT_EQ(c.status, Status::solved) << c.message;
  const nlohmann::ordered_json check = api::render_check(req, c.check);
  std::vector<std::string> lines;
  for (const auto& w : check["why"])
    lines.push_back(std::string(w["depth"].get<int>() * 2, ' ') + w["text"].get<std::string>());
  EXPECT_EQ(lines, (std::vector<std::string>{
                       "sequence \"enter\" (line 3) at step 7: child 1 failed",
                       "  fallback \"unlock it\" (line 4) at step 8: every child failed",
                       "    inverter (line 5) at step 3: its child succeeded",
                       "    retry (line 6) at step 9: its child failed",
                       "      action Unlock (line 6) at step 10: needs HasKey",
                   }))
      << check.dump(2);
}

}  // namespace
}  // namespace cbt
