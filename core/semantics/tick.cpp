#include "core/semantics/tick.hpp"

#include <algorithm>
#include <limits>
#include <utility>

#include "core/semantics/schedule.hpp"
#include "core/tuning.hpp"

namespace cbt {
namespace {

std::uint32_t saturated(std::uint64_t v) {
  return static_cast<std::uint32_t>(std::min<std::uint64_t>(v, std::numeric_limits<std::uint32_t>::max()));
}

// The run as BehaviorTree.CPP 4.10 makes it (tick.hpp), each node's memory as its source keeps
// it, remembering which conditions of the initial state it read. A condition not `fixed` is
// decided true where the run first reads it (for_each_run() takes the other value as another
// run); a trace, when given, gets one step per node ticked. With outcomes, the ticks of may_fail
// actions whose pre holds are choices too (OutcomeChoice): the first ones as `forced` says,
// later ones Success and a decision of their own (kOutcome among the decided), while fewer than
// the most failures have failed. Recursion as deep as the tree, which api/'s depth limit bounds.
class Machine {
 public:
  Machine(const Model& m, std::vector<bool> initial, std::vector<bool> fixed, std::vector<TickStep>* trace = nullptr,
          const Deadline* deadline = nullptr)
      : m_(m),
        pauses_(m.btcpp_version >= 4),
        value_(std::move(initial)),
        fixed_(std::move(fixed)),
        known_(value_.size(), false),
        mem_(m.nodes.size()),
        trace_(trace),
        deadline_(deadline) {}

  // tickWhileRunning(): the root ticked until it returns something but RUNNING.
  Ending run() {
    for (root_tick_ = 0;; ++root_tick_) {
      const TickStatus s = execute(0);
      if (s != TickStatus::running) {
        mem_[0].status = TickStatus::idle;
        ++root_tick_;
        return s == TickStatus::success ? Ending::success : Ending::failure;
      }
      if (came_back()) return Ending::never;
    }
  }
  std::uint32_t root_ticks() const { return root_tick_; }
  std::uint32_t failures() const { return failures_; }

  // The outcomes of the may_fail actions' ticks: the first as `forced` says (true: Failure),
  // at most `most` failures. Without a call, every action succeeds when its pre holds.
  void choose_outcomes(const std::vector<bool>* forced, std::uint32_t most) {
    forced_ = forced;
    most_failures_ = most;
  }

  // The first literal of the goal that does not hold, if any.
  std::optional<Lit> false_goal() {
    for (Lit l : m_.goal)
      if (!holds(l)) return l;
    return std::nullopt;
  }

  Cube take_read() {
    std::sort(read_.begin(), read_.end());
    return std::move(read_);
  }
  std::vector<bool> take_state() { return std::move(value_); }
  // in the order they were read; kOutcome: a may_fail action's tick that took Success
  const std::vector<CondId>& decided() const { return decided_; }
  static constexpr CondId kOutcome = ~CondId(0);

 private:
  // What BehaviorTree.CPP keeps of a node between its ticks: its status; `at`, the index of a
  // sequence, fallback, sequence_with_memory, pipeline_sequence, round_robin or recovery, the
  // branch of an if_then_else (0: the condition's turn), the count of a repeat or retry; a
  // parallel's tallies (a round_robin's failures, a recovery's retries in `successes`); and
  // `done`, that this child finished in its parallel or parallel_all.
  struct Memory {
    TickStatus status = TickStatus::idle;
    bool done = false;
    std::uint32_t at = 0, successes = 0, failures = 0;
    friend bool operator==(const Memory&, const Memory&) = default;
  };
  struct Configuration {
    std::vector<bool> value, known;
    std::vector<Memory> mem;
  };

  bool holds(Lit l) {
    if (!known_[l.cond]) {
      known_[l.cond] = true;
      if (!fixed_[l.cond]) {
        value_[l.cond] = true;
        decided_.push_back(l.cond);
      }
      read_.push_back({l.cond, value_[l.cond]});
    }
    if (value_[l.cond] != l.positive) false_literal_ = l;
    return value_[l.cond] == l.positive;
  }
  void write(Lit l) {
    known_[l.cond] = true;
    value_[l.cond] = l.positive;
  }
  static TickStatus status_of(bool success) { return success ? TickStatus::success : TickStatus::failure; }

  // Whether this tick of a may_fail action whose pre holds fails (choose_outcomes()). Once the
  // forced outcomes are spent the run is again a function of its configuration: the cycle
  // detection starts over.
  bool fails_now() {
    if (!forced_ || failures_ >= most_failures_) return false;
    const std::size_t i = outcome_++;
    if (i >= forced_->size()) {
      decided_.push_back(kOutcome);
      return false;
    }
    if (outcome_ == forced_->size()) {
      saved_.reset();
      saved_every_ = 1;
      since_saved_ = 0;
    }
    failures_ += (*forced_)[i] ? 1 : 0;
    return (*forced_)[i];
  }

  // Whether the configuration after this root tick was seen before (Brent's cycle detection:
  // one saved configuration, replaced at powers of two). The run is deterministic, so one that
  // comes back never returns.
  bool came_back() {
    if (deadline_ && (root_tick_ & 1023) == 1023) deadline_->throw_if_expired();
    if (forced_ && outcome_ < forced_->size())
      return false;  // the forced outcomes make it no function of its configuration
    if (saved_ && saved_->value == value_ && saved_->known == known_ && saved_->mem == mem_) return true;
    if (++since_saved_ == saved_every_) {  // a copy only here, at powers of two
      saved_ = Configuration{value_, known_, mem_};
      saved_every_ *= 2;
      since_saved_ = 0;
    }
    return false;
  }

  // TreeNode::executeTick(), with DecoratorNode's reset of a child that finished.
  TickStatus execute(NodeId id) {
    const std::size_t at = trace_ ? trace_->size() : 0;
    if (trace_) {
      trace_->push_back({id, TickStatus::running, root_tick_, retry_, std::nullopt});
      false_literal_.reset();
    }
    const Node& n = m_.nodes[id];
    const TickStatus s = tick_node(id, n);
    if (is_decorator(n.type)) {
      Memory& child = mem_[n.children[0]];
      if (child.status == TickStatus::success || child.status == TickStatus::failure) child.status = TickStatus::idle;
    }
    mem_[id].status = s;
    if (trace_) {
      (*trace_)[at].status = s;
      if (s == TickStatus::failure && (n.type == NodeType::action || n.type == NodeType::condition))
        (*trace_)[at].false_literal = false_literal_;
      (*trace_)[at].chosen_failure = std::exchange(chosen_failure_, false);
    }
    return s;
  }

  TickStatus tick_node(NodeId id, const Node& n) {
    switch (n.type) {
      case NodeType::action: {
        const Action& a = m_.actions[n.action];
        for (Lit l : a.pre)
          if (!holds(l)) return TickStatus::failure;  // the first literal that fails is all the run reads
        if (a.may_fail && fails_now()) {
          for (Lit l : a.post_fail) write(l);
          chosen_failure_ = true;
          return TickStatus::failure;
        }
        for (Lit l : a.post) write(l);
        return TickStatus::success;
      }
      case NodeType::condition: return status_of(holds(n.lit));
      case NodeType::always_success: return TickStatus::success;
      case NodeType::always_failure: return TickStatus::failure;
      case NodeType::sequence: return tick_chain(id, n, true);
      case NodeType::fallback: return tick_chain(id, n, false);
      case NodeType::sequence_with_memory: return tick_with_memory(id, n);
      case NodeType::reactive_sequence: return tick_reactive(n, true);
      case NodeType::reactive_fallback: return tick_reactive(n, false);
      case NodeType::parallel: return tick_parallel(id, n);
      case NodeType::parallel_all: return tick_parallel_all(id, n);
      case NodeType::if_then_else: return tick_if_then_else(id, n);
      case NodeType::while_do_else: return tick_while_do_else(n);
      case NodeType::inverter:
      case NodeType::force_success:
      case NodeType::force_failure: return tick_decorator(n);
      case NodeType::repeat: return tick_loop(id, n, true);
      case NodeType::retry: return tick_loop(id, n, false);
      case NodeType::recovery: return tick_recovery(id, n);
      case NodeType::pipeline_sequence: return tick_pipeline(id, n);
      case NodeType::round_robin: return tick_round_robin(id, n);
    }
    return TickStatus::failure;
  }

  // Sequence (`all`) and Fallback: resume at `at`; the first Failure (Success) ends it.
  TickStatus tick_chain(NodeId id, const Node& n, bool all) {
    Memory& me = mem_[id];
    while (me.at < n.children.size()) {
      const TickStatus s = execute(n.children[me.at]);
      if (s == TickStatus::running) return s;
      if ((s == TickStatus::success) != all) {
        reset_children(n);
        me.at = 0;
        return s;
      }
      ++me.at;
    }
    reset_children(n);
    me.at = 0;
    return status_of(all);
  }

  // SequenceWithMemory: a Failure leaves `at` where it is; a child that succeeded from IDLE
  // pauses it (RUNNING) when more children follow.
  TickStatus tick_with_memory(NodeId id, const Node& n) {
    Memory& me = mem_[id];
    while (me.at < n.children.size()) {
      const NodeId child = n.children[me.at];
      const TickStatus before = mem_[child].status;
      const TickStatus s = execute(child);
      if (s == TickStatus::running) return s;
      if (s == TickStatus::failure) {
        for (std::size_t i = me.at; i < n.children.size(); ++i) reset(n.children[i]);
        return s;
      }
      ++me.at;
      if (pauses_ && before == TickStatus::idle && me.at < n.children.size()) return TickStatus::running;
    }
    reset_children(n);
    me.at = 0;
    return TickStatus::success;
  }

  // ReactiveSequence (`all`) and ReactiveFallback: every child from the first at each tick;
  // a RUNNING child halts all the others.
  TickStatus tick_reactive(const Node& n, bool all) {
    for (std::size_t i = 0; i < n.children.size(); ++i) {
      const TickStatus s = execute(n.children[i]);
      if (s == TickStatus::running) {
        for (std::size_t j = 0; j < n.children.size(); ++j)
          if (j != i) reset(n.children[j]);
        return s;
      }
      if ((s == TickStatus::success) != all) {
        reset_children(n);
        return s;
      }
    }
    reset_children(n);
    return status_of(all);
  }

  // Parallel: the children not done, in order, the thresholds checked after each.
  TickStatus tick_parallel(NodeId id, const Node& n) {
    Memory& me = mem_[id];
    const std::uint32_t need = success_threshold(n), fail = failure_threshold(n);
    for (NodeId c : n.children) {
      if (!mem_[c].done) {
        const TickStatus s = execute(c);
        if (s != TickStatus::running) {
          mem_[c].done = true;
          ++(s == TickStatus::success ? me.successes : me.failures);
        }
      }
      if (me.successes >= need || me.failures >= fail) {
        const bool won = me.successes >= need;
        clear(id, n);
        reset_children(n);
        return status_of(won);
      }
    }
    return TickStatus::running;
  }

  // ParallelAll: every child not done; once all are, Success iff fewer than max_failures failed.
  TickStatus tick_parallel_all(NodeId id, const Node& n) {
    Memory& me = mem_[id];
    std::size_t done = 0;
    for (NodeId c : n.children) {
      if (!mem_[c].done) {
        const TickStatus s = execute(c);
        if (s != TickStatus::running) mem_[c].done = true;
        if (s == TickStatus::failure) ++me.failures;
      }
      done += mem_[c].done ? 1 : 0;
    }
    if (done < n.children.size()) return TickStatus::running;
    reset_children(n);
    const bool won = me.failures < max_failures(n);
    clear(id, n);
    return status_of(won);
  }

  TickStatus tick_if_then_else(NodeId id, const Node& n) {
    Memory& me = mem_[id];
    if (me.at == 0) {
      const TickStatus s = execute(n.children[0]);
      if (s == TickStatus::running) return s;
      if (s == TickStatus::success)
        me.at = 1;
      else if (n.children.size() == 3)
        me.at = 2;
      else
        return s;  // as IfThenElseNode: the condition keeps its status
    }
    const TickStatus s = execute(n.children[me.at]);
    if (s == TickStatus::running) return s;
    reset_children(n);
    me.at = 0;
    return s;
  }

  TickStatus tick_while_do_else(const Node& n) {
    const TickStatus condition = execute(n.children[0]);
    if (condition == TickStatus::running) return condition;
    TickStatus s = TickStatus::failure;
    if (condition == TickStatus::success) {
      if (n.children.size() == 3) reset(n.children[2]);
      s = execute(n.children[1]);
    } else if (n.children.size() == 3) {
      reset(n.children[1]);
      s = execute(n.children[2]);
    }
    if (s == TickStatus::running) return s;
    reset_children(n);
    return s;
  }

  // Inverter, ForceSuccess, ForceFailure.
  TickStatus tick_decorator(const Node& n) {
    const TickStatus s = execute(n.children[0]);
    if (s == TickStatus::running) return s;
    reset(n.children[0]);
    if (n.type == NodeType::inverter) return status_of(s == TickStatus::failure);
    return status_of(n.type == NodeType::force_success);
  }

  // Repeat (`on_success`: goes on while the child succeeds) and RetryUntilSuccessful.
  TickStatus tick_loop(NodeId id, const Node& n, bool on_success) {
    Memory& me = mem_[id];
    const NodeId child = n.children[0];
    while (me.at < n.count) {
      const TickStatus before = mem_[child].status;
      const TickStatus s = execute(child);
      if (s == TickStatus::running) return s;
      reset(child);
      if ((s == TickStatus::success) != on_success) {
        me.at = 0;
        return s;
      }
      ++me.at;
      if (pauses_ && before == TickStatus::idle && me.at < n.count) return TickStatus::running;
    }
    me.at = 0;
    return status_of(on_success);
  }

  // Nav2's RecoveryNode: child 0; on its Failure, while retries are left, child 1, and on that
  // one's Success child 0 again. `at` is the child whose turn it is, `successes` the retries
  // made; the children are only reset between turns, so a child with memory resumes.
  TickStatus tick_recovery(NodeId id, const Node& n) {
    Memory& me = mem_[id];
    const std::uint32_t outer = retry_;
    for (;;) {
      retry_ = me.successes + me.at;
      const TickStatus s = execute(n.children[me.at]);
      retry_ = outer;
      if (s == TickStatus::running) return s;
      const bool retry = me.at == 0 ? s == TickStatus::failure && me.successes < n.count : s == TickStatus::success;
      if (!retry) {
        forget(id, n);
        return s;
      }
      reset(n.children[me.at]);
      me.successes += me.at;
      me.at = 1 - me.at;
    }
  }

  // Nav2's PipelineSequence: every child from the first at each tick, going past a RUNNING one
  // before `at`, the furthest child that returned RUNNING.
  TickStatus tick_pipeline(NodeId id, const Node& n) {
    Memory& me = mem_[id];
    for (std::uint32_t i = 0; i < n.children.size(); ++i) {
      const TickStatus s = execute(n.children[i]);
      if (s == TickStatus::failure) {
        forget(id, n);
        return s;
      }
      if (s == TickStatus::running && i >= me.at) {
        me.at = i;
        return s;
      }
    }
    forget(id, n);
    return TickStatus::success;
  }

  // Nav2's RoundRobin: from `at`, the child after the last one that finished, Success at the
  // first Success (keeping `at`), Failure once every child failed since (`failures`) or, without
  // wrap_around, once the last child finished, whatever it returned.
  TickStatus tick_round_robin(NodeId id, const Node& n) {
    Memory& me = mem_[id];
    const auto k = static_cast<std::uint32_t>(n.children.size());
    while (me.failures < k) {
      const TickStatus s = execute(n.children[me.at]);
      if (s == TickStatus::running) return s;
      if (++me.at == k && !n.wrap_around) break;
      me.at %= k;
      if (s == TickStatus::success) {
        me.failures = 0;
        reset_children(n);
        return s;
      }
      ++me.failures;
    }
    forget(id, n);
    return TickStatus::failure;
  }

  // The halt() a Nav2 node calls on itself when it finishes: its children reset, its memory gone.
  void forget(NodeId id, const Node& n) {
    reset_children(n);
    forget_memory(id);
  }
  // Its index and tallies, keeping its status and `done`.
  void forget_memory(NodeId id) { mem_[id] = {mem_[id].status, mem_[id].done}; }

  // A parallel's or parallel_all's tallies and its children's `done`.
  void clear(NodeId id, const Node& n) {
    mem_[id].successes = mem_[id].failures = 0;
    for (NodeId c : n.children) mem_[c].done = false;
  }

  // ControlNode::haltChild(): halt the child if RUNNING, then its status is IDLE.
  void reset(NodeId id) {
    if (mem_[id].status == TickStatus::running) halt(id);
    mem_[id].status = TickStatus::idle;
  }
  void reset_children(const Node& n) {
    for (NodeId c : n.children) reset(c);
  }

  // haltNode(): what each node's halt() forgets (sequence_with_memory keeps its index), then
  // its children halted and its status IDLE.
  void halt(NodeId id) {
    const Node& n = m_.nodes[id];
    switch (n.type) {
      case NodeType::sequence:
      case NodeType::fallback:
      case NodeType::if_then_else:
      case NodeType::repeat:
      case NodeType::retry: mem_[id].at = 0; break;
      case NodeType::recovery:
      case NodeType::pipeline_sequence:
      case NodeType::round_robin: forget_memory(id); break;
      case NodeType::parallel:
      case NodeType::parallel_all: clear(id, n); break;
      default: break;
    }
    reset_children(n);
    mem_[id].status = TickStatus::idle;
  }

  const Model& m_;
  const bool pauses_;  // btcpp_version 4: repeat, retry and sequence_with_memory pause
  std::vector<bool> value_, fixed_, known_;
  std::vector<Memory> mem_;
  std::vector<TickStep>* trace_;
  const Deadline* deadline_;
  std::uint32_t root_tick_ = 0;
  std::uint32_t retry_ = 0;  // the retry of the recovery whose child is being ticked (TickStep::retry)
  std::optional<Configuration> saved_;
  std::uint64_t saved_every_ = 1, since_saved_ = 0;
  std::optional<Lit> false_literal_;           // the last literal read that was false
  const std::vector<bool>* forced_ = nullptr;  // choose_outcomes(); null: nominal outcomes
  std::uint32_t most_failures_ = 0, failures_ = 0;
  std::size_t outcome_ = 0;      // the ticks of may_fail actions whose pre held, while failures were left
  bool chosen_failure_ = false;  // the action just ticked failed by its outcome
  std::vector<CondId> decided_;
  Cube read_;
};

}  // namespace

std::uint32_t success_threshold(const Node& p) {
  return p.success_threshold ? p.success_threshold : static_cast<std::uint32_t>(p.children.size());
}

std::uint32_t failure_threshold(const Node& p) {
  const auto k = static_cast<std::uint32_t>(p.children.size());
  const std::uint32_t out_of_reach = k - success_threshold(p) + 1;
  return p.failure_threshold ? std::min(p.failure_threshold, out_of_reach) : out_of_reach;
}

std::vector<std::uint32_t> tick_lengths(const Model& m) {
  std::vector<std::uint32_t> len(m.nodes.size(), 1);
  for (std::size_t i = m.nodes.size(); i-- > 0;) {  // children have larger ids: seen first
    const Node& n = m.nodes[i];
    if (n.type == NodeType::action || n.type == NodeType::condition || n.children.empty()) continue;
    std::uint64_t sum = 0;
    for (NodeId c : n.children) sum += len[c];
    const bool counted = n.type == NodeType::repeat || n.type == NodeType::retry;
    std::uint64_t times = counted ? std::max<std::uint32_t>(n.count, 1) : 1, once = 0;
    if (n.type == NodeType::recovery) {  // its first child once more than its second
      times = n.count;
      once = len[n.children[0]];
    }
    len[i] = saturated(saturated(sum) * times + once);  // below 2^64: (2^32 - 1)^2 + 2^32 - 1
  }
  return len;
}

bool one_tick_exact(const Model& m) {
  const bool pauses = m.btcpp_version >= 4;
  auto loops = [](const Node& n) {
    return ((n.type == NodeType::repeat || n.type == NodeType::retry) && n.count >= 2) ||
           (n.type == NodeType::recovery && n.count >= 1);
  };
  auto sensitive = [](NodeType t) {
    return t == NodeType::parallel || t == NodeType::parallel_all || t == NodeType::reactive_sequence ||
           t == NodeType::reactive_fallback || t == NodeType::while_do_else || t == NodeType::pipeline_sequence;
  };
  // Parents first: under[id] says a sensitive node is above id, looped[id] a loop.
  std::vector<std::uint8_t> under(m.nodes.size(), 0), looped(m.nodes.size(), 0);
  for (std::size_t id = 0; id < m.nodes.size(); ++id) {
    const Node& n = m.nodes[id];
    const bool memory =
        n.children.size() >= 2 && (n.type == NodeType::sequence_with_memory || n.type == NodeType::round_robin);
    const bool pausing = (n.type == NodeType::sequence_with_memory && n.children.size() >= 2) ||
                         ((n.type == NodeType::repeat || n.type == NodeType::retry) && n.count >= 2);
    if (looped[id] && memory) return false;
    if (pauses && under[id] && pausing) return false;
    for (NodeId c : n.children) {
      under[c] = under[id] || sensitive(n.type);
      looped[c] = looped[id] || loops(n);
    }
  }
  return true;
}

namespace {

// one_tick_form()'s rewriting, parents first with an explicit stack (no recursion): each task
// makes one node of the new model, in pre-order, and pushes the tasks of its children.
class OneTickForm {
 public:
  explicit OneTickForm(const Model& m) : m_(m) {
    out_ = m;
    out_.nodes.clear();
  }

  std::optional<Model> run() {
    todo_.push_back({Task::node, 0, 0, kNone});
    while (!todo_.empty()) {
      const Task t = todo_.back();
      todo_.pop_back();
      if (out_.nodes.size() >= kMostOneTickNodes) return std::nullopt;
      make(t);
    }
    return std::move(out_);
  }

 private:
  static constexpr NodeId kNone = ~NodeId(0);
  // node: a copy of `of`; level: recovery `of` with `left` retries; retry: its second child,
  // then the level below; last: ForceFailure over round_robin's last child `of`.
  struct Task {
    enum Kind : std::uint8_t { node, level, retry, last } kind;
    NodeId of;
    std::uint32_t left;
    NodeId parent;
  };

  NodeId add(NodeType type, NodeId parent) {
    Node n;
    n.type = type;
    return add(std::move(n), parent);
  }
  NodeId add(Node n, NodeId parent) {
    const auto id = static_cast<NodeId>(out_.nodes.size());
    n.children.clear();
    out_.nodes.push_back(std::move(n));
    if (parent != kNone) out_.nodes[parent].children.push_back(id);
    return id;
  }
  // The tasks of `kids`, pushed so that the first is made first.
  void then(std::initializer_list<Task> kids) { todo_.insert(todo_.end(), std::rbegin(kids), std::rend(kids)); }

  void make(const Task& t) {
    const Node& n = m_.nodes[t.of];
    if (t.kind == Task::last) {
      then({{Task::node, t.of, 0, add(NodeType::force_failure, t.parent)}});
    } else if (t.kind == Task::retry) {
      const NodeId seq = add(NodeType::sequence, t.parent);
      then({{Task::node, n.children[1], 0, seq}, {Task::level, t.of, t.left - 1, seq}});
    } else if (n.type == NodeType::recovery && (t.kind == Task::node ? n.count : t.left) == 0) {
      then({{Task::node, n.children[0], 0, t.parent}});
    } else if (n.type == NodeType::recovery) {
      const NodeId fb = add(NodeType::fallback, t.parent);
      then({{Task::node, n.children[0], 0, fb}, {Task::retry, t.of, t.kind == Task::node ? n.count : t.left, fb}});
    } else {
      Node copy = n;
      if (n.type == NodeType::round_robin) copy.type = NodeType::fallback;
      const NodeId id = add(std::move(copy), t.parent);
      const std::size_t k = n.children.size();
      for (std::size_t i = k; i-- > 0;) {
        const bool last = i + 1 == k && n.type == NodeType::round_robin && !n.wrap_around;
        todo_.push_back({last ? Task::last : Task::node, n.children[i], 0, id});
      }
    }
  }

  const Model& m_;
  Model out_;
  std::vector<Task> todo_;
};

}  // namespace

bool has_one_tick_form(const Model& m) {
  return std::any_of(m.nodes.begin(), m.nodes.end(),
                     [](const Node& n) { return n.type == NodeType::recovery || n.type == NodeType::round_robin; });
}

std::optional<Model> one_tick_form(const Model& m) { return OneTickForm(m).run(); }

std::uint32_t horizon_of(const Model& m, Semantics semantics) {
  if (m.nodes.empty()) return 0;
  switch (semantics) {
    case Semantics::plans: return node_lengths(m)[0];
    case Semantics::execution: return tick_lengths(m)[0];
    case Semantics::compare: return std::max(node_lengths(m)[0], tick_lengths(m)[0]);
  }
  return 0;
}

TickRun tick_from(const Model& m, const std::vector<bool>& initial) {
  Machine t(m, initial, std::vector<bool>(initial.size(), true));
  TickRun run;
  run.ending = t.run();
  run.success = run.ending == Ending::success && !t.false_goal();
  run.root_ticks = t.root_ticks();
  run.read = t.take_read();
  run.final_state = t.take_state();
  return run;
}

namespace {

// A Machine whose conditions of `states` are fixed to their values, the others decided where read.
Machine machine_on(const Model& m, const Cube& states, std::vector<TickStep>* trace, const Deadline& deadline) {
  std::vector<bool> value(m.conditions.size(), false), fixed(m.conditions.size(), false);
  for (Lit l : states) {
    value[l.cond] = l.positive;
    fixed[l.cond] = true;
  }
  return Machine(m, std::move(value), std::move(fixed), trace, &deadline);
}

// How the run ended, with the goal read at its end when the root succeeded.
void ended(Machine& t, Ending ending, TracedRun& run) {
  run.success = ending == Ending::success;
  run.never_returns = ending == Ending::never;
  if (run.success) run.false_goal = t.false_goal();
  run.success = run.success && !run.false_goal;
}

}  // namespace

namespace {

// A run took `true` for each condition it decided and Success for each outcome; the states
// with `false` at decision k, or the outcomes with Failure there (and the earlier decisions as
// taken), are runs of their own: a Split, made into a cube and outcomes only when its turn
// comes, since a visit that stops early never needs most of them (making them all at once cost
// a copy of the run's cube per decision).
struct Decisions {
  Cube states;
  std::vector<bool> forced;
  std::vector<CondId> decided;
};
struct Split {
  std::size_t of, k;
};

// The states and forced outcomes of split k of `d`.
void split_of(const Decisions& d, std::size_t k, Cube& states, std::vector<bool>& forced) {
  states = d.states;
  forced = d.forced;
  for (std::size_t i = 0; i <= k; ++i) {
    const bool taken = i < k;
    if (d.decided[i] == Machine::kOutcome)
      forced.push_back(!taken);
    else
      states.push_back({d.decided[i], taken});
  }
  std::sort(states.begin(), states.end());
}

}  // namespace

void for_each_run(const Model& m, const Cube& cube, const Deadline& deadline,
                  const std::function<bool(TracedRun&&)>& visit, bool traced, OutcomeChoice outcomes) {
  std::vector<Decisions> runs;
  std::vector<Split> pending;
  Cube states = cube;
  std::vector<bool> forced;
  for (bool first = true; first || !pending.empty(); first = false) {
    deadline.throw_if_expired();
    if (!first) {
      const Split split = pending.back();
      pending.pop_back();
      split_of(runs[split.of], split.k, states, forced);
      if (split.k == 0) runs[split.of] = {};  // its last split
    }
    TracedRun run;
    Machine t = machine_on(m, states, traced ? &run.trace : nullptr, deadline);
    if (outcomes.on) t.choose_outcomes(&forced, outcomes.most_failures);
    ended(t, t.run(), run);
    run.failures = t.failures();
    const std::vector<CondId>& decided = t.decided();
    if (!decided.empty()) {
      for (std::size_t k = 0; k < decided.size(); ++k) pending.push_back({runs.size(), k});
      runs.push_back({states, forced, decided});
      for (CondId c : decided)
        if (c != Machine::kOutcome) states.push_back({c, true});
      std::sort(states.begin(), states.end());
    }
    run.states = std::move(states);
    if (!visit(std::move(run))) return;
  }
}

}  // namespace cbt
