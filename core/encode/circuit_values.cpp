#include "core/encode/circuit_values.hpp"

#include <stdexcept>

namespace cbt {
CircuitGates::CircuitGates(const ExecutionEncoding& e) {
  const auto inputs = [&](const z3::expr_vector& v, std::vector<std::uint32_t>& into) {
    for (unsigned i = 0; i < v.size(); ++i) {
      into.push_back(add(Op::input));
      gate_.emplace(v[static_cast<int>(i)].id(), into.back());
    }
  };
  inputs(e.initial, initial);
  inputs(e.choices, choices);
  // a definition's term reads only inputs and earlier variables
  for (unsigned i = 0; i < e.definitions.size(); ++i) {
    const z3::expr d = e.definitions[static_cast<int>(i)];
    gate_.emplace(d.arg(0).id(), gate_of(d.arg(1)));
  }
  target = gate_of(e.target);
}

std::uint32_t CircuitGates::add(Op op, const std::vector<std::uint32_t>& arguments) {
  gates.push_back({op, static_cast<std::uint32_t>(args.size()), static_cast<std::uint32_t>(arguments.size())});
  args.insert(args.end(), arguments.begin(), arguments.end());
  return static_cast<std::uint32_t>(gates.size() - 1);
}

std::uint32_t CircuitGates::gate_of(const z3::expr& term) {
  if (const auto it = gate_.find(term.id()); it != gate_.end()) return it->second;
  std::vector<std::uint32_t> arguments;
  for (unsigned i = 0; i < term.num_args(); ++i) arguments.push_back(gate_of(term.arg(i)));
  Op op = Op::input;
  switch (term.decl().decl_kind()) {
    case Z3_OP_TRUE: op = Op::constant_true; break;
    case Z3_OP_FALSE: op = Op::constant_false; break;
    case Z3_OP_NOT: op = Op::negation; break;
    case Z3_OP_AND: op = Op::conjunction; break;
    case Z3_OP_OR: op = Op::disjunction; break;
    case Z3_OP_ITE: op = Op::ite; break;
    default: throw std::logic_error("an operator the execution circuit does not build: " + term.to_string());
  }
  const std::uint32_t g = add(op, arguments);
  gate_.emplace(term.id(), g);
  return g;
}

Lanes CircuitValues::target(const std::vector<Lanes>& state, const std::vector<bool>& choices) {
  using Op = CircuitGates::Op;
  const CircuitGates& c = circuit_;
  for (std::size_t k = 0; k < c.initial.size(); ++k) values_[c.initial[k]] = state[k];
  for (std::size_t o = 0; o < c.choices.size(); ++o)
    values_[c.choices[o]] = choices[o] ? Lanes{~std::uint64_t(0), 0} : Lanes{0, ~std::uint64_t(0)};
  for (std::size_t g = 0; g < c.gates.size(); ++g) {
    const CircuitGates::Gate& gate = c.gates[g];
    const std::uint32_t* a = c.arguments(gate);
    Lanes& v = values_[g];
    switch (gate.op) {
      case Op::input: break;
      case Op::constant_false: v = {0, ~std::uint64_t(0)}; break;
      case Op::constant_true: v = {~std::uint64_t(0), 0}; break;
      case Op::negation: v = {values_[a[0]].zero, values_[a[0]].one}; break;
      case Op::conjunction:
        v = {~std::uint64_t(0), 0};
        for (std::uint32_t k = 0; k < gate.count; ++k) v = {v.one & values_[a[k]].one, v.zero | values_[a[k]].zero};
        break;
      case Op::disjunction:
        v = {0, ~std::uint64_t(0)};
        for (std::uint32_t k = 0; k < gate.count; ++k) v = {v.one | values_[a[k]].one, v.zero & values_[a[k]].zero};
        break;
      case Op::ite: {
        const Lanes i = values_[a[0]], t = values_[a[1]], f = values_[a[2]];
        v = {(i.one & t.one) | (i.zero & f.one) | (t.one & f.one),
             (i.one & t.zero) | (i.zero & f.zero) | (t.zero & f.zero)};
        break;
      }
    }
  }
  return values_[c.target];
}

}  // namespace cbt
