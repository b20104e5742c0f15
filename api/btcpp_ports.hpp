// Parametric literals of BehaviorTree.CPP models (docs/btcpp.md, "Parametric models"): a model
// entry's literal may name an instance's port in braces, `post="At_{target}"`, which each
// instance fills with its own value: `<Navigate target="pantry"/>` posts `At_pantry`. A value
// that is a blackboard reference stands for its key (`{goal}` -> `goal`, `{@goal}` -> `goal`,
// `{=}` -> the port's own name), and each character a literal cannot hold becomes `_`.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cbt::api {

// Whether a literal names a port.
bool parametric(std::string_view literal);

// What is wrong with a literal of a model entry, braces included, or nothing.
std::optional<std::string> template_problem(std::string_view literal);

// The value a port's attribute gives a literal: the blackboard key of a reference, or the
// value as written, each character outside [A-Za-z0-9_] replaced by `_`.
std::string port_value(std::string_view attribute, std::string_view port);

// The literals with their ports filled by `value_of(port)` (nullopt: the instance does not set it
// and the model gives no default), the values in the order the literals first name their ports,
// or the first port that has no value.
struct Filled {
  std::vector<std::string> literals;
  std::vector<std::string> values;
  std::string missing;  // non-empty: the port without a value
};
using PortValue = std::function<std::optional<std::string>(const std::string& port)>;
Filled fill(const std::vector<std::string>& literals, const PortValue& value_of);

}  // namespace cbt::api
