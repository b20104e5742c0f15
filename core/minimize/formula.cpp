// A factored form of the prime DNF: the most frequent literal is pulled out of the cubes that
// share it, recursively (a & b | a & c | d  ->  a & (b | c) | d), and parts that then share
// what follows their first factor are joined (a & X | b & X  ->  (a | b) & X), so a product
// of disjunctions reads as one, not as its expansion. Greedy, so short rather than minimum;
// equivalent to the DNF by construction (distributivity), and the tests evaluate both.
#include <algorithm>
#include <map>
#include <optional>
#include <set>
#include <unordered_map>

#include "core/core.hpp"
#include "core/model/deadline.hpp"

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

Formula cube_formula(const Cube& cube) {
  std::vector<Formula> parts;
  for (Lit l : cube) parts.push_back(literal(l));
  return parts.empty() ? constant(true) : join(Formula::Kind::conjunction, std::move(parts));
}

// How many cubes still to be factored hold each literal, ordered by (count desc, literal),
// kept up to date as cubes leave, so each split costs the cubes it moves, not the whole DNF.
class LiteralCounts {
 public:
  explicit LiteralCounts(const std::vector<Cube>& dnf) : dnf_(dnf), gone_(dnf.size(), false), left_(dnf.size()) {
    for (std::size_t i = 0; i < dnf.size(); ++i)
      for (Lit l : dnf[i]) {
        ++count_[l];
        holders_[l].push_back(i);
      }
    for (const auto& [l, n] : count_) order_.insert({n, l});
  }
  // The most frequent literal (ties: the smallest) when two cubes left share it.
  std::optional<Lit> pivot() const {
    if (left_ == 0 || order_.begin()->first < 2) return std::nullopt;
    return order_.begin()->second;
  }
  // Takes the cubes left that hold `pivot`, without it.
  std::vector<Cube> take_holders(Lit pivot) {
    std::vector<Cube> with;
    for (std::size_t i : holders_[pivot]) {
      if (gone_[i]) continue;
      gone_[i] = true;
      --left_;
      Cube rest;
      for (Lit l : dnf_[i]) {
        auto& n = count_[l];
        order_.erase({n, l});
        if (--n > 0) order_.insert({n, l});
        if (l != pivot) rest.push_back(l);
      }
      with.push_back(std::move(rest));
    }
    return with;
  }
  bool gone(std::size_t i) const { return gone_[i]; }

 private:
  struct ByCount {
    bool operator()(const std::pair<std::size_t, Lit>& a, const std::pair<std::size_t, Lit>& b) const {
      return a.first != b.first ? a.first > b.first : a.second < b.second;
    }
  };
  const std::vector<Cube>& dnf_;
  std::map<Lit, std::size_t> count_;
  std::map<Lit, std::vector<std::size_t>> holders_;  // the cubes holding each literal
  std::set<std::pair<std::size_t, Lit>, ByCount> order_;
  std::vector<bool> gone_;
  std::size_t left_;
};

std::size_t hash_of(const Formula& f) {
  std::size_t h = static_cast<std::size_t>(f.kind) * 0x9e3779b97f4a7c15ULL ^ f.value;
  h = h * 31 + (static_cast<std::size_t>(f.lit.cond) << 1 | f.lit.positive);
  for (const Formula& c : f.children) h = h * 0x100000001b3ULL ^ hash_of(c);
  return h;
}

// The parts of a disjunction with l1 & F | l2 & F | ... joined into (l1 | l2 | ...) & F, where
// l is a conjunction's first child and F the rest; the first of a group keeps its place.
std::vector<Formula> joined_cofactors(std::vector<Formula> parts) {
  struct Group {
    std::vector<Formula> heads;
    Formula rest;
  };
  std::vector<Group> groups;
  std::unordered_multimap<std::size_t, std::size_t> by_rest;  // hash of rest -> group
  std::vector<std::optional<Formula>> order;                  // a part kept as it is, or nullopt: groups[i]
  std::vector<std::size_t> group_at;
  for (Formula& p : parts) {
    if (p.kind != Formula::Kind::conjunction) {
      order.push_back(std::move(p));
      continue;
    }
    Formula head = std::move(p.children[0]);
    Formula rest =
        join(Formula::Kind::conjunction, std::vector<Formula>(std::make_move_iterator(p.children.begin() + 1),
                                                              std::make_move_iterator(p.children.end())));
    const std::size_t h = hash_of(rest);
    auto [from, to] = by_rest.equal_range(h);
    auto same = std::find_if(from, to, [&](const auto& e) { return groups[e.second].rest == rest; });
    if (same != to) {
      groups[same->second].heads.push_back(std::move(head));
      continue;
    }
    by_rest.emplace(h, groups.size());
    group_at.push_back(groups.size());
    order.push_back(std::nullopt);
    groups.push_back({{}, std::move(rest)});
    groups.back().heads.push_back(std::move(head));
  }
  std::vector<Formula> out;
  std::size_t next_group = 0;
  for (std::optional<Formula>& o : order) {
    if (o) {
      out.push_back(std::move(*o));
      continue;
    }
    Group& g = groups[group_at[next_group++]];
    out.push_back(
        join(Formula::Kind::conjunction, {join(Formula::Kind::disjunction, std::move(g.heads)), std::move(g.rest)}));
  }
  return out;
}

}  // namespace

// One level: the cubes are split by the most frequent literal, the cubes holding it factored
// under it (recursion as deep as the longest cube), the rest split again in a loop.
Formula factor(const std::vector<Cube>& dnf, const Deadline& deadline) {
  if (dnf.empty()) return constant(false);
  if (dnf.size() == 1) return cube_formula(dnf[0]);
  if (std::any_of(dnf.begin(), dnf.end(), [](const Cube& c) { return c.empty(); })) return constant(true);
  LiteralCounts counts(dnf);
  std::vector<Formula> parts;
  while (const std::optional<Lit> pivot = counts.pivot()) {
    deadline.throw_if_expired();
    std::vector<Cube> holders = counts.take_holders(*pivot);
    std::sort(holders.begin(), holders.end());  // the same cubes factor the same, whatever their order
    Formula inner = factor(holders, deadline);
    parts.push_back(inner.kind == Formula::Kind::constant && inner.value
                        ? literal(*pivot)
                        : join(Formula::Kind::conjunction, {literal(*pivot), std::move(inner)}));
  }
  for (std::size_t i = 0; i < dnf.size(); ++i)
    if (!counts.gone(i)) parts.push_back(cube_formula(dnf[i]));
  return join(Formula::Kind::disjunction, joined_cofactors(std::move(parts)));
}

bool evaluate(const Formula& f, const std::vector<bool>& state) {
  switch (f.kind) {
    case Formula::Kind::constant: return f.value;
    case Formula::Kind::literal: return state[f.lit.cond] == f.lit.positive;
    case Formula::Kind::conjunction:
      return std::all_of(f.children.begin(), f.children.end(), [&](const Formula& c) { return evaluate(c, state); });
    case Formula::Kind::disjunction:
      return std::any_of(f.children.begin(), f.children.end(), [&](const Formula& c) { return evaluate(c, state); });
  }
  return false;
}

bool evaluate(const std::vector<Cube>& dnf, const std::vector<bool>& state) {
  return std::any_of(dnf.begin(), dnf.end(), [&](const Cube& c) {
    return std::all_of(c.begin(), c.end(), [&](Lit l) { return state[l.cond] == l.positive; });
  });
}

}  // namespace cbt
