// Seeded generators of CBT families, shared by bench/ and tests/. Every generated model passes
// validate(): action literal sets are consistent and a parallel's children never write c and !c.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "core/model/model.hpp"

namespace cbt::bench {

struct RandomParams {
  std::size_t conditions = 8;
  std::size_t actions = 5;
  std::size_t nodes = 12;  // budget: the tree has at most this many nodes
  std::size_t max_children = 3;
  double parallel_share = 0.25;  // share of inner nodes that are parallels
  std::size_t max_pre = 3, max_post = 2;
  bool maybe_goal = true;  // one tree in four gets a goal
  // For the execution semantics: this share of inner nodes are decorators (repeat and retry
  // with counts 1-3), and parallels hold subtrees and draw their thresholds. 0 draws exactly
  // the trees of the plans semantics, seed for seed.
  double decorator_share = 0;
  // With decorator_share > 0: this share of inner nodes are if_then_else (two or three
  // children) or parallel_all (a third of them), and of leaves always_success or
  // always_failure. 0 draws the trees of before.
  double btcpp_share = 0;
  // With decorator_share > 0: this share of the sequences become reactive_sequence or
  // sequence_with_memory, of the fallbacks reactive_fallback, of the if_then_else
  // while_do_else. 0 draws the trees of before.
  double memory_share = 0;
  // With decorator_share > 0: this share of inner nodes are Nav2's recovery (0-2 retries),
  // pipeline_sequence or round_robin (wrap_around half the time). 0 draws the trees of before.
  double nav2_share = 0;
  // This share of the actions may fail (Action::may_fail), each with a post_fail of up to
  // max_post literals, drawn after the tree: 0 draws the trees of before.
  double may_fail_share = 0;
};

// A random tree: actions with random pre/post, inner nodes of every kind.
Model random_tree(std::uint32_t seed, const RandomParams& p);

// The random trees of cbtreq_bench's table, the load and parse benchmarks (`cbtreq_gen random
// NODES CONDITIONS SEED`):
// nodes/4 actions, up to 4 children, half the inner nodes parallels, no goal.
RandomParams load_params(std::size_t nodes, std::size_t conditions);

// sequence of k fallbacks (a_i | b_i): R = /\ (a_i | b_i), 2^k prime cubes.
Model fallback_chain(std::size_t k);

// fallback of k sequences [x_i, (y_i | z_i)] over 3k conditions: R has 2k prime cubes x_i y_i,
// x_i z_i, each over its own variables (the large-answer family of the minimizer).
Model large_answer(std::size_t k);

// A fallback of branches [check gate, set up, step, step, ...] over `conditions` conditions with
// 8 gates: about `nodes` nodes, R = gate_0 | ... | gate_7.
Model wide_tree(std::size_t nodes, std::size_t conditions, std::uint32_t seed);

// `depth` nested levels, each fallback(check g_i, sequence(Step_i, next level)), Step_i needing
// p_i: R = g_0 | p_0 & g_1 | ... with conditions reused modulo conditions/2.
Model deep_tree(std::size_t depth, std::size_t conditions);

// A sequence of k fallbacks (SetG_i | ClearG_i), each writing g_i one way or the other, then
// Mid writing g_0..g_k+1, then m fallbacks (check g_c | check h_c) for c = k+2, k+3, ... modulo
// k+5, over g_0..g_k+4 and h_0..h_k+4: Mid overwrites every write of the first fallbacks before
// any read, and R = (g_k+2 | h_k+2) & (g_k+3 | h_k+3) & (g_k+4 | h_k+4) (8 prime cubes) once m >= 3.
// Liveness that ignored the overwrite kept the 2^k ways the fallbacks can write.
// The variants, the next cliffs of the kind: the writers as fallbacks over parallels
// (SetG_i & SetX_i | ClearG_i & ClearX_i) or over a partly run sequence (Sequence(SetG_i,
// check h_i) | ClearG_i), and Mid as a sequence or a parallel of two actions writing half each,
// or as a fallback of an action needing p and one that needs nothing, both writing all.
enum class Writers { actions, parallels, partial_runs };
enum class Overwriter { action, sequence, fallback, parallel };
Model overwritten_writes(std::size_t k, std::size_t m, Writers writers = Writers::actions,
                         Overwriter overwriter = Overwriter::action);

}  // namespace cbt::bench
