#include "api/why.hpp"

#include "api/response.hpp"

namespace cbt::api {
namespace {

std::string at_step(std::size_t step) { return " at step " + std::to_string(step + 1); }

// What a false literal means at a leaf: an action needs it, a condition's literal is false.
std::string false_literal_words(const Node& n, Lit l, const Model& m) {
  if (n.type == NodeType::condition) return m.conditions[l.cond] + (l.positive ? " is false" : " is true");
  return "needs " + render_literal(l, m);
}

}  // namespace

std::string node_words(NodeId id, const Request& req) {
  const Model& m = req.model;
  const Node& n = m.nodes[id];
  std::string out(to_string(n.type));
  if (n.type == NodeType::action) out += " " + m.actions[n.action].name;
  if (n.type == NodeType::condition) out += " " + render_literal(n.lit, m);
  if (!req.node_names[id].empty()) out += " \"" + req.node_names[id] + "\"";
  if (!req.node_lines.empty() && req.node_lines[id] > 0) out += " (line " + std::to_string(req.node_lines[id]) + ")";
  return out;
}

std::string reason_text(const FailureReason& r, const TracedRun& run, const Request& req) {
  const Model& m = req.model;
  const NodeId id = run.trace[r.step].node;
  const Node& n = m.nodes[id];
  const std::string who = node_words(id, req);
  using Why = FailureReason::Why;
  switch (r.why) {
    case Why::false_goal: return who + ": succeeded, but the goal needs " + render_literal(*r.lit, m) + " at the end";
    case Why::never_returns: return who + ": returns RUNNING forever";
    case Why::false_literal: return who + at_step(r.step) + ": " + false_literal_words(n, *r.lit, m);
    case Why::by_outcome: return who + at_step(r.step) + ": failed by its outcome (may_fail)";
    case Why::always_fails:
      return who + at_step(r.step) + (n.type == NodeType::force_failure ? ": forces Failure" : ": always fails");
    case Why::child_succeeded: return who + at_step(r.step) + ": its child succeeded";
    case Why::every_child: return who + at_step(r.step) + ": every child failed";
    case Why::past_last:
      return who + at_step(r.step) + ": its last child returned, without wrap_around (" + std::to_string(r.count) +
             (r.count == 1 ? " child" : " children") + " failed)";
    case Why::children_failed: return who + at_step(r.step) + ": " + std::to_string(r.count) + " children failed";
    case Why::no_else: return who + at_step(r.step) + ": its condition failed and it has no else branch";
    case Why::child_failed: break;
  }
  if (n.children.size() == 1) return who + at_step(r.step) + ": its child failed";
  return who + at_step(r.step) + ": child " + std::to_string(r.child + 1) + " failed";
}

std::string plan_failure_text(const PlanFailure& f, const Request& req) {
  const std::string who = node_words(f.alternative, req);
  if (!f.explained) return who + ": not explained (its plans branch past what the search follows)";
  if (f.false_goal)
    return who + ": its plans end with the goal's " + render_literal(*f.false_goal, req.model) + " false";
  if (!f.leaf) return who + ": every plan fails";
  return who + ": " + node_words(*f.leaf, req) + " at plan step " + std::to_string(f.step + 1) + ": " +
         false_literal_words(req.model.nodes[*f.leaf], *f.false_literal, req.model);
}

}  // namespace cbt::api
