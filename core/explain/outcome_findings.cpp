#include "core/explain/outcome_findings.hpp"

#include <functional>
#include <optional>

#include "core/explain/deadline_solves.hpp"
#include "core/explain/failure_profile.hpp"
#include "core/model/assumption.hpp"

namespace cbt {
namespace {

// m's tree from `root`, each node with the children `children(id)` gives, renumbered in
// pre-order: a stack in place of recursion, each child list pushed backwards so that a child's
// subtree is laid out before its next sibling.
Model retreed(const Model& m, NodeId root, const std::function<std::vector<NodeId>(NodeId)>& children) {
  Model out = m;
  out.nodes.clear();
  std::vector<std::pair<NodeId, std::optional<NodeId>>> todo = {{root, std::nullopt}};  // (id in m, new parent)
  while (!todo.empty()) {
    const auto [id, parent] = todo.back();
    todo.pop_back();
    const auto at = static_cast<NodeId>(out.nodes.size());
    out.nodes.push_back(m.nodes[id]);
    out.nodes.back().children.clear();
    if (parent) out.nodes[*parent].children.push_back(at);
    const std::vector<NodeId> kids = children(id);
    for (auto c = kids.rbegin(); c != kids.rend(); ++c) todo.push_back({*c, at});
  }
  return out;
}

// The tree without the branch `child` of `parent`: a recovery replaced by its first child, a
// fallback without that child.
Model without_branch(const Model& m, NodeId parent, NodeId child) {
  if (m.nodes[parent].type == NodeType::recovery) {
    const NodeId first = m.nodes[parent].children[0];
    return retreed(m, parent == 0 ? first : 0, [&](NodeId id) {
      std::vector<NodeId> kids = m.nodes[id].children;
      for (NodeId& c : kids) c = c == parent ? first : c;
      return kids;
    });
  }
  return retreed(m, 0, [&](NodeId id) {
    std::vector<NodeId> kids = m.nodes[id].children;
    if (id == parent) std::erase(kids, child);
    return kids;
  });
}

// The bounds recovery-never-helps compares at: 0 .. min(asked, kMostProfiledFailures), then the
// one asked when it is larger or none (unbounded).
std::vector<std::optional<std::uint32_t>> bounds(std::optional<std::uint32_t> asked) {
  std::vector<std::optional<std::uint32_t>> out;
  for (std::uint32_t k = 0; k <= kMostProfiledFailures && (!asked || k <= *asked); ++k) out.push_back(k);
  if (!asked || *asked > kMostProfiledFailures) out.push_back(asked);
  return out;
}

std::string bound_text(std::optional<std::uint32_t> k) { return k ? std::to_string(*k) : "unbounded"; }

// The nodes the node findings flagged unreachable or dead, and those below them.
std::vector<bool> flagged_nodes(const Model& m, const std::vector<Finding>& findings) {
  std::vector<bool> out(m.nodes.size(), false);
  for (const Finding& f : findings)
    if (f.node && (f.code == Finding::Code::unreachable_child || f.code == Finding::Code::dead_node))
      out[*f.node] = true;
  for (NodeId id = 0; id < m.nodes.size(); ++id)
    for (NodeId c : m.nodes[id].children) out[c] = out[c] || out[id];
  return out;
}

class Findings {
 public:
  Findings(const Model& m, const Options& options, Workspace& workspace, const Deadline& deadline)
      : m_(m),
        asked_(options.max_failures),
        ks_(bounds(options.max_failures)),
        dont_care_(ruled_out(m)),
        solve_(options, workspace, deadline),
        deadline_(deadline) {}

  // recovery-never-helps, for each branch in pre-order; false when a solve did not answer.
  bool recovery(std::vector<Finding>& out) {
    const std::vector<bool> flagged = flagged_nodes(m_, out);
    for (NodeId id = 0; id < m_.nodes.size(); ++id) {
      const Node& n = m_.nodes[id];
      const bool fallback = base_type(n.type) == NodeType::fallback;
      if (flagged[id] || (!fallback && n.type != NodeType::recovery)) continue;
      for (std::size_t i = 1; i < (fallback ? n.children.size() : 2); ++i) {
        if (flagged[n.children[i]]) continue;
        const std::optional<std::string> span = unchanged_without(id, n.children[i]);
        if (solve_.status != Status::solved) return false;
        if (span)
          out.push_back(
              {Finding::Code::recovery_never_helps, n.children[i], 0,
               "removing it leaves robust R unchanged for " + *span + ": it turns no failure into a success"});
      }
    }
    return true;
  }

  // single-point-of-failure, by action; false when a solve did not answer.
  bool single_points(std::vector<Finding>& out) {
    const std::optional<Result> nominal = solve_(m_, OutcomeMode::nominal, std::nullopt);
    if (!nominal) return false;
    if (nominal->requirements.dnf.empty()) return true;
    std::vector<bool> ticked(m_.actions.size(), false);
    for (const Node& n : m_.nodes)
      if (n.type == NodeType::action) ticked[n.action] = true;
    for (ActionId a = 0; a < m_.actions.size(); ++a) {
      if (!ticked[a] || !m_.actions[a].may_fail) continue;
      Model alone = m_;
      for (ActionId b = 0; b < alone.actions.size(); ++b) alone.actions[b].may_fail = a == b;
      const std::optional<Result> r = solve_(alone, OutcomeMode::robust, 1);
      if (!r) return false;
      if (r->requirements.dnf.empty())
        out.push_back({Finding::Code::single_point_of_failure, std::nullopt, a,
                       "one failure of '" + m_.actions[a].name +
                           "' breaks every state of nominal R: no branch of the tree recovers from it"});
    }
    return true;
  }

  Status status() const { return solve_.status; }
  std::string& message() { return solve_.message; }

 private:
  // Over which bounds robust R without the branch is robust R, in words; nullopt when it differs
  // at one (or a solve did not answer).
  std::optional<std::string> unchanged_without(NodeId parent, NodeId child) {
    const Model cut = without_branch(m_, parent, child);
    for (std::size_t i = 0; i < ks_.size(); ++i) {
      const Result* whole = original(i);
      const std::optional<Result> r = solve_(cut, OutcomeMode::robust, ks_[i]);
      if (!whole || !r) return std::nullopt;
      const std::vector<Cube>& a = whole->requirements.dnf;
      const std::vector<Cube>& b = r->requirements.dnf;
      const std::size_t n = m_.conditions.size();
      if (!inside_allowed(a, b, dont_care_, n, deadline_) || !inside_allowed(b, a, dont_care_, n, deadline_))
        return std::nullopt;
      // Neither bound held back a combination: every larger one gives these answers too.
      if (ks_[i] && whole->stats.most_failures < *ks_[i] && r->stats.most_failures < *ks_[i])
        return asked_ ? "every max_failures up to " + std::to_string(*asked_) : "every max_failures";
    }
    if (ks_.back() && *ks_.back() + 1 == ks_.size())  // 0 .. the one asked
      return ks_.size() == 1 ? "max_failures 0" : "max_failures 0 to " + bound_text(ks_.back());
    return "max_failures 0 to " + bound_text(ks_[ks_.size() - 2]) + " and " + bound_text(ks_.back());
  }

  // Robust R of the tree for ks_[i], solved once.
  const Result* original(std::size_t i) {
    while (originals_.size() <= i) {
      std::optional<Result> r = solve_(m_, OutcomeMode::robust, ks_[originals_.size()]);
      if (!r) return nullptr;
      originals_.push_back(std::move(*r));
    }
    return &originals_[i];
  }

  const Model& m_;
  std::optional<std::uint32_t> asked_;
  std::vector<std::optional<std::uint32_t>> ks_;
  std::vector<Cube> dont_care_;
  DeadlineSolves solve_;
  const Deadline& deadline_;
  std::vector<Result> originals_;
};

}  // namespace

Status outcome_findings(const Model& model, const Options& options, Workspace& workspace, const Deadline& deadline,
                        std::vector<Finding>& out, std::string& message) {
  Findings findings(model, options, workspace, deadline);
  if (!findings.recovery(out) || !findings.single_points(out)) message = std::move(findings.message());
  return findings.status();
}

}  // namespace cbt
