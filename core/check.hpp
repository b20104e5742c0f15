// Model checks: the paper's assumptions 3, 4 and 5 and the structural rules Algorithm 1 needs.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/model.hpp"

namespace cbt {

// Where a check failed, in model terms; api/ turns it into a JSON Pointer.
struct CheckIssue {
  enum class Where {
    action_pre,     // actions[id].pre[index]
    action_post,    // actions[id].post[index]
    node_children,  // nodes[id].children (the array itself)
    node_child,     // nodes[id].children[index]
    goal            // goal[index]
  };
  Where where;
  std::uint32_t id = 0;
  std::size_t index = 0;
  std::string detail;
};

// Every violation in the model, in document order; empty means the model may be solved.
std::vector<CheckIssue> check(const Model& model);

}  // namespace cbt
