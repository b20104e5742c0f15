#include "core/encode/circuit_values.hpp"

#include <stdexcept>

namespace cbt {
CircuitValues::CircuitValues(const ExecutionEncoding& e) {
  const auto inputs = [&](const z3::expr_vector& v, std::vector<std::uint32_t>& into) {
    for (unsigned i = 0; i < v.size(); ++i) {
      into.push_back(add(Op::input));
      gate_.emplace(v[static_cast<int>(i)].id(), into.back());
    }
  };
  inputs(e.initial, initial_);
  inputs(e.choices, choices_);
  // a definition's term reads only inputs and earlier variables
  for (unsigned i = 0; i < e.definitions.size(); ++i) {
    const z3::expr d = e.definitions[static_cast<int>(i)];
    gate_.emplace(d.arg(0).id(), gate_of(d.arg(1)));
  }
  target_ = gate_of(e.target);
  values_.resize(gates_.size());
}

std::uint32_t CircuitValues::add(Op op, const std::vector<std::uint32_t>& args) {
  gates_.push_back({op, static_cast<std::uint32_t>(args_.size()), static_cast<std::uint32_t>(args.size())});
  args_.insert(args_.end(), args.begin(), args.end());
  return static_cast<std::uint32_t>(gates_.size() - 1);
}

std::uint32_t CircuitValues::gate_of(const z3::expr& term) {
  if (const auto it = gate_.find(term.id()); it != gate_.end()) return it->second;
  std::vector<std::uint32_t> args;
  for (unsigned i = 0; i < term.num_args(); ++i) args.push_back(gate_of(term.arg(i)));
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
  const std::uint32_t g = add(op, args);
  gate_.emplace(term.id(), g);
  return g;
}

Lanes CircuitValues::target(const std::vector<Lanes>& state, const std::vector<bool>& choices) {
  for (std::size_t c = 0; c < initial_.size(); ++c) values_[initial_[c]] = state[c];
  for (std::size_t o = 0; o < choices_.size(); ++o)
    values_[choices_[o]] = choices[o] ? Lanes{~std::uint64_t(0), 0} : Lanes{0, ~std::uint64_t(0)};
  for (std::size_t g = 0; g < gates_.size(); ++g) {
    const Gate& gate = gates_[g];
    const std::uint32_t* a = args_.data() + gate.first;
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
        const Lanes c = values_[a[0]], t = values_[a[1]], f = values_[a[2]];
        v = {(c.one & t.one) | (c.zero & f.one) | (t.one & f.one),
             (c.one & t.zero) | (c.zero & f.zero) | (t.zero & f.zero)};
        break;
      }
    }
  }
  return values_[target_];
}

}  // namespace cbt
