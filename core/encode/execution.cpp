// The execution semantics (core/semantics/tick.hpp) as a circuit over the time-0 conditions. The state
// is threaded through the tick as one term per condition; a node is encoded under `active`,
// the term saying it is ticked at all, and gives its success term (its result were it
// ticked). An action's write is c' = c | (active & ok) for a positive literal, c & !(active &
// ok) for a negative one, so a node that is not ticked changes nothing and no control node
// needs to restore a state. Every compound term gets a variable of its own defined by an
// equality, so the circuit stays linear in the ticks (repeat and retry unroll their count).
// The tick is deterministic: for each initial state the definitions have exactly one model,
// and R_exec is the projection of (definitions & target) onto the time-0 conditions. With
// Model::choices each tick of a may_fail action reads a choice variable of its own: it fails
// when active, its pre holds, the choice says so and the failure counter (conditions too,
// false at the start) is not full; then post_fail is written, and the counter's first false
// condition set. The projection is then the possible outcomes' R (core/semantics/outcome_form.hpp).
#include "core/encode/execution.hpp"

#include <algorithm>
#include <cstdint>
#include <string>
#include <unordered_map>

#include "core/core.hpp"
#include "core/semantics/tick.hpp"

namespace cbt {
namespace {

class TickCircuit {
 public:
  TickCircuit(z3::context& ctx, const Model& m, ExecutionEncoding& out) : ctx_(ctx), m_(m), out_(out) {
    for (CondId c = 0; c < m.conditions.size(); ++c) {
      z3::expr v = ctx.bool_const(("c:" + m.conditions[c] + "@0").c_str());
      out_.initial.push_back(v);
      state_.push_back(v);
    }
    for (CondId c : m.failure_counter) state_[c] = ctx.bool_val(false);
  }

  z3::expr holds(Lit l) const { return l.positive ? state_[l.cond] : !state_[l.cond]; }

  // A variable standing for `term`, unless the term is a constant or a literal already.
  z3::expr define(const z3::expr& term) {
    const z3::expr core = term.is_app() && term.decl().decl_kind() == Z3_OP_NOT ? term.arg(0) : term;
    if (core.is_const()) return term;
    z3::expr v = ctx_.bool_const(("d" + std::to_string(out_.defined.size())).c_str());
    out_.defined.push_back(v);
    out_.definitions.push_back(v == term);
    return v;
  }

  // a & b, without the constant true a root's guard starts as.
  static z3::expr both(const z3::expr& a, const z3::expr& b) {
    if (a.is_true()) return b;
    if (b.is_true()) return a;
    return a && b;
  }

  z3::expr tick(NodeId id, const z3::expr& active) {
    z3::expr result = tick_node(id, active);
    if (!out_.ticks.empty()) out_.ticks[id].push_back({active, result});
    return result;
  }

  z3::expr final_holds(const std::vector<Lit>& goal) const {
    z3::expr_vector lits(ctx_);
    for (Lit l : goal) lits.push_back(holds(l));
    return conjunction(ctx_, lits);
  }

 private:
  z3::expr tick_node(NodeId id, const z3::expr& active) {
    const Node& n = m_.nodes[id];
    switch (base_type(n.type)) {
      case NodeType::action: return tick_action(m_.actions[n.action], active);
      case NodeType::condition: return holds(n.lit);
      case NodeType::sequence: return in_order(n.children, active, true);
      case NodeType::fallback: return in_order(n.children, active, false);
      case NodeType::parallel: return tick_parallel(n, active);
      case NodeType::inverter: return !tick(n.children[0], active);
      case NodeType::force_success: tick(n.children[0], active); return ctx_.bool_val(true);
      case NodeType::force_failure: tick(n.children[0], active); return ctx_.bool_val(false);
      case NodeType::repeat: return in_order(std::vector<NodeId>(n.count, n.children[0]), active, true);
      case NodeType::retry: return in_order(std::vector<NodeId>(n.count, n.children[0]), active, false);
      case NodeType::always_success: return ctx_.bool_val(true);
      case NodeType::always_failure: return ctx_.bool_val(false);
      case NodeType::if_then_else: return tick_if_then_else(n, active);
      case NodeType::parallel_all: return tick_parallel_all(n, active);
      default: break;  // none of the others: base_type() and one_tick_form() leave none
    }
    return ctx_.bool_val(false);
  }

  z3::expr tick_action(const Action& a, const z3::expr& active) {
    z3::expr_vector pre(ctx_);
    for (Lit l : a.pre) pre.push_back(holds(l));
    const z3::expr ok = define(conjunction(ctx_, pre));
    if (m_.choices && a.may_fail) return tick_choice(a, active, ok);
    write(a.post, active, ok);
    return ok;
  }

  // The writes of `lits` where both `active` and `ok` hold.
  void write(const std::vector<Lit>& lits, const z3::expr& active, const z3::expr& ok) {
    if (lits.empty()) return;
    const z3::expr fires = define(both(active, ok));
    for (Lit l : lits) state_[l.cond] = define(l.positive ? state_[l.cond] || fires : state_[l.cond] && !fires);
  }

  // A may_fail action's tick with its outcome chosen: Failure when the choice says so and the
  // counter has room, writing post_fail and counting it; else as under the nominal outcomes.
  z3::expr tick_choice(const Action& a, const z3::expr& active, const z3::expr& ok) {
    z3::expr choice = ctx_.bool_const(("o" + std::to_string(out_.choices.size())).c_str());
    out_.choices.push_back(choice);
    const std::vector<CondId>& counter = m_.failure_counter;
    const z3::expr fails = define(counter.empty() ? choice : choice && !state_[counter.back()]);
    const z3::expr succeeds = define(ok && !fails);
    write(a.post, active, succeeds);
    const z3::expr failed = define(both(active, ok && fails));
    write(a.post_fail, failed, ctx_.bool_val(true));
    for (std::size_t j = counter.size(); j-- > 0;) {
      const z3::expr below = j == 0 ? failed : failed && state_[counter[j - 1]];
      state_[counter[j]] = define(state_[counter[j]] || below);
    }
    return succeeds;
  }

  // A sequence (`all`: the first Failure ends it) or a fallback (the first Success does) of
  // `ticks`, each child ticked while the ones before it left the node undecided.
  z3::expr in_order(const std::vector<NodeId>& ticks, const z3::expr& active, bool all) {
    z3::expr going = active;  // ticked, and every child so far continued the node
    z3::expr_vector results(ctx_);
    for (std::size_t k = 0; k < ticks.size(); ++k) {
      const z3::expr ok = tick(ticks[k], going);
      results.push_back(ok);
      if (k + 1 < ticks.size()) going = define(both(going, all ? ok : !ok));
    }
    return define(all ? conjunction(ctx_, results) : disjunction(ctx_, results));
  }

  // The branch the first child's result picks; Failure when it fails and there is no else.
  z3::expr tick_if_then_else(const Node& n, const z3::expr& active) {
    const z3::expr taken = tick(n.children[0], active);
    const z3::expr then_ok = tick(n.children[1], define(both(active, taken)));
    if (n.children.size() == 2) return define(taken && then_ok);
    const z3::expr else_ok = tick(n.children[2], define(both(active, !taken)));
    return define(z3::ite(taken, then_ok, else_ok));
  }

  // Every child ticked; at_least[i] says that i of them failed (i up to max_failures).
  z3::expr tick_parallel_all(const Node& n, const z3::expr& active) {
    const std::uint32_t most = max_failures(n);
    std::vector<z3::expr> at_least(most + 1, ctx_.bool_val(false));
    at_least[0] = ctx_.bool_val(true);
    for (NodeId c : n.children) {
      const z3::expr lost = define(!tick(c, active));
      for (std::uint32_t i = most; i >= 1; --i) at_least[i] = define(at_least[i] || (lost && at_least[i - 1]));
    }
    return define(!at_least[most]);
  }

  // Unary counters: at_least_s[i] says that i children succeeded before the parallel was
  // decided, at_least_f[i] that i failed.
  z3::expr tick_parallel(const Node& n, const z3::expr& active) {
    const std::uint32_t need = success_threshold(n), fail = failure_threshold(n);
    std::vector<z3::expr> at_least_s(need + 1, ctx_.bool_val(false)), at_least_f(fail + 1, ctx_.bool_val(false));
    at_least_s[0] = at_least_f[0] = ctx_.bool_val(true);
    for (NodeId c : n.children) {
      const z3::expr open = define(!at_least_s[need] && !at_least_f[fail]);
      const z3::expr ok = tick(c, define(both(active, open)));
      const z3::expr won = define(open && ok), lost = define(open && !ok);
      for (std::uint32_t i = need; i >= 1; --i) at_least_s[i] = define(at_least_s[i] || (won && at_least_s[i - 1]));
      for (std::uint32_t i = fail; i >= 1; --i) at_least_f[i] = define(at_least_f[i] || (lost && at_least_f[i - 1]));
    }
    return at_least_s[need];
  }

  z3::context& ctx_;
  const Model& m_;
  ExecutionEncoding& out_;
  std::vector<z3::expr> state_;
};

// A term and the depth of its operators (0 for a variable or a constant).
struct Inlined {
  z3::expr term;
  unsigned depth;
};

// `term` with each variable of `terms` (by AST id) replaced by its term. A definition's term
// reads earlier variables directly, so the recursion is as deep as one definition's term.
Inlined substituted(const z3::expr& term, const std::unordered_map<unsigned, Inlined>& terms) {
  if (term.is_const()) {
    const auto it = terms.find(term.id());
    return it == terms.end() ? Inlined{term, 0} : it->second;
  }
  if (!term.is_app() || term.num_args() == 0) return {term, 0};
  z3::expr_vector args(term.ctx());
  unsigned depth = 0;
  for (unsigned i = 0; i < term.num_args(); ++i) {
    Inlined arg = substituted(term.arg(i), terms);
    depth = std::max(depth, arg.depth);
    args.push_back(arg.term);
  }
  return {term.decl()(args), depth + 1};
}

std::uint64_t add(std::uint64_t a, std::uint64_t b) { return a > UINT64_MAX - b ? UINT64_MAX : a + b; }
std::uint64_t times(std::uint64_t a, std::uint64_t b) { return b != 0 && a > UINT64_MAX / b ? UINT64_MAX : a * b; }

}  // namespace

// Per node, the definitions TickCircuit makes, with room: an action's ok, fires and one per write
// (each up to |pre| + 2 literals); per child of a control node a guard and a result; per child of
// a parallel its counters; repeat and retry their child's cost `count` times.
std::uint64_t execution_size_estimate(const Model& m) {
  std::vector<std::uint64_t> size(m.nodes.size(), 0);
  for (std::size_t i = m.nodes.size(); i-- > 0;) {
    const Node& n = m.nodes[i];
    std::uint64_t sum = 0;
    for (NodeId c : n.children) sum = add(sum, add(size[c], 8));
    switch (base_type(n.type)) {
      case NodeType::action: {
        const Action& a = m.actions[n.action];
        size[i] = 4 + a.pre.size() + 4 * (a.post.size() + a.post_fail.size());
        if (m.choices && a.may_fail) size[i] += 12 + 4 * m.failure_counter.size();
        break;
      }
      case NodeType::condition: size[i] = 1; break;
      case NodeType::parallel: {
        const std::uint64_t counters = std::uint64_t(success_threshold(n)) + failure_threshold(n) + 4;
        size[i] = add(sum, times(n.children.size(), times(counters, 4)));
        break;
      }
      case NodeType::parallel_all: size[i] = add(sum, times(n.children.size(), times(max_failures(n) + 2, 4))); break;
      case NodeType::repeat:
      case NodeType::retry: size[i] = times(sum, std::max<std::uint32_t>(n.count, 1)); break;
      default: size[i] = sum;
    }
  }
  return add(m.nodes.empty() ? 0 : size[0], 2 * m.conditions.size() + m.goal.size());
}

InlinedCircuit inlined(const ExecutionEncoding& e) {
  InlinedCircuit out{z3::expr_vector(e.target.ctx()), e.target};
  std::unordered_map<unsigned, Inlined> terms;
  for (unsigned i = 0; i < e.definitions.size(); ++i) {
    const z3::expr definition = e.definitions[static_cast<int>(i)];
    Inlined term = substituted(definition.arg(1), terms);
    if (term.depth <= kInlineDepth)
      terms.emplace(definition.arg(0).id(), std::move(term));
    else
      out.definitions.push_back(definition.arg(0) == term.term);
  }
  out.target = substituted(e.target, terms).term;
  return out;
}

ExecutionEncoding encode_execution(z3::context& ctx, const Model& model, bool record_ticks) {
  if (const std::uint64_t size = execution_size_estimate(model); size > kMaxPaperSize)
    throw TooLargeError("the tree's tick would be a circuit of about " + std::to_string(size) + " terms, more than " +
                        std::to_string(kMaxPaperSize) + " (the limit)");
  ExecutionEncoding e{z3::expr_vector(ctx), z3::expr_vector(ctx),
                      z3::expr_vector(ctx), ctx.bool_val(false),
                      z3::expr_vector(ctx), {},
                      ctx.bool_val(false),  {}};
  if (record_ticks) e.ticks.resize(model.nodes.size());
  TickCircuit circuit(ctx, model, e);
  const z3::expr ok = circuit.tick(0, ctx.bool_val(true));
  e.target = TickCircuit::both(ok, circuit.final_holds(model.goal));
  if (record_ticks) {
    e.root = ok;
    for (Lit l : model.goal) e.final_goal.push_back(circuit.final_holds({l}));
  }
  return e;
}

}  // namespace cbt
