// Model checks: the paper's assumptions 3, 4 and 5 and the structural rules Algorithm 1 needs.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/model/model.hpp"
#include "core/model/options.hpp"

namespace cbt {

// Where a check failed, in model terms; api/ turns it into a JSON Pointer.
struct ValidationIssue {
  enum class Where {
    action_pre,        // actions[id].pre[index]
    action_post,       // actions[id].post[index]
    action_post_fail,  // actions[id].post_fail[index]
    node_children,     // nodes[id].children (the array itself)
    node_child,        // nodes[id].children[index]
    goal,              // goal[index]
    node,              // nodes[id] itself
    node_field         // nodes[id]'s field `field` (count, success_threshold, ...)
  };
  Where where;
  std::uint32_t id = 0;
  std::size_t index = 0;
  std::string detail;
  std::string field = {};
};

// Every violation in the model under `semantics`, in document order; empty means the model may
// be solved. The paper's assumption 5 and its leaves-only parallel hold under the plans
// semantics; decorators and parallel thresholds exist only under the execution semantics.
// Under compare both semantics must solve the tree, so the plans rules hold.
std::vector<ValidationIssue> validate(const Model& model, Semantics semantics = Semantics::plans);

}  // namespace cbt
