#include "api/btcpp_ports.hpp"

#include <algorithm>

#include "api/document_reader.hpp"

namespace cbt::api {
namespace {

bool literal_char(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
}

// The literal with each {port} replaced by what `replace` gives it; false when a brace does
// not close or a port's name is empty.
bool substitute(std::string_view literal, const std::function<bool(const std::string&, std::string&)>& replace,
                std::string& out) {
  out.clear();
  for (std::size_t at = 0; at < literal.size();) {
    const std::size_t open = literal.find('{', at);
    out.append(literal.substr(at, open == std::string_view::npos ? std::string_view::npos : open - at));
    if (open == std::string_view::npos) break;
    const std::size_t close = literal.find('}', open);
    if (close == std::string_view::npos || close == open + 1) return false;
    if (!replace(std::string(literal.substr(open + 1, close - open - 1)), out)) return false;
    at = close + 1;
  }
  return true;
}

}  // namespace

bool parametric(std::string_view literal) { return literal.find('{') != std::string_view::npos; }

std::optional<std::string> template_problem(std::string_view literal) {
  const auto braces = [](char c) { return c == '{' || c == '}'; };
  if (!parametric(literal)) {
    if (std::any_of(literal.begin(), literal.end(), braces))
      return "'" + std::string(literal) + "' has a '}' that closes no '{'";
    return detail::literal_problem(literal);
  }
  std::string filled;
  const bool ports_ok = substitute(
      literal,
      [&](const std::string& port, std::string& out) {
        if (!std::all_of(port.begin(), port.end(), literal_char)) return false;
        out += "x";
        return true;
      },
      filled);
  if (!ports_ok || std::any_of(filled.begin(), filled.end(), braces))
    return "'" + std::string(literal) +
           "' names a port as {name}, a name of letters, digits and '_' in one pair of braces";
  if (std::optional<std::string> wrong = detail::literal_problem(filled))
    return "'" + std::string(literal) + "' with its ports filled is no literal: " + *wrong;
  return std::nullopt;
}

std::string port_value(std::string_view attribute, std::string_view port) {
  std::string_view v = attribute;
  if (v.size() >= 2 && v.front() == '{' && v.back() == '}') {
    v = v.substr(1, v.size() - 2);
    if (v == "=") v = port;
    if (!v.empty() && v.front() == '@') v.remove_prefix(1);
  }
  std::string out(v);
  for (char& c : out)
    if (!literal_char(c)) c = '_';
  return out;
}

Filled fill(const std::vector<std::string>& literals, const PortValue& value_of) {
  Filled f;
  std::vector<std::string> named;
  for (const std::string& literal : literals) {
    std::string out;
    substitute(
        literal,
        [&](const std::string& port, std::string& text) {
          const std::optional<std::string> v = value_of(port);
          if (!v) {
            if (f.missing.empty()) f.missing = port;
            return true;
          }
          text += *v;
          if (std::find(named.begin(), named.end(), port) == named.end()) {
            named.push_back(port);
            f.values.push_back(*v);
          }
          return true;
        },
        out);
    f.literals.push_back(std::move(out));
  }
  return f;
}

}  // namespace cbt::api
