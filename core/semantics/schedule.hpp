// The timing of Algorithm 1, done as the paper's definitions say (section 3.3):
//  - len(action) = len(condition) = len(parallel) = 1, len(sequence) = sum of its children,
//    len(fallback) = max of its children, horizon N = len(root);
//  - a sequence's child k starts at the sequence's start plus the lengths of children 0..k-1
//    (the pseudocode's `t = t + 1` is only right when every child has length 1);
//  - a fallback child of length L_i in a fallback of length L_max is preceded by L_max - L_i
//    NoOps, so it starts at the fallback's start plus L_max - L_i.
// Condition nodes become dummy actions (Pre = {c}, Post = {}), one per distinct literal, and
// the NoOp is one more dummy action (Pre = Post = {}). Together with the model's actions they
// form the action set A of formulas (1)-(4).
#pragma once

#include <cstdint>
#include <vector>

#include "core/model/model.hpp"

namespace cbt {

struct Schedule {
  std::vector<Action> actions;        // A: the model's actions, then condition checks, then NoOp
  std::size_t model_actions = 0;      // actions[0 .. model_actions) are the model's
  ActionId noop = 0;                  // valid when has_noop
  bool has_noop = false;              // some fallback needs padding
  std::vector<ActionId> node_action;  // for action and condition nodes: the action it executes
  std::vector<std::uint32_t> start;   // time step at which each node starts
  std::vector<std::uint32_t> length;  // number of time steps each node spans
  std::uint32_t horizon = 0;          // N = length of the root

  bool is_check(ActionId a) const { return a >= model_actions && !(has_noop && a == noop); }
};

// The lengths of every node and the horizon, without building the rest of the schedule.
// Saturates at UINT32_MAX so that callers can compare it with a limit.
std::vector<std::uint32_t> node_lengths(const Model& model);

// Requires: validate(model) is empty.
Schedule schedule(const Model& model);

}  // namespace cbt
