// Shared by the tests: parsing shortcuts, a brute-force simulator that knows nothing of the
// encoding, and a seeded generator of random CBTs.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "api/request.hpp"
#include "api/response.hpp"
#include "core/core.hpp"

namespace cbt::test {

inline api::Request parse_ok(const std::string& json) {
  api::Parsed p = api::parse_request(json, api::Limits{});
  if (!p.request) {
    ADD_FAILURE() << "parse failed: " << api::to_body(p.problem);
    return {};
  }
  return std::move(*p.request);
}

inline api::Problem parse_fail(const std::string& json, const api::Limits& limits = {}) {
  api::Parsed p = api::parse_request(json, limits);
  EXPECT_FALSE(p.request) << "expected a problem for: " << json;
  return p.problem;
}

// One step of a plan: the merged preconditions and postconditions of the actions at it.
struct Step { std::vector<Lit> pre, post; };
using Plan = std::vector<Step>;

// Every plan of the subtree at `id`, straight from the node rules of section 1 of the paper
// (a fallback offers each child's plans, a sequence concatenates, a parallel runs its children
// in one step). No time indices, no padding: NoOps change nothing. Stops at `cap` plans.
inline std::vector<Plan> plans_of(const Model& m, NodeId id, std::size_t cap) {
  const Node& n = m.nodes[id];
  switch (n.type) {
    case NodeType::action:
      return {{Step{m.actions[n.action].pre, m.actions[n.action].post}}};
    case NodeType::condition:
      return {{Step{{n.lit}, {}}}};
    case NodeType::parallel: {
      Step s;
      for (NodeId c : n.children) {
        Plan p = plans_of(m, c, cap)[0];
        s.pre.insert(s.pre.end(), p[0].pre.begin(), p[0].pre.end());
        s.post.insert(s.post.end(), p[0].post.begin(), p[0].post.end());
      }
      return {{s}};
    }
    case NodeType::fallback: {
      std::vector<Plan> all;
      for (NodeId c : n.children)
        for (Plan& p : plans_of(m, c, cap)) {
          if (all.size() >= cap) return all;
          all.push_back(std::move(p));
        }
      return all;
    }
    case NodeType::sequence: {
      std::vector<Plan> acc{{}};
      for (NodeId c : n.children) {
        std::vector<Plan> next;
        std::vector<Plan> tail = plans_of(m, c, cap);
        for (const Plan& a : acc)
          for (const Plan& b : tail) {
            if (next.size() >= cap) break;
            Plan p = a;
            p.insert(p.end(), b.begin(), b.end());
            next.push_back(std::move(p));
          }
        acc = std::move(next);
      }
      return acc;
    }
  }
  return {};
}

// R as a truth table over the initial states (bit c of the index is condition c).
inline std::vector<bool> simulate(const Model& m, std::size_t cap = 200'000) {
  std::vector<Plan> plans = plans_of(m, 0, cap);
  const std::size_t C = m.conditions.size();
  std::vector<bool> r(std::size_t(1) << C, false);
  auto holds = [](std::uint64_t s, Lit l) { return bool((s >> l.cond) & 1) == l.positive; };
  for (std::uint64_t s0 = 0; s0 < r.size(); ++s0) {
    for (const Plan& p : plans) {
      std::uint64_t s = s0;
      bool ok = true;
      for (const Step& st : p) {
        for (Lit l : st.pre) ok = ok && holds(s, l);
        if (!ok) break;
        for (Lit l : st.post) s = l.positive ? (s | (1ull << l.cond)) : (s & ~(1ull << l.cond));
      }
      for (Lit l : m.goal) ok = ok && holds(s, l);
      if (ok) {
        r[s0] = true;
        break;
      }
    }
  }
  return r;
}

inline std::vector<bool> state_of(std::uint64_t s, std::size_t C) {
  std::vector<bool> v(C);
  for (std::size_t c = 0; c < C; ++c) v[c] = (s >> c) & 1;
  return v;
}

// A random valid CBT: up to `max_conditions` conditions, a few actions with random consistent
// pre/post, a tree of bounded depth mixing all node kinds, sometimes a goal.
class RandomCbt {
 public:
  explicit RandomCbt(std::uint32_t seed) : rng_(seed) {}

  Model make(std::size_t max_conditions, std::size_t max_depth, std::size_t max_children) {
    Model m;
    std::size_t C = pick(1, max_conditions);
    for (std::size_t c = 0; c < C; ++c) m.conditions.push_back("c" + std::to_string(c));
    std::size_t A = pick(1, 5);
    for (std::size_t a = 0; a < A; ++a)
      m.actions.push_back({"a" + std::to_string(a), lits(C, pick(0, 3)), lits(C, pick(0, 2))});
    node(m, C, 1, max_depth, max_children, false);
    if (chance(4)) m.goal = lits(C, pick(1, 2));
    return m;
  }

 private:
  std::size_t pick(std::size_t lo, std::size_t hi) { return std::uniform_int_distribution<std::size_t>(lo, hi)(rng_); }
  bool chance(std::size_t one_in) { return pick(1, one_in) == 1; }

  std::vector<Lit> lits(std::size_t C, std::size_t k) {  // consistent: one literal per condition
    std::vector<Lit> out;
    for (std::size_t i = 0; i < k; ++i) {
      auto c = static_cast<CondId>(pick(0, C - 1));
      bool dup = false;
      for (Lit l : out) dup = dup || l.cond == c;
      if (!dup) out.push_back({c, chance(2)});
    }
    return out;
  }

  bool conflicts(const Model& m, const std::vector<ActionId>& used, ActionId a) {
    for (ActionId b : used)
      for (Lit x : m.actions[a].post)
        for (Lit y : m.actions[b].post)
          if (x.cond == y.cond && x.positive != y.positive) return true;
    return false;
  }

  NodeId node(Model& m, std::size_t C, std::size_t depth, std::size_t max_depth, std::size_t max_children, bool leaf_only) {
    auto id = static_cast<NodeId>(m.nodes.size());
    m.nodes.push_back({});
    std::size_t kind = (leaf_only || depth >= max_depth) ? pick(0, 1) : pick(0, 4);
    if (kind == 0) {
      m.nodes[id].type = NodeType::action;
      m.nodes[id].action = static_cast<ActionId>(pick(0, m.actions.size() - 1));
    } else if (kind == 1) {
      m.nodes[id].type = NodeType::condition;
      m.nodes[id].lit = {static_cast<CondId>(pick(0, C - 1)), chance(2)};
    } else if (kind == 4) {
      m.nodes[id].type = NodeType::parallel;
      std::vector<ActionId> used;
      std::size_t k = pick(1, max_children);
      for (std::size_t i = 0; i < k; ++i) {
        NodeId c = node(m, C, depth + 1, max_depth, max_children, true);
        if (m.nodes[c].type == NodeType::action && conflicts(m, used, m.nodes[c].action))
          m.nodes[c] = Node{NodeType::condition, 0, {static_cast<CondId>(pick(0, C - 1)), chance(2)}, {}};
        if (m.nodes[c].type == NodeType::action) used.push_back(m.nodes[c].action);
        m.nodes[id].children.push_back(c);
      }
    } else {
      m.nodes[id].type = kind == 2 ? NodeType::sequence : NodeType::fallback;
      std::size_t k = pick(1, max_children);
      for (std::size_t i = 0; i < k; ++i) {
        NodeId c = node(m, C, depth + 1, max_depth, max_children, false);
        m.nodes[id].children.push_back(c);
      }
    }
    return id;
  }

  std::mt19937 rng_;
};

}  // namespace cbt::test
