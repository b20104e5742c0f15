#include "bench/generators.hpp"

#include <algorithm>

namespace cbt::bench {
namespace {

class Random {
 public:
  explicit Random(std::uint32_t seed) : rng_(seed) {}
  std::size_t pick(std::size_t lo, std::size_t hi) { return std::uniform_int_distribution<std::size_t>(lo, hi)(rng_); }
  bool chance(double p) { return std::uniform_real_distribution<double>(0, 1)(rng_) < p; }

 private:
  std::mt19937 rng_;
};

std::vector<std::string> names(const std::string& prefix, std::size_t n) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < n; ++i) out.push_back(prefix + std::to_string(i));
  return out;
}

std::vector<Lit> random_lits(Random& r, std::size_t conditions, std::size_t k) {
  std::vector<Lit> out;
  for (std::size_t i = 0; i < k; ++i) {
    auto c = static_cast<CondId>(r.pick(0, conditions - 1));
    if (std::none_of(out.begin(), out.end(), [&](Lit l) { return l.cond == c; })) out.push_back({c, r.chance(0.5)});
  }
  return out;
}

bool posts_conflict(const Action& a, const Action& b) {
  for (Lit x : a.post)
    for (Lit y : b.post)
      if (x.cond == y.cond && x.positive != y.positive) return true;
  return false;
}

NodeId add(Model& m, Node n) {
  m.nodes.push_back(std::move(n));
  return static_cast<NodeId>(m.nodes.size() - 1);
}

Node leaf_action(ActionId a) { return {NodeType::action, a, {}, {}}; }
Node leaf_check(Lit l) { return {NodeType::condition, 0, l, {}}; }

class TreeBuilder {
 public:
  TreeBuilder(Model& m, Random& r, const RandomParams& p) : m_(m), r_(r), p_(p) {}

  // Builds a subtree of at most `budget` nodes (at least 1) and returns its id.
  NodeId build(std::size_t budget) {
    NodeId id = add(m_, {});
    if (budget <= 1) {
      m_.nodes[id] = leaf();
      return id;
    }
    if (p_.decorator_share > 0) return build_execution(id, budget);
    // Parallels hold leaves only, so they are drawn where the budget is small; drawing them
    // with twice the share there makes about `parallel_share` of all inner nodes parallels.
    if (budget <= p_.max_children + 1 && r_.chance(2 * p_.parallel_share)) {
      std::size_t k = r_.pick(1, std::min(p_.max_children, budget - 1));
      std::vector<ActionId> used;
      std::vector<NodeId> kids;
      for (std::size_t i = 0; i < k; ++i) {
        Node n = leaf();
        if (n.type == NodeType::action) {
          bool clash = std::any_of(used.begin(), used.end(),
                                   [&](ActionId b) { return posts_conflict(m_.actions[n.action], m_.actions[b]); });
          if (clash)
            n = random_check();
          else
            used.push_back(n.action);
        }
        kids.push_back(add(m_, std::move(n)));
      }
      m_.nodes[id].type = NodeType::parallel;
      m_.nodes[id].children = std::move(kids);
      return id;
    }
    m_.nodes[id].type = r_.chance(0.5) ? NodeType::sequence : NodeType::fallback;
    build_children(id, budget);
    return id;
  }

 private:
  // `k` subtrees (between 1 and max_children when 0) sharing budget - 1 nodes.
  void build_children(NodeId id, std::size_t budget, std::size_t k = 0) {
    if (k == 0) k = r_.pick(1, std::min(p_.max_children, budget - 1));
    std::size_t rest = budget - 1;
    for (std::size_t i = 0; i < k; ++i) {
      std::size_t share = i + 1 == k ? rest : r_.pick(1, rest - (k - i - 1));
      rest -= share;
      NodeId c = build(share);
      m_.nodes[id].children.push_back(c);
    }
  }

  // An inner node for the execution semantics: a decorator, or a sequence, fallback or
  // parallel (of subtrees, with drawn thresholds).
  NodeId build_execution(NodeId id, std::size_t budget) {
    static constexpr NodeType kDecorators[] = {NodeType::inverter, NodeType::force_success, NodeType::force_failure,
                                               NodeType::repeat, NodeType::retry};
    Node& n = m_.nodes[id];
    if (p_.nav2_share > 0 && budget >= 3 && r_.chance(p_.nav2_share)) {
      static constexpr NodeType kNav2[] = {NodeType::recovery, NodeType::pipeline_sequence, NodeType::round_robin};
      n.type = kNav2[r_.pick(0, 2)];
      n.count = static_cast<std::uint32_t>(r_.pick(0, 2));
      n.wrap_around = r_.chance(0.5);
      build_children(id, budget, n.type == NodeType::recovery ? 2 : 0);
      return id;
    }
    if (p_.btcpp_share > 0 && budget >= 3 && r_.chance(p_.btcpp_share)) {
      const bool all = r_.chance(0.3);
      m_.nodes[id].type = all ? NodeType::parallel_all : NodeType::if_then_else;
      build_children(id, budget, all ? 0 : budget >= 4 && r_.chance(0.5) ? 3 : 2);
      if (!all) with_memory(m_.nodes[id]);
      const auto k = static_cast<std::uint32_t>(m_.nodes[id].children.size());
      if (all && r_.chance(0.5)) m_.nodes[id].failure_threshold = static_cast<std::uint32_t>(r_.pick(1, k));
      return id;
    }
    if (r_.chance(p_.decorator_share)) {
      n.type = kDecorators[r_.pick(0, 4)];
      n.count = static_cast<std::uint32_t>(r_.pick(1, 3));
      NodeId c = build(budget - 1);
      m_.nodes[id].children.push_back(c);
      return id;
    }
    const double draw = static_cast<double>(r_.pick(0, 999)) / 1000.0;
    n.type = draw < p_.parallel_share             ? NodeType::parallel
             : draw < 0.5 + p_.parallel_share / 2 ? NodeType::sequence
                                                  : NodeType::fallback;
    build_children(id, budget);
    Node& built = m_.nodes[id];
    with_memory(built);
    if (built.type == NodeType::parallel) {
      const auto k = static_cast<std::uint32_t>(built.children.size());
      if (r_.chance(0.5)) built.success_threshold = static_cast<std::uint32_t>(r_.pick(1, k));
      if (r_.chance(0.5)) built.failure_threshold = static_cast<std::uint32_t>(r_.pick(1, k));
    }
    return id;
  }

  // A sequence, fallback or if_then_else made, at memory_share, one of BehaviorTree.CPP's
  // variants of it that differ across the root's ticks.
  void with_memory(Node& n) {
    if (p_.memory_share <= 0 || !r_.chance(p_.memory_share)) return;
    if (n.type == NodeType::sequence)
      n.type = r_.chance(0.5) ? NodeType::reactive_sequence : NodeType::sequence_with_memory;
    else if (n.type == NodeType::fallback)
      n.type = NodeType::reactive_fallback;
    else if (n.type == NodeType::if_then_else)
      n.type = NodeType::while_do_else;
  }

  Node random_check() {
    return leaf_check({static_cast<CondId>(r_.pick(0, m_.conditions.size() - 1)), r_.chance(0.5)});
  }
  Node leaf() {
    if (p_.btcpp_share > 0 && r_.chance(p_.btcpp_share / 2))
      return {r_.chance(0.5) ? NodeType::always_success : NodeType::always_failure, 0, {}, {}};
    if (r_.chance(0.3)) return random_check();
    return leaf_action(static_cast<ActionId>(r_.pick(0, m_.actions.size() - 1)));
  }
  Model& m_;
  Random& r_;
  const RandomParams& p_;
};

}  // namespace

Model random_tree(std::uint32_t seed, const RandomParams& p) {
  Random r(seed);
  Model m;
  m.conditions = names("c", p.conditions);
  for (std::size_t a = 0; a < p.actions; ++a)
    m.actions.push_back({"a" + std::to_string(a), random_lits(r, p.conditions, r.pick(0, p.max_pre)),
                         random_lits(r, p.conditions, r.pick(0, p.max_post))});
  TreeBuilder(m, r, p).build(p.nodes);
  if (p.maybe_goal && r.chance(0.25)) m.goal = random_lits(r, p.conditions, r.pick(1, 2));
  if (p.may_fail_share > 0)
    for (Action& a : m.actions)
      if (r.chance(p.may_fail_share)) {
        a.may_fail = true;
        a.post_fail = random_lits(r, p.conditions, r.pick(0, p.max_post));
      }
  return m;
}

RandomParams load_params(std::size_t nodes, std::size_t conditions) {
  RandomParams p;
  p.nodes = nodes;
  p.conditions = conditions;
  p.actions = std::max<std::size_t>(4, nodes / 4);
  p.max_children = 4;
  p.parallel_share = 0.5;
  p.maybe_goal = false;
  return p;
}

Model fallback_chain(std::size_t k) {
  Model m;
  for (std::size_t i = 0; i < k; ++i) {
    m.conditions.push_back("a" + std::to_string(i));
    m.conditions.push_back("b" + std::to_string(i));
  }
  NodeId root = add(m, {NodeType::sequence, 0, {}, {}});
  for (std::size_t i = 0; i < k; ++i) {
    NodeId f = add(m, {NodeType::fallback, 0, {}, {}});
    m.nodes[root].children.push_back(f);
    NodeId a = add(m, leaf_check({static_cast<CondId>(2 * i), true}));
    NodeId b = add(m, leaf_check({static_cast<CondId>(2 * i + 1), true}));
    m.nodes[f].children = {a, b};
  }
  return m;
}

Model large_answer(std::size_t k) {
  Model m;
  for (const char* v : {"x", "y", "z"})
    for (const std::string& n : names(v, k)) m.conditions.push_back(n);
  auto check = [&](std::size_t family, std::size_t i) {
    return leaf_check({static_cast<CondId>(family * k + i), true});
  };
  NodeId root = add(m, {NodeType::fallback, 0, {}, {}});
  for (std::size_t i = 0; i < k; ++i) {
    NodeId s = add(m, {NodeType::sequence, 0, {}, {}});
    m.nodes[root].children.push_back(s);
    NodeId x = add(m, check(0, i));
    NodeId f = add(m, {NodeType::fallback, 0, {}, {}});
    m.nodes[s].children = {x, f};
    NodeId y = add(m, check(1, i));
    NodeId z = add(m, check(2, i));
    m.nodes[f].children = {y, z};
  }
  return m;
}

Model wide_tree(std::size_t nodes, std::size_t conditions, std::uint32_t seed) {
  Random r(seed);
  Model m;
  const std::size_t gates = 8, pool = conditions - gates;
  m.conditions = names("gate", gates);
  for (const std::string& n : names("x", pool)) m.conditions.push_back(n);
  auto x = [&](std::size_t i) { return static_cast<CondId>(gates + i % pool); };
  for (std::size_t i = 0; i < pool; ++i) {  // Setup_i makes x_i; Step_i needs x_i and makes x_i+1
    m.actions.push_back({"Setup" + std::to_string(i), {}, {{x(i), true}}});
    m.actions.push_back({"Step" + std::to_string(i), {{x(i), true}}, {{x(i + 1), true}}});
  }
  const std::size_t per_branch = 20;
  NodeId root = add(m, {NodeType::fallback, 0, {}, {}});
  for (std::size_t b = 0; m.nodes.size() + per_branch <= nodes || b == 0; ++b) {
    NodeId seq = add(m, {NodeType::sequence, 0, {}, {}});
    m.nodes[root].children.push_back(seq);
    std::vector<NodeId> kids{add(m, leaf_check({static_cast<CondId>(b % gates), true}))};
    std::size_t start = r.pick(0, pool - 1);
    if (r.chance(0.5)) {  // set up in parallel with an unrelated Setup
      NodeId par = add(m, {NodeType::parallel, 0, {}, {}});
      NodeId s1 = add(m, leaf_action(static_cast<ActionId>(2 * (start % pool))));
      NodeId s2 = add(m, leaf_action(static_cast<ActionId>(2 * ((start + pool / 2) % pool))));
      m.nodes[par].children = {s1, s2};
      kids.push_back(par);
    } else {
      kids.push_back(add(m, leaf_action(static_cast<ActionId>(2 * (start % pool)))));
    }
    for (std::size_t j = 0; m.nodes.size() < (b + 1) * per_branch && j + 4 < per_branch; ++j)
      kids.push_back(add(m, leaf_action(static_cast<ActionId>(2 * ((start + j) % pool) + 1))));
    m.nodes[seq].children = std::move(kids);
  }
  return m;
}

Model deep_tree(std::size_t depth, std::size_t conditions) {
  Model m;
  const std::size_t half = std::max<std::size_t>(conditions / 2, 1);
  m.conditions = names("g", half);
  for (const std::string& n : names("p", half)) m.conditions.push_back(n);
  auto g = [&](std::size_t i) { return static_cast<CondId>(i % half); };
  auto p = [&](std::size_t i) { return static_cast<CondId>(half + i % half); };
  for (std::size_t i = 0; i < half; ++i)  // Step_i needs p_i
    m.actions.push_back({"Step" + std::to_string(i), {{p(i), true}}, {}});
  // Level i: fallback(check g_i, sequence(Step_i, level i+1)); the last level checks g_depth.
  // R = g_0 | p_0 & g_1 | p_0 & p_1 & g_2 | ... (conditions repeat modulo `half`).
  NodeId parent_seq = 0;
  for (std::size_t i = 0; i < depth; ++i) {
    NodeId f = add(m, {NodeType::fallback, 0, {}, {}});
    if (i) m.nodes[parent_seq].children.push_back(f);
    NodeId check = add(m, leaf_check({g(i), true}));
    NodeId seq = add(m, {NodeType::sequence, 0, {}, {}});
    NodeId step = add(m, leaf_action(static_cast<ActionId>(i % half)));
    m.nodes[f].children = {check, seq};
    m.nodes[seq].children = {step};
    parent_seq = seq;
  }
  m.nodes[parent_seq].children.push_back(add(m, leaf_check({g(depth), true})));
  return m;
}

namespace {

// The k fallbacks that write g_0..g_k-1 one way or the other, as `writers` says; nodes in
// preorder, as documents list them.
void add_writers(Model& out, NodeId root, std::size_t k, Writers writers, CondId first_x, CondId first_h) {
  auto action = [&](std::string name, std::vector<Lit> post) {
    out.actions.push_back({std::move(name), {}, std::move(post)});
    return add(out, leaf_action(static_cast<ActionId>(out.actions.size() - 1)));
  };
  auto parent = [&](NodeType type) { return add(out, {type, 0, {}, {}}); };
  for (std::size_t i = 0; i < k; ++i) {
    const auto g = static_cast<CondId>(i), x = static_cast<CondId>(first_x + i);
    const std::string n = std::to_string(i);
    NodeId f = parent(NodeType::fallback);
    out.nodes[root].children.push_back(f);
    if (writers == Writers::parallels) {
      NodeId both_set = parent(NodeType::parallel);
      out.nodes[both_set].children = {action("SetG" + n, {{g, true}}), action("SetX" + n, {{x, true}})};
      NodeId both_clear = parent(NodeType::parallel);
      out.nodes[both_clear].children = {action("ClearG" + n, {{g, false}}), action("ClearX" + n, {{x, false}})};
      out.nodes[f].children = {both_set, both_clear};
    } else if (writers == Writers::partial_runs) {
      NodeId run = parent(NodeType::sequence);
      NodeId set = action("SetG" + n, {{g, true}});
      out.nodes[run].children = {set, add(out, leaf_check({static_cast<CondId>(first_h + i), true}))};
      out.nodes[f].children = {run, action("ClearG" + n, {{g, false}})};
    } else {
      NodeId set = action("SetG" + n, {{g, true}});
      out.nodes[f].children = {set, action("ClearG" + n, {{g, false}})};
    }
  }
}

// The node that writes g_0..g_k+1 after the writers, as `overwriter` says.
NodeId add_overwriter(Model& out, std::size_t k, Overwriter overwriter, CondId p) {
  std::vector<Lit> all;
  for (std::size_t i = 0; i < k + 2; ++i) all.push_back({static_cast<CondId>(i), true});
  auto action = [&](std::string name, std::vector<Lit> pre, std::vector<Lit> post) {
    out.actions.push_back({std::move(name), std::move(pre), std::move(post)});
    return add(out, leaf_action(static_cast<ActionId>(out.actions.size() - 1)));
  };
  if (overwriter == Overwriter::action) return action("Mid", {}, all);
  const auto half = static_cast<std::ptrdiff_t>(all.size() / 2);
  NodeId parent = add(out, {overwriter == Overwriter::sequence   ? NodeType::sequence
                            : overwriter == Overwriter::parallel ? NodeType::parallel
                                                                 : NodeType::fallback,
                            0,
                            {},
                            {}});
  NodeId a = overwriter == Overwriter::fallback ? action("MidIfP", {{p, true}}, all)
                                                : action("MidA", {}, {all.begin(), all.begin() + half});
  NodeId b = overwriter == Overwriter::fallback ? action("MidAll", {}, all)
                                                : action("MidB", {}, {all.begin() + half, all.end()});
  out.nodes[parent].children = {a, b};
  return parent;
}

}  // namespace

Model overwritten_writes(std::size_t k, std::size_t m, Writers writers, Overwriter overwriter) {
  Model out;
  const std::size_t n = k + 5;
  out.conditions = names("g", n);
  for (const std::string& h : names("h", n)) out.conditions.push_back(h);
  auto g = [](std::size_t i) { return static_cast<CondId>(i); };
  auto h = [n](std::size_t i) { return static_cast<CondId>(n + i); };
  const auto first_x = static_cast<CondId>(out.conditions.size());
  if (writers == Writers::parallels)
    for (const std::string& x : names("x", k)) out.conditions.push_back(x);
  const auto p = static_cast<CondId>(out.conditions.size());
  if (overwriter == Overwriter::fallback) out.conditions.push_back("p");
  NodeId root = add(out, {NodeType::sequence, 0, {}, {}});
  add_writers(out, root, k, writers, first_x, h(0));
  out.nodes[root].children.push_back(add_overwriter(out, k, overwriter, p));
  for (std::size_t j = 0; j < m; ++j) {
    const std::size_t c = (k + 2 + j) % n;
    NodeId f = add(out, {NodeType::fallback, 0, {}, {}});
    out.nodes[root].children.push_back(f);
    NodeId check_g = add(out, leaf_check({g(c), true}));
    NodeId check_h = add(out, leaf_check({h(c), true}));
    out.nodes[f].children = {check_g, check_h};
  }
  return out;
}

}  // namespace cbt::bench
