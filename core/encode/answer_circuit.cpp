#include "core/encode/answer_circuit.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>

namespace cbt {
namespace {

using NodeOp = Circuit::Op;

// A value while the circuit is built: a constant, or a node of the circuit being built.
constexpr std::int64_t kValueFalse = -1, kValueTrue = -2;

class CircuitBuilder {
 public:
  std::int64_t var(CondId c) { return node({NodeOp::var, c, {}}); }

  std::int64_t negation(std::int64_t a) {
    if (a < 0) return a == kValueFalse ? kValueTrue : kValueFalse;
    const Circuit::Node& n = nodes_[static_cast<std::size_t>(a)];
    if (n.op == NodeOp::negation) return n.args[0];
    return node({NodeOp::negation, 0, {static_cast<std::uint32_t>(a)}});
  }

  // A conjunction (`op` conjunction) or a disjunction of `args`: `absorbing` is the constant
  // that decides it (false for a conjunction), the other one drops out.
  std::int64_t junction(NodeOp op, std::vector<std::int64_t> args) {
    const std::int64_t absorbing = op == NodeOp::conjunction ? kValueFalse : kValueTrue;
    std::vector<std::uint32_t> kept;
    for (std::int64_t a : args) {
      if (a == absorbing) return absorbing;
      if (a >= 0) kept.push_back(static_cast<std::uint32_t>(a));
    }
    std::sort(kept.begin(), kept.end());
    kept.erase(std::unique(kept.begin(), kept.end()), kept.end());
    for (std::uint32_t a : kept)
      if (const Circuit::Node& n = nodes_[a];
          n.op == NodeOp::negation && std::binary_search(kept.begin(), kept.end(), n.args[0]))
        return absorbing;  // x and !x
    if (kept.empty()) return absorbing == kValueFalse ? kValueTrue : kValueFalse;
    if (kept.size() == 1) return kept[0];
    return node({op, 0, std::move(kept)});
  }

  std::int64_t ite(std::int64_t c, std::int64_t t, std::int64_t e) {
    if (c < 0) return c == kValueTrue ? t : e;
    if (t == e) return t;
    return junction(NodeOp::disjunction,
                    {junction(NodeOp::conjunction, {c, t}), junction(NodeOp::conjunction, {negation(c), e})});
  }

  // The circuit of `root`: its nodes reachable from it, in their order, the root last.
  Circuit take(std::int64_t root) {
    Circuit out;
    if (root < 0) {
      out.nodes.push_back({root == kValueTrue ? NodeOp::constant_true : NodeOp::constant_false, 0, {}});
      return out;
    }
    std::vector<bool> used(nodes_.size(), false);
    used[static_cast<std::size_t>(root)] = true;
    for (std::size_t i = nodes_.size(); i-- > 0;)
      if (used[i])
        for (std::uint32_t a : nodes_[i].args) used[a] = true;
    std::vector<std::uint32_t> renumbered(nodes_.size());
    for (std::size_t i = 0; i <= static_cast<std::size_t>(root); ++i) {
      if (!used[i]) continue;
      Circuit::Node n = std::move(nodes_[i]);
      for (std::uint32_t& a : n.args) a = renumbered[a];
      renumbered[i] = static_cast<std::uint32_t>(out.nodes.size());
      out.nodes.push_back(std::move(n));
    }
    return out;
  }

 private:
  std::int64_t node(Circuit::Node n) {
    const auto [it, added] = index_.emplace(std::make_tuple(n.op, n.var, n.args), nodes_.size());
    if (added) nodes_.push_back(std::move(n));
    return static_cast<std::int64_t>(it->second);
  }

  std::vector<Circuit::Node> nodes_;
  std::map<std::tuple<NodeOp, CondId, std::vector<std::uint32_t>>, std::size_t> index_;
};

}  // namespace

Circuit answer_circuit(const CircuitGates& gates) {
  using GateOp = CircuitGates::Op;
  if (!gates.choices.empty()) throw std::logic_error("an answer circuit of a circuit with choices");
  // The target's cone: a gate's arguments come before it.
  std::vector<bool> cone(gates.gates.size(), false);
  cone[gates.target] = true;
  for (std::size_t g = gates.target + 1; g-- > 0;)
    if (cone[g])
      for (std::uint32_t k = 0; k < gates.gates[g].count; ++k) cone[gates.arguments(gates.gates[g])[k]] = true;
  std::vector<std::int64_t> condition_of(gates.gates.size(), -1);
  for (CondId c = 0; c < gates.initial.size(); ++c) condition_of[gates.initial[c]] = c;
  CircuitBuilder b;
  std::vector<std::int64_t> value(gates.gates.size(), kValueFalse);
  for (std::size_t g = 0; g <= gates.target; ++g) {
    if (!cone[g]) continue;
    const CircuitGates::Gate& gate = gates.gates[g];
    const std::uint32_t* a = gates.arguments(gate);
    std::vector<std::int64_t> args;
    for (std::uint32_t k = 0; k < gate.count; ++k) args.push_back(value[a[k]]);
    switch (gate.op) {
      case GateOp::input: value[g] = b.var(static_cast<CondId>(condition_of[g])); break;
      case GateOp::constant_false: value[g] = kValueFalse; break;
      case GateOp::constant_true: value[g] = kValueTrue; break;
      case GateOp::negation: value[g] = b.negation(args[0]); break;
      case GateOp::conjunction: value[g] = b.junction(NodeOp::conjunction, std::move(args)); break;
      case GateOp::disjunction: value[g] = b.junction(NodeOp::disjunction, std::move(args)); break;
      case GateOp::ite: value[g] = b.ite(args[0], args[1], args[2]); break;
    }
  }
  return b.take(value[gates.target]);
}

CircuitGates gates_of(const Circuit& circuit, std::size_t conditions) {
  using GateOp = CircuitGates::Op;
  CircuitGates out;
  for (std::size_t c = 0; c < conditions; ++c) out.initial.push_back(out.add(GateOp::input, {}));
  std::vector<std::uint32_t> gate(circuit.nodes.size());
  for (std::size_t i = 0; i < circuit.nodes.size(); ++i) {
    const Circuit::Node& n = circuit.nodes[i];
    std::vector<std::uint32_t> args;
    for (std::uint32_t a : n.args) args.push_back(gate[a]);
    switch (n.op) {
      case NodeOp::var: gate[i] = out.initial[n.var]; break;
      case NodeOp::constant_false: gate[i] = out.add(GateOp::constant_false, {}); break;
      case NodeOp::constant_true: gate[i] = out.add(GateOp::constant_true, {}); break;
      case NodeOp::negation: gate[i] = out.add(GateOp::negation, args); break;
      case NodeOp::conjunction: gate[i] = out.add(GateOp::conjunction, args); break;
      case NodeOp::disjunction: gate[i] = out.add(GateOp::disjunction, args); break;
    }
  }
  out.target = gate.back();
  return out;
}

bool evaluate(const Circuit& circuit, const std::vector<bool>& state) {
  std::vector<bool> v(circuit.nodes.size());
  for (std::size_t i = 0; i < circuit.nodes.size(); ++i) {
    const Circuit::Node& n = circuit.nodes[i];
    switch (n.op) {
      case NodeOp::var: v[i] = state[n.var]; break;
      case NodeOp::constant_false: v[i] = false; break;
      case NodeOp::constant_true: v[i] = true; break;
      case NodeOp::negation: v[i] = !v[n.args[0]]; break;
      case NodeOp::conjunction:
        v[i] = std::all_of(n.args.begin(), n.args.end(), [&](std::uint32_t a) { return v[a]; });
        break;
      case NodeOp::disjunction:
        v[i] = std::any_of(n.args.begin(), n.args.end(), [&](std::uint32_t a) { return v[a]; });
        break;
    }
  }
  return v.back();
}

}  // namespace cbt
