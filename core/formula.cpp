// A factored form of the prime DNF: the most frequent literal is pulled out of the cubes that
// share it, recursively (a & b | a & c | d  ->  a & (b | c) | d). Greedy, so short rather than
// minimum; equivalent to the DNF by construction (distributivity), and the tests evaluate both.
#include <algorithm>
#include <map>
#include <set>

#include "core/core.hpp"
#include "core/deadline.hpp"

namespace cbt {
namespace {

Formula constant(bool v) { return {Formula::Kind::constant, v, {}, {}}; }
Formula literal(Lit l) { return {Formula::Kind::literal, false, l, {}}; }

// Joins parts under one connective, flattening nested parts of the same kind.
Formula join(Formula::Kind kind, std::vector<Formula> parts) {
  Formula f{kind, false, {}, {}};
  for (Formula& p : parts) {
    if (p.kind == kind) {
      for (Formula& c : p.children) f.children.push_back(std::move(c));
    } else {
      f.children.push_back(std::move(p));
    }
  }
  if (f.children.size() == 1) return std::move(f.children[0]);
  return f;
}

Formula conjunction(const Cube& cube) {
  std::vector<Formula> parts;
  for (Lit l : cube) parts.push_back(literal(l));
  return parts.empty() ? constant(true) : join(Formula::Kind::conjunction, std::move(parts));
}

}  // namespace

// One level: the cubes are split by the most frequent literal (ties: the smallest), the cubes
// holding it factored under it (recursion as deep as the longest cube), the rest split again
// in a loop. Literal counts are kept up to date as cubes leave, ordered by (count desc, literal),
// so each split costs the cubes it moves, not the whole DNF again.
Formula factor(const std::vector<Cube>& dnf, const Deadline& deadline) {
  if (dnf.empty()) return constant(false);
  if (dnf.size() == 1) return conjunction(dnf[0]);
  for (const Cube& c : dnf)
    if (c.empty()) return constant(true);
  std::map<Lit, std::size_t> count;
  std::map<Lit, std::vector<std::size_t>> holders;  // the cubes holding each literal
  for (std::size_t i = 0; i < dnf.size(); ++i)
    for (Lit l : dnf[i]) {
      ++count[l];
      holders[l].push_back(i);
    }
  auto by_count = [](const std::pair<std::size_t, Lit>& a, const std::pair<std::size_t, Lit>& b) {
    return a.first != b.first ? a.first > b.first : a.second < b.second;
  };
  std::set<std::pair<std::size_t, Lit>, decltype(by_count)> order(by_count);
  for (const auto& [l, n] : count) order.insert({n, l});
  std::vector<bool> gone(dnf.size(), false);
  std::size_t left = dnf.size();
  std::vector<Formula> parts;
  while (left > 0 && order.begin()->first >= 2) {
    deadline.throw_if_expired();
    const Lit pivot = order.begin()->second;
    std::vector<Cube> with;
    for (std::size_t i : holders[pivot]) {
      if (gone[i]) continue;
      gone[i] = true;
      --left;
      Cube rest;
      for (Lit l : dnf[i]) {
        auto& n = count[l];
        order.erase({n, l});
        if (--n > 0) order.insert({n, l});
        if (l != pivot) rest.push_back(l);
      }
      with.push_back(std::move(rest));
    }
    Formula inner = factor(with, deadline);
    parts.push_back(inner.kind == Formula::Kind::constant && inner.value
                        ? literal(pivot)
                        : join(Formula::Kind::conjunction, {literal(pivot), std::move(inner)}));
  }
  for (std::size_t i = 0; i < dnf.size(); ++i)
    if (!gone[i]) parts.push_back(conjunction(dnf[i]));
  return join(Formula::Kind::disjunction, std::move(parts));
}

bool evaluate(const Formula& f, const std::vector<bool>& state) {
  switch (f.kind) {
    case Formula::Kind::constant: return f.value;
    case Formula::Kind::literal: return state[f.lit.cond] == f.lit.positive;
    case Formula::Kind::conjunction:
      return std::all_of(f.children.begin(), f.children.end(),
                         [&](const Formula& c) { return evaluate(c, state); });
    case Formula::Kind::disjunction:
      return std::any_of(f.children.begin(), f.children.end(),
                         [&](const Formula& c) { return evaluate(c, state); });
  }
  return false;
}

bool evaluate(const std::vector<Cube>& dnf, const std::vector<bool>& state) {
  return std::any_of(dnf.begin(), dnf.end(), [&](const Cube& c) {
    return std::all_of(c.begin(), c.end(), [&](Lit l) { return state[l.cond] == l.positive; });
  });
}

}  // namespace cbt
