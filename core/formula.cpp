// A factored form of the prime DNF: the most frequent literal is pulled out of the cubes that
// share it, recursively (a & b | a & c | d  ->  a & (b | c) | d). Greedy, so short rather than
// minimum; equivalent to the DNF by construction (distributivity), and the tests evaluate both.
#include <algorithm>
#include <map>

#include "core/core.hpp"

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

Formula factor(const std::vector<Cube>& dnf) {
  if (dnf.empty()) return constant(false);
  if (dnf.size() == 1) return conjunction(dnf[0]);
  for (const Cube& c : dnf)
    if (c.empty()) return constant(true);
  std::map<Lit, std::size_t> count;
  for (const Cube& c : dnf)
    for (Lit l : c) ++count[l];
  auto best = std::max_element(count.begin(), count.end(),
                               [](const auto& a, const auto& b) { return a.second < b.second; });
  if (best->second < 2) {
    std::vector<Formula> parts;
    for (const Cube& c : dnf) parts.push_back(conjunction(c));
    return join(Formula::Kind::disjunction, std::move(parts));
  }
  const Lit pivot = best->first;
  std::vector<Cube> with, without;
  for (const Cube& c : dnf) {
    if (std::binary_search(c.begin(), c.end(), pivot)) {
      Cube rest;
      for (Lit l : c)
        if (l != pivot) rest.push_back(l);
      with.push_back(std::move(rest));
    } else {
      without.push_back(c);
    }
  }
  Formula inner = factor(with);
  Formula term = inner.kind == Formula::Kind::constant && inner.value
                     ? literal(pivot)
                     : join(Formula::Kind::conjunction, {literal(pivot), std::move(inner)});
  if (without.empty()) return term;
  return join(Formula::Kind::disjunction, {std::move(term), factor(without)});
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
