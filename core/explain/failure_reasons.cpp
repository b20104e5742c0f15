#include "core/explain/failure_reasons.hpp"

#include <algorithm>
#include <map>
#include <utility>

namespace cbt {
namespace {

class Reasons {
 public:
  Reasons(const Model& m, const TracedRun& run) : m_(m), trace_(run.trace), level_(m.nodes.size(), 0) {
    std::vector<NodeId> stack = {0};
    while (!stack.empty()) {
      const NodeId id = stack.back();
      stack.pop_back();
      for (NodeId c : m.nodes[id].children) {
        level_[c] = level_[id] + 1;
        stack.push_back(c);
      }
    }
    // end_[i]: the first step after i of a node no deeper than step i's: where its tick ends
    end_.assign(trace_.size(), trace_.size());
    std::vector<std::size_t> open;
    for (std::size_t i = 0; i < trace_.size(); ++i) {
      while (!open.empty() && level_[trace_[open.back()].node] >= level_[trace_[i].node]) {
        end_[open.back()] = i;
        open.pop_back();
      }
      open.push_back(i);
    }
  }

  std::vector<FailureReason> of(const TracedRun& run) {
    std::size_t root = 0;
    for (std::size_t i = 0; i < trace_.size(); ++i)
      if (trace_[i].node == 0) root = i;
    if (run.never_returns)
      add(0, root, FailureReason::Why::never_returns);
    else if (run.false_goal)
      add(0, root, FailureReason::Why::false_goal, run.false_goal);
    else if (!trace_.empty())
      explain(root, 0);
    return std::move(out_);
  }

 private:
  // The last step of each child up to the end of step i's tick, in the children's order, with
  // the child's position: within that tick, or (`earlier`) since the run began, for a node
  // whose children failed in the root's earlier ticks (a fallback resumed at a RUNNING child).
  std::vector<std::pair<std::uint32_t, std::size_t>> children_of(std::size_t i, bool earlier) const {
    const Node& n = m_.nodes[trace_[i].node];
    std::map<std::uint32_t, std::size_t> last;
    for (std::size_t j = earlier ? 0 : i + 1; j < end_[i]; ++j)
      if (level_[trace_[j].node] == level_[trace_[i].node] + 1)
        if (const auto at = std::find(n.children.begin(), n.children.end(), trace_[j].node); at != n.children.end())
          last[static_cast<std::uint32_t>(at - n.children.begin())] = j;
    return {last.begin(), last.end()};
  }

  void add(std::uint32_t depth, std::size_t step, FailureReason::Why why, std::optional<Lit> lit = std::nullopt,
           std::uint32_t child = 0, std::uint32_t count = 0) {
    FailureReason r;
    r.depth = depth;
    r.step = step;
    r.why = why;
    r.lit = lit;
    r.child = child;
    r.count = count;
    out_.push_back(r);
  }

  void leaf(std::size_t i, std::uint32_t depth) {
    const TickStep& s = trace_[i];
    if (s.chosen_failure)
      add(depth, i, FailureReason::Why::by_outcome);
    else if (s.false_literal)
      add(depth, i, FailureReason::Why::false_literal, s.false_literal);
    else
      add(depth, i, FailureReason::Why::always_fails);
  }

  void explain(std::size_t i, std::uint32_t depth) {
    const Node& n = m_.nodes[trace_[i].node];
    using Why = FailureReason::Why;
    if (n.children.empty()) return leaf(i, depth);
    if (n.type == NodeType::inverter) return add(depth, i, Why::child_succeeded);
    if (n.type == NodeType::force_failure) return add(depth, i, Why::always_fails);
    const NodeType base = base_type(n.type);
    const bool every = base == NodeType::fallback || base == NodeType::parallel || base == NodeType::parallel_all ||
                       (base == NodeType::round_robin && n.wrap_around);
    std::vector<std::pair<std::uint32_t, std::size_t>> failed;
    for (const auto& [child, step] : children_of(i, every))
      if (trace_[step].status == TickStatus::failure) failed.emplace_back(child, step);
    if (base == NodeType::round_robin && !n.wrap_around && failed.size() < n.children.size()) {
      add(depth, i, Why::past_last, std::nullopt, 0, static_cast<std::uint32_t>(failed.size()));
      for (const auto& f : failed) explain(f.second, depth + 1);
      return;
    }
    if (failed.empty()) return add(depth, i, Why::child_failed);
    if (every || base == NodeType::round_robin) {  // round_robin: every child failed
      const bool parallel = base == NodeType::parallel || base == NodeType::parallel_all;
      add(depth, i, parallel ? Why::children_failed : Why::every_child, std::nullopt, 0,
          static_cast<std::uint32_t>(failed.size()));
      for (const auto& f : failed) explain(f.second, depth + 1);
      return;
    }
    if (base == NodeType::if_then_else && n.children.size() == 2 && failed.back().first == 0) {
      add(depth, i, Why::no_else);
      return explain(failed.back().second, depth + 1);
    }
    // the child whose failure ended the tick: the one that failed last
    const auto last = *std::max_element(failed.begin(), failed.end(),
                                        [](const auto& a, const auto& b) { return a.second < b.second; });
    add(depth, i, Why::child_failed, std::nullopt, last.first);
    explain(last.second, depth + 1);
  }

  const Model& m_;
  const std::vector<TickStep>& trace_;
  std::vector<std::uint32_t> level_;  // each node's depth in the tree
  std::vector<std::size_t> end_;
  std::vector<FailureReason> out_;
};

}  // namespace

std::vector<FailureReason> failure_reasons(const Model& model, const TracedRun& run) {
  return Reasons(model, run).of(run);
}

}  // namespace cbt
