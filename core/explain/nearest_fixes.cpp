// Iterative deepening over the number of changes. At each point of the search the changed state
// q' either meets a known cube of F (then some change must make q' conflict with it: one
// branch per literal of it that can still change), or the tautology check says whether q' lies
// inside R | DC: a state of q' outside gives a new cube of F; a q' inside is a fix when it has
// an allowed state, and else one more literal of q must flip (adding literals cannot leave DC).
// Siblings do not repeat each other: after the branch that sets condition c to v, the later
// branches of that point never set c to v, so every change set is reached once.
#include "core/explain/nearest_fixes.hpp"

#include <algorithm>
#include <functional>
#include <stdexcept>

#include "core/model/assumption.hpp"

namespace cbt {
namespace {

constexpr std::int8_t kFree = -1;
constexpr std::size_t kNone = ~std::size_t(0);

// R's DNF as the search's question: a state of q' outside R | DC (the tautology check),
// widened to a prime cube of F.
class DnfCubes {
 public:
  DnfCubes(std::size_t conditions, const std::vector<Cube>& dnf, const std::vector<Cube>& dont_care,
           const Deadline& deadline)
      : conditions_(conditions), dnf_(dnf), dont_care_(dont_care), deadline_(deadline), occurs_(2 * conditions) {
    index(dnf_, 0);
    index(dont_care_, dnf_.size());
  }

  std::optional<Cube> operator()(const Cube& q) const {
    std::optional<std::vector<bool>> s = uncovered_state(conditions_, dnf_, dont_care_, q, deadline_);
    if (!s) return std::nullopt;
    return widened(*s);
  }

 private:
  // occurs_[2c + v]: the cubes (R's, then DC's, by index) with the literal {c, v}.
  void index(const std::vector<Cube>& cubes, std::size_t first) {
    for (std::size_t i = 0; i < cubes.size(); ++i)
      for (Lit l : cubes[i]) occurs_[2 * l.cond + l.positive].push_back(first + i);
  }

  // A prime cube of F around the full state s (allowed, outside R): its literals dropped in
  // order while the cube still conflicts with every cube of R and DC. conflicts[i] counts the
  // literals of cube i that the cube contradicts.
  Cube widened(const std::vector<bool>& s) const {
    std::vector<std::uint32_t> conflicts(dnf_.size() + dont_care_.size(), 0);
    for (CondId c = 0; c < s.size(); ++c)
      for (std::size_t i : occurs_[2 * c + !s[c]]) ++conflicts[i];
    Cube g;
    for (CondId c = 0; c < s.size(); ++c) {
      const std::vector<std::size_t>& against = occurs_[2 * c + !s[c]];
      if (std::any_of(against.begin(), against.end(), [&](std::size_t i) { return conflicts[i] == 1; })) {
        g.push_back({c, s[c]});
        continue;
      }
      for (std::size_t i : against) --conflicts[i];
    }
    return g;
  }

  std::size_t conditions_;
  const std::vector<Cube>& dnf_;
  const std::vector<Cube>& dont_care_;
  const Deadline& deadline_;
  std::vector<std::vector<std::size_t>> occurs_;
};

class Search {
 public:
  Search(std::size_t conditions, const Cube& state, const FailingCube& failing, const std::vector<Cube>& dont_care,
         std::uint64_t max_fixes, const Deadline& deadline, std::uint64_t most_nodes)
      : given_(state),
        ask_(failing),
        dont_care_(dont_care),
        max_fixes_(max_fixes),
        most_nodes_(most_nodes),
        deadline_(deadline),
        value_(conditions, kFree),
        locked_(conditions, false),
        banned_(conditions, kFree) {
    for (Lit l : state) value_[l.cond] = l.positive;
  }

  // Every fix of `size` changes into out.fixes, until max_fixes (out.more) or the node budget
  // (out.stopped).
  void run(std::uint32_t size, Fixes& out) {
    out_ = &out;
    dfs(size);
  }

 private:
  Cube current() const {
    Cube q;
    for (CondId c = 0; c < value_.size(); ++c)
      if (value_[c] != kFree) q.push_back({c, value_[c] == 1});
    return q;
  }

  bool conflicts(const Cube& g) const {
    return std::any_of(g.begin(), g.end(),
                       [&](Lit l) { return value_[l.cond] != kFree && value_[l.cond] != l.positive; });
  }

  // The known cube of F that q' meets with the fewest literals left to change, kNone when q'
  // conflicts with all of them; `open` its count of such literals.
  std::size_t open_cube(std::size_t& open) const {
    std::size_t best = kNone;
    for (std::size_t i = 0; i < failing_.size(); ++i) {
      if (conflicts(failing_[i])) continue;
      const auto n = static_cast<std::size_t>(
          std::count_if(failing_[i].begin(), failing_[i].end(), [&](Lit l) { return may_set(l.cond, !l.positive); }));
      if (best == kNone || n < open) {
        best = i;
        open = n;
      }
    }
    return best;
  }

  void record() {
    if (out_->fixes.size() == max_fixes_) {
      out_->more = true;
      stop_ = true;
      return;
    }
    Cube changes = changes_;
    std::sort(changes.begin(), changes.end());
    out_->fixes.push_back({std::move(changes), current()});
  }

  // One change: condition c set to v, then the search below it with `left` changes left.
  void change(CondId c, bool v, std::uint32_t left) {
    const std::int8_t before = value_[c];
    value_[c] = static_cast<std::int8_t>(v);
    locked_[c] = true;
    changes_.push_back({c, v});
    dfs(left);
    changes_.pop_back();
    value_[c] = before;
    locked_[c] = false;
  }

  // Whether this path may still set condition c to v (a change: q' has another value or none).
  bool may_set(CondId c, bool v) const { return !locked_[c] && banned_[c] != v && value_[c] != v; }

  // One branch per literal of `lits` that may be set against: its condition set so; each later
  // sibling never sets the earlier ones' conditions to those values.
  void branch(const Cube& lits, std::uint32_t left) {
    std::vector<std::pair<CondId, std::int8_t>> bans;  // what each ban replaced
    for (Lit l : lits) {
      if (stop_) break;
      if (!may_set(l.cond, !l.positive)) continue;
      change(l.cond, !l.positive, left - 1);
      bans.emplace_back(l.cond, banned_[l.cond]);
      banned_[l.cond] = !l.positive;
    }
    for (auto it = bans.rbegin(); it != bans.rend(); ++it) banned_[it->first] = it->second;
  }

  void dfs(std::uint32_t left) {
    if (stop_) return;
    if (++nodes_ > most_nodes_) {
      out_->stopped = stop_ = true;
      return;
    }
    if (nodes_ % 256 == 0) deadline_.throw_if_expired();
    std::size_t open = 0;
    std::size_t g = open_cube(open);
    if (g == kNone) {
      const Cube q = current();
      if (std::optional<Cube> f = ask_(q)) {
        if (conflicts(*f)) throw std::logic_error("a cube of F that the changed state does not meet");
        failing_.push_back(std::move(*f));
        g = failing_.size() - 1;
        open = failing_.back().size();
      } else if (allowed_within(dont_care_, q, deadline_)) {
        record();
        return;
      } else {
        if (left > 0) branch(given_with_values(), left);
        return;
      }
    }
    if (left == 0 || open == 0) return;
    const Cube lits = failing_[g];  // a copy: the branches below may add cubes of F
    branch(lits, left);
  }

  // q's literals as q' has them now (a flip's branch sets each against itself).
  Cube given_with_values() const {
    Cube out;
    for (Lit l : given_) out.push_back({l.cond, value_[l.cond] == 1});
    return out;
  }

  const Cube& given_;
  const FailingCube& ask_;
  const std::vector<Cube>& dont_care_;
  const std::uint64_t max_fixes_;
  const std::uint64_t most_nodes_;
  const Deadline& deadline_;
  std::vector<std::int8_t> value_;   // q' by condition: kFree, 0 or 1
  std::vector<bool> locked_;         // changed on this path
  std::vector<std::int8_t> banned_;  // the value an earlier sibling set it to (kFree: none)
  std::vector<Cube> failing_;        // cubes of F found so far
  Cube changes_;
  Fixes* out_ = nullptr;
  std::uint64_t nodes_ = 0;
  bool stop_ = false;
};

}  // namespace

Fixes nearest_fixes(std::size_t conditions, const Cube& state, const FailingCube& failing,
                    const std::vector<Cube>& dont_care, std::uint64_t max_fixes, const Deadline& deadline,
                    std::uint64_t most_nodes) {
  Fixes out;
  Search search(conditions, state, failing, dont_care, max_fixes, deadline, most_nodes);
  for (std::uint32_t size = 1; size <= conditions; ++size) {
    out.size = size;
    search.run(size, out);
    if (!out.fixes.empty() || out.more || out.stopped) return out;
  }
  return {};  // every change set tried: R has no allowed state
}

Fixes nearest_fixes(std::size_t conditions, const Cube& state, const std::vector<Cube>& dnf,
                    const std::vector<Cube>& dont_care, std::uint64_t max_fixes, const Deadline& deadline,
                    std::uint64_t most_nodes) {
  if (std::none_of(dnf.begin(), dnf.end(), [&](const Cube& c) { return allowed_within(dont_care, c, deadline); }))
    return {};
  const DnfCubes cubes(conditions, dnf, dont_care, deadline);
  return nearest_fixes(conditions, state, FailingCube(std::cref(cubes)), dont_care, max_fixes, deadline, most_nodes);
}

}  // namespace cbt
