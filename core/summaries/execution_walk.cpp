// The backward walk of the execution semantics (core/summaries/execution_summary.hpp): as core/summaries/summarize.cpp
// for plans, but what must hold after a node depends on how it ended, so each node is asked
// with two sets (after its Success, after its Failure) and answers with one (before it):
//   sequence, repeat  the last part with (after Success, after Failure), each earlier part with
//                     (what the next part needs, after Failure)
//   fallback, retry   likewise with the roles of Success and Failure swapped
//   inverter          (after Failure, after Success); force_success (after Success, twice);
//                     force_failure (after Failure, twice)
//   if_then_else      each branch with (after Success, after Failure), then the first child with
//                     (what the second needs, what the third needs or else after Failure)
//   parallel_all      likewise, by the failures f before child j: its success asks what child
//                     j + 1 needs with f, its failure with f + 1 (capped at max_failures); past
//                     the last child, fewer than max_failures is Success
//   parallel          child j, with s of the children before it succeeded, is asked with what
//                     the parallel needs once s + 1 reaches the success threshold or else what
//                     child j + 1 needs with s + 1, and likewise for its failure
// A summarized node answers at once (its success pairs composed with the first set, its failure
// pairs with the second); the others are frames on an explicit stack, since trees may be deep.
#include <algorithm>
#include <array>

#include "core/internal.hpp"
#include "core/minimize/minimize.hpp"
#include "core/minimize/tautology.hpp"
#include "core/semantics/tick.hpp"
#include "core/summaries/execution_summary.hpp"

namespace cbt {
namespace {

// may[id][1] is false when node id's tick can never succeed, may[id][0] when it can never
// fail, by the shape and the leaves alone (an action without pre never fails); true means
// "perhaps", so what they exclude is certain.
std::vector<std::array<bool, 2>> may_end(const Model& m) {
  std::vector<std::array<bool, 2>> may(m.nodes.size());
  for (std::size_t id = m.nodes.size(); id-- > 0;) {
    const Node& n = m.nodes[id];
    auto count = [&](bool succeeded) {
      return static_cast<std::uint32_t>(
          std::count_if(n.children.begin(), n.children.end(), [&](NodeId c) { return may[c][succeeded]; }));
    };
    const auto k = static_cast<std::uint32_t>(n.children.size());
    const std::uint32_t successes = count(true), failures = count(false);
    switch (base_type(n.type)) {
      case NodeType::action: {
        const Action& a = m.actions[n.action];
        may[id] = {!a.pre.empty() || (m.choices && a.may_fail), true};
        break;
      }
      case NodeType::condition: may[id] = {true, true}; break;
      case NodeType::sequence:
      case NodeType::repeat: may[id] = {failures > 0, successes == k}; break;
      case NodeType::fallback:
      case NodeType::retry: may[id] = {failures == k, successes > 0}; break;
      case NodeType::parallel: may[id] = {failures >= failure_threshold(n), successes >= success_threshold(n)}; break;
      case NodeType::inverter: may[id] = {successes > 0, failures > 0}; break;
      case NodeType::force_success: may[id] = {false, true}; break;
      case NodeType::force_failure: may[id] = {true, false}; break;
      case NodeType::always_success: may[id] = {false, true}; break;
      case NodeType::always_failure: may[id] = {true, false}; break;
      case NodeType::parallel_all: may[id] = {failures >= max_failures(n), successes + max_failures(n) > k}; break;
      case NodeType::if_then_else: {
        const std::array<bool, 2>& then = may[n.children[1]];
        const std::array<bool, 2>& other = k > 2 ? may[n.children[2]] : std::array<bool, 2>{true, false};
        may[id] = {then[0] || other[0], then[1] || other[1]};
        break;
      }
      default: break;  // none of the others: base_type() and one_tick_form() leave none
    }
  }
  return may;
}

class TickWalk {
 public:
  TickWalk(const Model& m, const TickSummaries& summary, PairAlgebra& algebra, std::size_t prime_past)
      : m_(m),
        summary_(summary),
        algebra_(algebra),
        none_(algebra.words(), 0),
        tautology_(algebra.words(), algebra.deadline()),
        may_end_(may_end(m)),
        prime_past_(prime_past) {}

  std::optional<PairSet> requirements(PairSet goal) {
    enter(0, std::move(goal), PairSet(algebra_.words()));
    while (!stack_.empty()) {
      Frame& f = stack_.back();
      if (f.waiting && !take_result(f)) return std::nullopt;
      f.waiting = false;
      Ask ask{0, PairSet(algebra_.words()), PairSet(algebra_.words())};
      const bool asks = next_ask(f, ask);
      if (gave_up_) return std::nullopt;
      if (!asks) {
        result_ = finish(f);
        stack_.pop_back();
        if (!result_) return std::nullopt;
        continue;
      }
      ++f.asked;
      f.waiting = true;
      enter(ask.node, std::move(ask.on_success), std::move(ask.on_failure));
    }
    return std::move(result_);
  }

 private:
  struct Ask {
    NodeId node;
    PairSet on_success, on_failure;
  };
  struct Frame {
    NodeId id;
    PairSet on_success, on_failure;  // what must hold when the node ends, by its status
    PairSet acc;                     // chains and decorators: what the part asked last needs
    std::size_t asked = 0;
    bool waiting = false;     // for the answer to an ask
    bool settled = false;     // repeat, retry: a copy of the child answered as the one after it
    std::vector<Word> reads;  // chains: the variables acc reads
    std::size_t parts = 0;    // chains: the parts that can be ticked
    // parallel: what child j + 1 needs and what child j needs, by successes before it; the
    // asks in the order made, (j, s) from the last child back. if_then_else: `now` holds what
    // each branch needs.
    std::vector<PairSet> later, now;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> order;
  };

  // Starts node id: at once through its summary, or a frame.
  void enter(NodeId id, PairSet on_success, PairSet on_failure) {
    if (summary_[id]) {
      result_ = through(*summary_[id], on_success, on_failure);
      return;
    }
    const Node& node = m_.nodes[id];
    Frame f{id, std::move(on_success), std::move(on_failure), PairSet(algebra_.words()), 0, false, false, {}, 0, {}, {},
            {}};
    if (is_chain(node.type)) {
      f.acc = goes_on_success(node.type) ? f.on_success : f.on_failure;
      f.reads = required(f.acc);
      f.parts = tickable_parts(node);
    }
    if (node.type == NodeType::parallel || node.type == NodeType::parallel_all) plan_parallel(node, f);
    stack_.push_back(std::move(f));
  }

  // What must hold before a summarized node: its runs of each status composed with what must
  // hold after that status. When the runs of one status X change nothing that X's
  // continuation reads, that part is the continuation's cubes cut to X's start states; a cube
  // q of it whose runs of the other status Y all end well (q & start(Y) inside good(Y), i.e.
  // q inside good(Y) | start(X), as every state starts a run of X or of Y) is kept whole
  // instead of cut, since good(Y) holds the rest of q already. Without this, the requirement
  // before a fallback of k children would spell out in 2^k cubes the states from which all of
  // them fail. The test reads X's runs, not Y's: when nothing is asked after Y, the summary
  // may hold no runs of Y (execution_summary.hpp).
  std::optional<PairSet> through(const Outcomes& o, const PairSet& on_success, const PairSet& on_failure) {
    const bool x = on_success.live() >= on_failure.live();  // the side with more cubes to keep whole
    const PairSet& after_x = x ? on_success : on_failure;
    std::optional<PairSet> good_y = runs_into(o.by(!x), x ? on_failure : on_success);
    if (!good_y || after_x.live() == 0) return simplified(std::move(good_y));
    std::optional<PairSet> runs_x = algebra_.projected(o.by(x), after_x);
    if (!runs_x) return std::nullopt;
    PairSet out = *good_y, cut(algebra_.words());
    const bool unchanged = !writes_outside(*runs_x, nullptr);
    CubeMatrix well = matrix_of(*good_y);  // good(Y) | start(X)
    add_starts(well, o.by(x));
    for (std::size_t i = 0; i < after_x.rows(); ++i)
      if (after_x.alive(i)) (unchanged && holds_over(well, after_x.row(i)) ? out : cut).insert(after_x.row(i));
    std::optional<PairSet> rest = algebra_.compose(*runs_x, cut, none_.data());
    if (!rest || !algebra_.absorb(out, *rest)) return std::nullopt;
    return primed(algebra_.reduced(std::move(out)), stack_.empty());
  }

  // s, or past prime_past_ rows its irredundant prime cover (the minimizer's, core/minimize/minimize.hpp):
  // the cuts of the walk leave many small cubes of what a few large ones say, and every cube
  // is cut again by each node before this one.
  // The root's set (`root`) is R, which the caller minimizes anyway.
  // A set that comes back unchanged from the frames below (a chain whose parts all passed it
  // through) is the cover made last, and is not covered again.
  std::optional<PairSet> primed(std::optional<PairSet> s, bool root) {
    if (!s || s->live() <= prime_past_ || root) return simplified(std::move(s));
    algebra_.tick(8 * algebra_.words() * s->live());
    if (last_cover_ && s->live() == last_cover_->live() && same_pairs(*s, *last_cover_)) return s;
    const std::size_t w = algebra_.words();
    std::vector<Cube> cubes;
    for (std::size_t i = 0; i < s->rows(); ++i) {
      if (!s->alive(i)) continue;
      Cube c;  // bit b of the rows stands for condition b here, as the minimizer needs no names
      for_each_bit(s->row(i), 2 * w, [&](std::size_t l) {
        c.push_back({static_cast<CondId>(l % (64 * w)), l < 64 * w});
      });
      std::sort(c.begin(), c.end());
      cubes.push_back(std::move(c));
    }
    const BitIndex index(cubes);
    TautologyCheck check(index.words(), algebra_.deadline());
    PairSet out(w);
    std::vector<Word> row(4 * w);
    for (const Cube& c : expand_to_primes(std::move(cubes), {}, index, check, algebra_.deadline())) {
      std::fill(row.begin(), row.end(), 0);
      for (Lit l : c) set_bit(row.data() + (l.positive ? 0 : w), l.cond);
      out.insert(row.data());
    }
    last_cover_ = out;
    return out;
  }

  // s, or the one cube `true` when s covers every state: merges and subsumption do not see
  // that a cover such as {!a, !b, a & b} is true, and the requirements before the node
  // would otherwise be cut by every cube of it.
  std::optional<PairSet> simplified(std::optional<PairSet> s) {
    if (!s || s->live() < 2) return s;
    algebra_.tick(2 * algebra_.words() * s->live());
    return tautology_.holds(matrix_of(*s)) ? identity(algebra_.words()) : std::move(s);
  }

  // The start states of `runs` from which they end in `after`.
  std::optional<PairSet> runs_into(const PairSet& runs, const PairSet& after) {
    if (after.live() == 0) return PairSet(algebra_.words());
    std::optional<PairSet> s = algebra_.projected(runs, after);
    return s ? algebra_.compose(*s, after, none_.data()) : std::nullopt;
  }

  // Whether every state of the cube q satisfies some row of f.
  bool holds_over(const CubeMatrix& f, const Word* q) {
    algebra_.tick(2 * algebra_.words() * (f.rows() + 1));
    return tautology_.holds(f.restrict_to(q));
  }

  // Adds the start cubes of the runs to f.
  static void add_starts(CubeMatrix& f, const PairSet& runs) {
    for (std::size_t i = 0; i < runs.rows(); ++i)
      if (runs.alive(i)) f.add(runs.row(i));
  }

  // The asks of a parallel, (j, s) from the last child back: s the successes before child j
  // (parallel_all: the failures, up to max_failures).
  void plan_parallel(const Node& node, Frame& f) const {
    const auto k = static_cast<std::uint32_t>(node.children.size());
    if (node.type == NodeType::parallel_all) {
      const std::uint32_t most = max_failures(node);
      for (std::uint32_t j = k; j-- > 0;)
        for (std::uint32_t s = 0; s <= std::min(j, most); ++s) f.order.push_back({j, s});
      f.later.assign(most + 1, PairSet(algebra_.words()));
      f.now = f.later;
      return;
    }
    const std::uint32_t need = success_threshold(node), fail = failure_threshold(node);
    for (std::uint32_t j = k; j-- > 0;)  // running before child j: s < need successes, j - s < fail failures
      for (std::uint32_t s = j + 1 > fail ? j + 1 - fail : 0; s < need && s <= j; ++s) f.order.push_back({j, s});
    f.later.assign(need, PairSet(algebra_.words()));
    f.now = f.later;
  }

  // The next child frame f asks, and with what; false when f has its answer.
  bool next_ask(Frame& f, Ask& ask) {
    const Node& node = m_.nodes[f.id];
    if (node.type == NodeType::parallel || node.type == NodeType::parallel_all) return parallel_ask(node, f, ask);
    if (is_chain(node.type)) return chain_ask(node, f, ask);
    if (base_type(node.type) == NodeType::if_then_else) {
      const std::size_t branches = node.children.size() - 1;
      if (f.asked > branches) return false;
      ask = f.asked < branches ? Ask{node.children[1 + f.asked], f.on_success, f.on_failure}
                               : Ask{node.children[0], f.now[0], branches == 2 ? f.now[1] : f.on_failure};
      return true;
    }
    if (f.asked == 1) return false;
    const NodeId c = node.children[0];
    switch (base_type(node.type)) {
      case NodeType::inverter: ask = {c, f.on_failure, f.on_success}; break;
      case NodeType::force_success: ask = {c, f.on_success, f.on_success}; break;
      default: ask = {c, f.on_failure, f.on_failure}; break;  // force_failure
    }
    return true;
  }

  bool parallel_ask(const Node& node, const Frame& f, Ask& ask) const {
    if (f.asked == f.order.size()) return false;
    const auto [j, s] = f.order[f.asked];
    if (node.type == NodeType::parallel_all) {  // s failures before child j
      const std::uint32_t most = max_failures(node);
      const bool last = j + 1 == node.children.size();
      const std::uint32_t failed = std::min(s + 1, most);
      auto after = [&](std::uint32_t f_after) -> const PairSet& {
        return last ? (f_after < most ? f.on_success : f.on_failure) : f.later[f_after];
      };
      ask = {node.children[j], after(s), after(failed)};
      return true;
    }
    const bool succeeds = s + 1 == success_threshold(node), fails = j - s + 1 == failure_threshold(node);
    ask = {node.children[j], succeeds ? f.on_success : f.later[s + 1], fails ? f.on_failure : f.later[s]};
    return true;
  }

  // The parts from the last one back, those that pass through added to acc in place.
  bool chain_ask(const Node& node, Frame& f, Ask& ask) {
    const std::size_t n = f.parts;
    const bool on = goes_on_success(node.type);
    while (f.asked < n && !f.settled && !gave_up_) {
      const NodeId c = part(node, n - 1 - f.asked);
      if (!summary_[c] || !passes_through(*summary_[c], on, f)) break;
      ++f.asked;
    }
    if (f.asked == n || f.settled || gave_up_) return false;
    const NodeId c = part(node, n - 1 - f.asked);
    ask = {c, on ? f.acc : f.on_success, on ? f.on_failure : f.acc};
    return true;
  }

  // Folds the answer to the last ask into frame f; false when there is none (past the limit).
  bool take_result(Frame& f) {
    if (!result_) return false;
    if (base_type(m_.nodes[f.id].type) == NodeType::if_then_else && f.now.size() + 1 < m_.nodes[f.id].children.size()) {
      f.now.push_back(std::move(*result_));  // a branch's; the first child's answer is acc
      return true;
    }
    if (m_.nodes[f.id].type != NodeType::parallel && m_.nodes[f.id].type != NodeType::parallel_all) {
      const NodeType t = m_.nodes[f.id].type;
      f.settled = (t == NodeType::repeat || t == NodeType::retry) && same_pairs(*result_, f.acc);
      f.acc = std::move(*result_);
      if (is_chain(t)) f.reads = required(f.acc);
      return true;
    }
    const auto [j, s] = f.order[f.asked - 1];
    f.now[s] = std::move(*result_);
    if (f.asked == f.order.size() || f.order[f.asked].first != j) std::swap(f.later, f.now);
    return true;
  }

  std::optional<PairSet> finish(Frame& f) {
    if (m_.nodes[f.id].type == NodeType::parallel || m_.nodes[f.id].type == NodeType::parallel_all)
      return std::move(f.later[0]);
    // passes_through() only added to acc; the frame is on the stack still
    return primed(algebra_.reduced(std::move(f.acc)), stack_.size() == 1);
  }

  // The parts of a chain up to the first one that can never go on (a fallback's child that
  // cannot fail): the parts after it are never ticked, and their requirements could only be
  // large for nothing.
  std::size_t tickable_parts(const Node& node) const {
    const bool on = goes_on_success(node.type);
    for (std::size_t j = 0; j < parts(node); ++j)
      if (!may_end_[part(node, j)][on]) return j + 1;
    return parts(node);
  }

  // A chain's part with a summary whose runs that go on change nothing acc reads, and whose
  // runs that stop the chain all end in what the chain needs after stopping: what must hold
  // before it is acc together with where it stops (each state either goes on, keeping acc's
  // answer, or stops, well), so it is added to acc in place without an ask. This is the
  // common fallback over guarded branches: without it each branch would copy and reduce the
  // requirements of all the branches after it.
  bool passes_through(const Outcomes& o, bool on, Frame& f) {
    const std::size_t w = algebra_.words();
    const PairSet& going = o.by(on);
    if (writes_any_of(going, f.reads.data())) return false;
    std::optional<PairSet> good = simplified(runs_into(o.by(!on), on ? f.on_failure : f.on_success));
    if (!good) {
      gave_up_ = true;
      return false;
    }
    // every state that stops lies in good: good | start(going) is true (with no runs of
    // going kept, since nothing is asked after them, good must be true alone)
    CubeMatrix well = matrix_of(*good);
    add_starts(well, going);
    algebra_.tick(2 * w * (well.rows() + 1));
    if (!tautology_.holds(well)) return false;
    const std::size_t before = f.acc.live();
    if (same_pairs(*good, identity(w))) f.acc = PairSet(w);  // true: nothing else is needed
    if (!algebra_.absorb(f.acc, *good)) {
      std::optional<PairSet> r = algebra_.reduced(std::move(f.acc));
      if (!r) {
        gave_up_ = true;
        return false;
      }
      f.acc = std::move(*r);
    }
    const std::vector<Word> read = required(*good);
    for (std::size_t k = 0; k < w; ++k) f.reads[k] |= read[k];
    // the same part again added nothing: every later copy adds nothing either
    f.settled = f.acc.live() == before && is_decorator(m_.nodes[f.id].type);
    return true;
  }

  CubeMatrix matrix_of(const PairSet& s) const {
    CubeMatrix m(algebra_.words());
    for (std::size_t i = 0; i < s.rows(); ++i)
      if (s.alive(i)) m.add(s.row(i));
    return m;
  }

  const Model& m_;
  const TickSummaries& summary_;
  PairAlgebra& algebra_;
  std::vector<Word> none_;  // nothing is live after the goal
  TautologyCheck tautology_;
  std::vector<Frame> stack_;
  std::optional<PairSet> result_;
  bool gave_up_ = false;  // a set passed the limit outside an ask
  std::vector<std::array<bool, 2>> may_end_;
  std::size_t prime_past_;
  std::optional<PairSet> last_cover_;  // primed()'s last cover
};

}  // namespace

std::optional<PairSet> tick_requirements(const Model& m, const TickSummaries& summary, PairAlgebra& algebra,
                                         PairSet goal, std::size_t prime_past) {
  return TickWalk(m, summary, algebra, prime_past).requirements(std::move(goal));
}

}  // namespace cbt
